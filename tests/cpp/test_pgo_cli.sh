#!/bin/sh
# The `kinema pgo` command line: the synthetic default runs and writes its outputs; a malformed
# file and a bad option fail with a message naming the problem; files of edges only, several
# components, the iteration cap (exit status 3) and GNC's outliers. Usage: test_pgo_cli.sh KINEMA_EXE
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

# A file of edges only (the optimised sphere without its VERTEX records): both starts reach the
# optimum, the output has every vertex.
grep -v '^VERTEX' "$tmp/out.g2o" > "$tmp/edges.g2o"
for init in chordal odometry; do
  "$exe" pgo "$tmp/edges.g2o" --init $init --quiet --output "$tmp/edges_out.g2o" > "$tmp/log5" 2>&1 ||
    fail "edges-only file, --init $init: exit status $?: $(cat "$tmp/log5")"
  grep -q "(edges only)" "$tmp/log5" || fail "edges-only file not reported as such: $(cat "$tmp/log5")"
  [ "$(grep -c '^VERTEX_SE3:QUAT' "$tmp/edges_out.g2o")" = 32 ] || fail "edges-only output lacks vertices"
done
grep -q "odometry (spanning tree)" "$tmp/log5" || fail "--init odometry of an edges-only file: $(cat "$tmp/log5")"

# A file with no records: the error is at the end of the file, not at a line 0.
printf '# no records\n' > "$tmp/empty.g2o"
"$exe" pgo "$tmp/empty.g2o" > "$tmp/log6" 2>&1
rc=$?
[ $rc = 2 ] || fail "empty file: exit status $rc, expected 2"
grep -q "empty.g2o: (end of file): " "$tmp/log6" || fail "empty file: message was: $(cat "$tmp/log6")"

# Several connected components: a clear error.
printf 'EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 5 6 1 0 0 1 0 0 1 0 1\n' > "$tmp/two.g2o"
"$exe" pgo "$tmp/two.g2o" > "$tmp/log7" 2>&1
rc=$?
[ $rc = 2 ] || fail "two components: exit status $rc, expected 2"
grep -q "2 connected components" "$tmp/log7" || fail "two components: message was: $(cat "$tmp/log7")"

# A Sim(3) graph (g2o's EXPMAP records, rotation first): 0 -> 1 a unit translation, 1 -> 2 a
# scale e^0.1, the closure 0 -> 2 their product (exact), the vertices all at the identity: the
# optimum is the truth; the output has the same records. --init chordal and --robust are errors.
info7=""; for r in 1 2 3 4 5 6 7; do for c in 1 2 3 4 5 6 7; do
  [ $c -ge $r ] && { [ $c = $r ] && info7="$info7 1" || info7="$info7 0"; }; done; done
{ for v in 0 1 2; do echo "VERTEX_SIM3:EXPMAP $v 0 0 0 0 0 0 0"; done
  echo "EDGE_SIM3:EXPMAP 0 1 0 0 0 1 0 0 0$info7"
  echo "EDGE_SIM3:EXPMAP 1 2 0 0 0 0 0 0 0.1$info7"
  echo "EDGE_SIM3:EXPMAP 0 2 0 0 0 0.95083319447750443 0 0 0.1$info7"; } > "$tmp/sim3.g2o"
"$exe" pgo "$tmp/sim3.g2o" --quiet --output "$tmp/sim3_out.g2o" --json "$tmp/sim3.json" > "$tmp/log11" 2>&1 ||
  fail "Sim(3) graph: exit status $?: $(cat "$tmp/log11")"
grep -q "(Sim(3)), 3 poses, 3 edges, initialisation: odometry" "$tmp/log11" || fail "Sim(3) graph: $(cat "$tmp/log11")"
grep -q "final cost              [0-9.]*e-[12][0-9]" "$tmp/log11" || fail "Sim(3) graph not at its optimum: $(cat "$tmp/log11")"
[ "$(grep -c '^VERTEX_SIM3:EXPMAP' "$tmp/sim3_out.g2o")" = 3 ] || fail "Sim(3) output lacks vertices"
grep -q '"group": "Sim3"' "$tmp/sim3.json" || fail "Sim(3) graph: no group in the JSON summary"
"$exe" pgo "$tmp/sim3_out.g2o" --quiet > "$tmp/log12" 2>&1 || fail "re-reading the Sim(3) output: $(cat "$tmp/log12")"
"$exe" pgo "$tmp/sim3.g2o" --init chordal > "$tmp/log13" 2>&1 && fail "--init chordal accepted for a Sim(3) graph"
grep -q "no scale unknown" "$tmp/log13" || fail "Sim(3) --init chordal: message was: $(cat "$tmp/log13")"
"$exe" pgo "$tmp/sim3.g2o" --robust gnc > "$tmp/log14" 2>&1 && fail "--robust gnc accepted for a Sim(3) graph"
grep -q "not for Sim(3) graphs" "$tmp/log14" || fail "Sim(3) --robust: message was: $(cat "$tmp/log14")"
{ cat "$tmp/sim3.g2o"; echo "VERTEX_SE3:QUAT 7 0 0 0 0 0 0 1"; } > "$tmp/mixed.g2o"
"$exe" pgo "$tmp/mixed.g2o" > "$tmp/log15" 2>&1
rc=$?
[ $rc = 2 ] || fail "mixed Sim(3)/SE(3) file: exit status $rc, expected 2"
grep -q "mixed.g2o:7: VERTEX_SE3:QUAT is not a Sim(3) record" "$tmp/log15" || fail "mixed file: $(cat "$tmp/log15")"

