#!/usr/bin/env bash
# scripts/run.sh main: set up, build, run the main job (the paper study: Tables 2 and 3, the
# figures, the claims of Section IV and the conditions of Theorem 1 for the printed gains, ending
# with the path of one HTML index page).
# scripts/run.sh test: the CI job (.ci/run), in stages, each timed:
#   1. set-up and Release build (scripts/setup.sh) in $CONCORD_BUILD_DIR (default build/);
#   2. the whole test suite there (ctest);
#   3. the fuzz smoke: the loaders' libFuzzer harnesses in a clang-14 build of their own, each run
#      briefly on its corpus and its regressions (scripts/fuzz.sh smoke, docs/reliability.md "Fuzzing");
#   4. an AddressSanitizer + UndefinedBehaviorSanitizer build (-DCONCORD_SANITIZE=address,undefined,
#      -O1 -g1) in $CONCORD_SANITIZE_BUILD_DIR (default: the build folder's name + "-asan");
#   5. the suite there less the tests labelled bench or slow (docs/reliability.md "Sanitizers").
# A failing suite does not stop the later stages; the job's exit status is non-zero if any stage
# failed. A failing build ends the job at once. New stages: a function and one line in
# test_stages (below).
set -euo pipefail
# One OpenBLAS thread per process: this script runs many concord processes (and ctest -j) at once.
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CONCORD_BUILD_DIR:-$root/build}"
build="${build%/}"
sanitize_build="${CONCORD_SANITIZE_BUILD_DIR:-$build-asan}"
jobs="$(nproc)"
job="${1:-}"
case "$job" in
  main|test) ;;
  *) echo "usage: scripts/run.sh main|test" >&2; exit 2 ;;
esac
minutes() { awk -v s="$1" -v e="$(date +%s)" 'BEGIN { printf "%.1f", (e - s) / 60 }'; }

# The stages. Each returns non-zero on failure (no reliance on set -e, which bash ignores inside a
# function whose status is tested).
setup_and_build() { CONCORD_BUILD_DIR="$build" "$root/scripts/setup.sh"; }
release_suite() { (cd "$build" && ctest --output-on-failure -j"$jobs"); }
sanitizer_build() {
  # -O1 -g1: line tables are all a report needs for file:line, and cost less to build than -g.
  cmake -S "$root" -B "$sanitize_build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCONCORD_SANITIZE=address,undefined >/dev/null &&
    cmake --build "$sanitize_build" -j"$jobs"
}
# The options (ASAN_OPTIONS, LSAN_OPTIONS with tests/sanitizers/lsan.supp, UBSAN_OPTIONS) are
# ctest's, set per test by tests/sanitizers/sanitizers.cmake.
fuzz_smoke() {
  CONCORD_FUZZ_BUILD_DIR="$build-fuzz" CONCORD_FUZZ_SYNTHESIS_ARCHIVE="$build/synthesis/libconcord_synthesis.a" \
    "$root/scripts/fuzz.sh" smoke
}
sanitizer_suite() { (cd "$sanitize_build" && ctest --output-on-failure -j"$jobs" -LE '^(bench|slow)$'); }

# "name|kind|function": kind build ends the job when it fails, kind suite is recorded and the job
# goes on.
test_stages=(
  "set-up and build|build|setup_and_build"
  "suite|suite|release_suite"
  "fuzz smoke|suite|fuzz_smoke"
  "sanitizer build|build|sanitizer_build"
  "sanitizer suite|suite|sanitizer_suite"
)

summary=()
failed=0
job_start=$(date +%s)
print_summary() {
  echo "run.sh: stages (minutes):"
  printf '  %s\n' "${summary[@]}"
  echo "  total: $(minutes "$job_start") min"
}
run_stages() {
  local entry name kind fn start rc
  for entry in "$@"; do
    IFS='|' read -r name kind fn <<<"$entry"
    echo "run.sh: stage '$name'"
    start=$(date +%s)
    rc=0
    "$fn" || rc=$?
    summary+=("$(printf '%-18s %5s min  %s' "$name:" "$(minutes "$start")" \
                        "$([ "$rc" -eq 0 ] && echo ok || echo "FAILED (exit $rc)")")")
    echo "run.sh: $name took $(minutes "$start") min"
    if [ "$rc" -ne 0 ]; then
      failed=1
      if [ "$kind" = build ]; then
        print_summary
        exit "$rc"
      fi
    fi
  done
}

if [ "$job" = main ]; then
  run_stages "set-up and build|build|setup_and_build"
  out="${CONCORD_OUT:-$root/out}"
  # reproduce all runs the tables' and figures' runs, then verifies the paper scenario into
  # $out/paper/verify; index.html links all of it.
  "$build/concord" reproduce all --out "$out/paper" --force
  echo "main job: open $out/paper/index.html"
else
  run_stages "${test_stages[@]}"
  print_summary
  exit "$failed"
fi
