#!/usr/bin/env bash
# scripts/run.sh main: set up, build, run the main job (the paper study: Tables 2 and 3, the
# figures, the claims of Section IV and the conditions of Theorem 1 for the printed gains, ending
# with the path of one HTML index page).
# scripts/run.sh test: set up, build, run every test (ctest), then the fuzz smoke (scripts/fuzz.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CONCORD_BUILD_DIR:-$root/build}"
job="${1:-}"
case "$job" in
  main|test) ;;
  *) echo "usage: scripts/run.sh main|test" >&2; exit 2 ;;
esac
minutes() { awk -v s="$1" -v e="$(date +%s)" 'BEGIN { printf "%.1f", (e - s) / 60 }'; }
start=$(date +%s)
CONCORD_BUILD_DIR="$build" "$root/scripts/setup.sh"
echo "run.sh: set-up and build took $(minutes "$start") min"
start=$(date +%s)
if [ "$job" = main ]; then
  out="${CONCORD_OUT:-$root/out}"
  # reproduce all runs the tables' and figures' runs, then verifies the paper scenario into
  # $out/paper/verify; index.html links all of it.
  "$build/concord" reproduce all --out "$out/paper" --force
  echo "main job: open $out/paper/index.html"
else
  cd "$build"
  status=0
  ctest --output-on-failure -j2 || status=$?
  echo "run.sh: the test suite took $(minutes "$start") min"
  # Fuzz smoke (docs/reliability.md, "Fuzzing"): the loaders' libFuzzer harnesses, a clang-14
  # build of their own, each run briefly on its corpus and its regressions.
  start=$(date +%s)
  CONCORD_FUZZ_BUILD_DIR="$build-fuzz" CONCORD_FUZZ_SYNTHESIS_ARCHIVE="$build/synthesis/libconcord_synthesis.a" \
    "$root/scripts/fuzz.sh" smoke || status=$?
  echo "run.sh: the fuzz smoke took $(minutes "$start") min"
  exit "$status"
fi
