#!/bin/sh
# Runs one libFuzzer target: fuzz/run.sh BUILD_DIR FORMAT [libFuzzer flags...]
# The working corpus grows in BUILD_DIR/corpus/FORMAT (seeded from fuzz/corpus/FORMAT); the
# checked-in regression inputs fuzz/regressions/FORMAT/* are replayed first; a crashing input is
# written to BUILD_DIR/artifacts/FORMAT-crash-* and the log is BUILD_DIR/logs/FORMAT.log.
# Prints one line: the format, the number of executions, and ok / FAILED.
set -u
build=$1; format=$2; shift 2
src=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$build/corpus/$format" "$build/artifacts" "$build/logs"
log="$build/logs/$format.log"
dict=""; [ -f "$src/$format.dict" ] && dict="-dict=$src/$format.dict"
: > "$log"
regressions=$(find "$src/regressions/$format" -type f 2>/dev/null)
if [ -n "$regressions" ]; then
  # shellcheck disable=SC2086
  "$build/fuzz_$format" $regressions >> "$log" 2>&1 || { echo "$format: a regression input fails (see $log)"; tail -30 "$log"; exit 1; }
fi
# shellcheck disable=SC2086
"$build/fuzz_$format" -max_len=2048 -timeout=10 -print_final_stats=1 $dict \
  -artifact_prefix="$build/artifacts/$format-" "$@" "$build/corpus/$format" "$src/corpus/$format" >> "$log" 2>&1
rc=$?
runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
if [ $rc -ne 0 ]; then
  echo "fuzz $format: FAILED after ${runs:-?} executions (rc $rc); input and log: $build/artifacts/$format-*, $log"
  grep -E 'ERROR|SUMMARY|invariant|Test unit written' "$log" | head -10
  exit 1
fi
echo "fuzz $format: ok, ${runs:-?} executions"