# The iteration cap reached: the summary says so and the exit status is 3 (outputs written).
"$exe" pgo --rings 4 --per-ring 8 --init odometry --max-iterations 1 --quiet --json "$tmp/cap.json" \
  --output "$tmp/cap.g2o" > "$tmp/log8" 2>&1
rc=$?
[ $rc = 3 ] || fail "iteration cap: exit status $rc, expected 3: $(cat "$tmp/log8")"
grep -q "NOT CONVERGED: iteration cap (1 Levenberg-Marquardt iterations) reached" "$tmp/log8" ||
  fail "iteration cap: summary was: $(cat "$tmp/log8")"
grep -q '"iteration_cap_reached": true' "$tmp/cap.json" || fail "iteration cap: not in the JSON summary"
[ -s "$tmp/cap.g2o" ] || fail "iteration cap: no output written"

# Robust: two false loop closures added to the sphere are the outliers GNC reports, and
# --drop-outliers writes the graph without them.
cp "$tmp/out.g2o" "$tmp/bad.g2o"
info=$(grep '^EDGE_SE3:QUAT 0 8 ' "$tmp/out.g2o" | cut -d' ' -f11-)
echo "EDGE_SE3:QUAT 3 20 5 -4 2 0.6 0 0.8 0 $info" >> "$tmp/bad.g2o"
echo "EDGE_SE3:QUAT 27 9 -3 6 1 0 0.6 0 0.8 $info" >> "$tmp/bad.g2o"
edges=$(grep -c '^EDGE' "$tmp/bad.g2o")
"$exe" pgo "$tmp/bad.g2o" --robust gnc --quiet --json "$tmp/gnc.json" --output "$tmp/inliers.g2o" --drop-outliers \
  > "$tmp/log9" 2>&1 || fail "--robust gnc: exit status $?: $(cat "$tmp/log9")"
grep -q "outliers                2 of $edges edges: 3->20 (line [0-9]*), 27->9 (line [0-9]*)" "$tmp/log9" ||
  fail "--robust gnc: summary was: $(cat "$tmp/log9")"
[ "$(grep -c '^EDGE' "$tmp/inliers.g2o")" = $((edges - 2)) ] || fail "--drop-outliers kept the outliers"
grep -q '"outliers": \[{"edge": ' "$tmp/gnc.json" || fail "--robust gnc: no outliers in the JSON summary"
# The deletion and insertion tests' caps: 0 turns each test off (the JSON summary counts none);
# a negative cap is refused with the option's name.
"$exe" pgo "$tmp/bad.g2o" --robust gnc --gnc-deletion-rounds 0 --gnc-insertion-rounds 0 --quiet --json "$tmp/gnc0.json" \
  > "$tmp/log15" 2>&1 || fail "--gnc-deletion-rounds 0: exit status $?: $(cat "$tmp/log15")"
grep -q '"deletions": 0, "studentised_deletions": 0, "insertions": 0' "$tmp/gnc0.json" ||
  fail "--gnc-deletion-rounds 0: the JSON summary counts deletions: $(cat "$tmp/gnc0.json")"
"$exe" pgo "$tmp/bad.g2o" --robust gnc --gnc-deletion-rounds -1 > "$tmp/log16" 2>&1 &&
  fail "--gnc-deletion-rounds -1 was accepted"
grep -q "gnc-deletion-rounds" "$tmp/log16" || fail "--gnc-deletion-rounds -1: message was: $(cat "$tmp/log16")"
"$exe" pgo --robust tukey > "$tmp/log10" 2>&1 && fail "--robust tukey was accepted"
grep -q "tukey" "$tmp/log10" || fail "bad --robust: message was: $(cat "$tmp/log10")"
# --certify: a line per staircase level, the verdict, the refinement from the certified start and
# the certificate in the JSON summary; --init certified uses the same start without the report.
"$exe" pgo --rings 4 --per-ring 8 --certify --json "$tmp/cert.json" > "$tmp/log11" 2>&1
rc=$?
if grep -q "built without Spectra" "$tmp/log11"; then
  echo "--certify not checked: this program was built without Spectra"
else
  [ $rc = 0 ] || fail "--certify: exit status $rc: $(cat "$tmp/log11")"
  grep -q "^  rank  3  cost .* lambda_min .* certified" "$tmp/log11" || fail "--certify: no staircase line: $(cat "$tmp/log11")"
  grep -q "^certified globally optimal for the chordal cost (suboptimality <= " "$tmp/log11" ||
    fail "--certify: no verdict: $(cat "$tmp/log11")"
  grep -q "least-squares cost .* at the certified start, .* refined" "$tmp/log11" ||
    fail "--certify: no refined cost: $(cat "$tmp/log11")"
  grep -q '"certificate": {"certified": true, "rank": 3, "lambda_min": ' "$tmp/cert.json" ||
    fail "--certify: no certificate in the JSON summary: $(cat "$tmp/cert.json")"
  "$exe" pgo --rings 4 --per-ring 8 --init certified --quiet > "$tmp/log12" 2>&1 ||
    fail "--init certified: exit status $?: $(cat "$tmp/log12")"
  grep -q "initialisation: certified" "$tmp/log12" || fail "--init certified: $(cat "$tmp/log12")"
  grep -q "^certified globally" "$tmp/log12" && fail "--init certified printed the --certify report"
fi
echo "kinema pgo command line: ok"
