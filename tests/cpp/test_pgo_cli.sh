#!/bin/sh
# The `kinema pgo` command line: the synthetic default runs and writes its outputs; a malformed
# file and a bad option fail with a message naming the problem. Usage: test_pgo_cli.sh KINEMA_EXE
set -u
exe="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$exe" pgo --rings 4 --per-ring 8 --output "$tmp/out.g2o" --json "$tmp/s.json" > "$tmp/log" 2>&1 ||
  fail "synthetic run returned $?: $(cat "$tmp/log")"
grep -q "final cost" "$tmp/log" || fail "no summary in: $(cat "$tmp/log")"
grep -q "^    1 " "$tmp/log" || fail "no per-iteration lines in: $(cat "$tmp/log")"
[ "$(grep -c '^VERTEX_SE3:QUAT' "$tmp/out.g2o")" = 32 ] || fail "output graph does not have 32 vertices"
grep -q '"final_cost"' "$tmp/s.json" || fail "no JSON summary"

# The optimised graph reads back and is already at its optimum (chordal start, one more solve).
"$exe" pgo "$tmp/out.g2o" --init chordal --quiet > "$tmp/log2" 2>&1 || fail "re-optimising the output failed: $(cat "$tmp/log2")"

printf 'VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 zero\n' > "$tmp/bad.g2o"
"$exe" pgo "$tmp/bad.g2o" > "$tmp/log3" 2>&1
rc=$?
[ $rc = 2 ] || fail "malformed file: exit status $rc, expected 2"
grep -q "bad.g2o:2: field 'VERTEX_SE2 theta': expected a number, got 'zero'" "$tmp/log3" ||
  fail "malformed file: message was: $(cat "$tmp/log3")"

"$exe" pgo --init magic > "$tmp/log4" 2>&1 && fail "--init magic was accepted"
grep -q "magic" "$tmp/log4" || fail "bad --init: message was: $(cat "$tmp/log4")"
echo "kinema pgo command line: ok"
