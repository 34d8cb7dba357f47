#!/usr/bin/env bash
# libFuzzer harnesses of the loaders (tests/fuzz; docs/reliability.md, "Fuzzing").
#   scripts/fuzz.sh NAME SECONDS [ARGS...]  build if needed, fuzz harness NAME for SECONDS on its
#                                         corpus (fork mode: a finding is saved, the run goes on)
#   scripts/fuzz.sh smoke                 each harness: its corpus and regressions replayed, then
#                                         CONCORD_FUZZ_SMOKE_RUNS (4000) mutations from a fixed seed
#                                         (the same inputs on every machine); fails on a finding
#   scripts/fuzz.sh coverage NAME...      replay the working corpora in a coverage build, print
#                                         llvm-cov's line coverage of the loaders
#   scripts/fuzz.sh minimise NAME         add to tests/fuzz/corpus/NAME the working corpus' inputs that
#                                         add coverage (-merge=1)
# NAME: scenario | gains | sweep_spec | set. The corpus grows in a working copy outside the tree
# ($CONCORD_FUZZ_WORK, default $TMPDIR/concord-fuzz-work/NAME/corpus); findings go to
# .../NAME/findings/. Build: $CONCORD_FUZZ_BUILD_DIR (default build-fuzz), clang-14;
# $CONCORD_FUZZ_SYNTHESIS_ARCHIVE (e.g. build/synthesis/libconcord_synthesis.a of the Release
# build) saves building the synthesis layer again (tests/fuzz/CMakeLists.txt).
set -euo pipefail
# One OpenBLAS thread per process: this script runs many concord processes (and ctest -j) at once.
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CONCORD_FUZZ_BUILD_DIR:-$root/build-fuzz}"
work="${CONCORD_FUZZ_WORK:-${TMPDIR:-/tmp}/concord-fuzz-work}"
harnesses=(scenario gains sweep_spec set)
cxx="${CONCORD_FUZZ_CXX:-clang++-14}"

usage() { echo "usage: scripts/fuzz.sh NAME SECONDS [libFuzzer args] | smoke | coverage NAME... | minimise NAME" \
               "(NAME: ${harnesses[*]})" >&2; exit 2; }
known() { local h; for h in "${harnesses[@]}"; do [ "$h" = "$1" ] && return 0; done; return 1; }

# configure (once) and build the harnesses into $1 with extra cmake options
# (CONCORD_FUZZ_SKIP_BUILD=1: use what is built, e.g. for several runs started at once)
build_into() {
  local dir="$1"; shift
  [ "${CONCORD_FUZZ_SKIP_BUILD:-0}" = 1 ] && [ -f "$dir/CMakeCache.txt" ] && return 0
  if [ ! -f "$dir/CMakeCache.txt" ]; then
    cmake -S "$root" -B "$dir" -DCMAKE_CXX_COMPILER="$cxx" \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCONCORD_FUZZ=ON -DCONCORD_BUILD_TESTS=OFF -DCONCORD_WITH_MPI=OFF \
      -DCONCORD_FUZZ_SYNTHESIS_ARCHIVE="${CONCORD_FUZZ_SYNTHESIS_ARCHIVE:-}" \
      $(command -v ccache >/dev/null && echo -DCMAKE_CXX_COMPILER_LAUNCHER=ccache) "$@" >/dev/null
  fi
  cmake --build "$dir" -j"$(nproc)" --target fuzzers >/dev/null
}

# -max_len: twice the largest seed, at least 4 KiB (room to grow, not to waste time on megabytes)
max_len() {
  local biggest
  biggest=$(find "$root/tests/fuzz/corpus/$1" -type f -printf '%s\n' | sort -n | tail -1)
  echo $(( ${biggest:-0} * 2 > 4096 ? ${biggest:-0} * 2 : 4096 ))
}

common_flags() {
  echo -max_len="$(max_len "$1")" -rss_limit_mb="${CONCORD_FUZZ_RSS_MB:-2048}" -timeout="${CONCORD_FUZZ_TIMEOUT:-30}" \
       -dict="$root/tests/fuzz/dict/$1.dict" -print_final_stats=1 -print_funcs=0
}

run_one() {
  local name="$1" seconds="$2"; shift 2
  mkdir -p "$work/$name/corpus" "$work/$name/findings"
  build_into "$build"
  # The first folder receives new units; the seed corpus is only read.
  "$build/fuzz/fuzz_$name" $(common_flags "$name") -max_total_time="$seconds" \
    -fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1 \
    -artifact_prefix="$work/$name/findings/" "$@" "$work/$name/corpus" "$root/tests/fuzz/corpus/$name"
}

smoke() {
  build_into "$build"
  # A fixed seed and a count, not a time: CI must not pass or fail by how fast its machine is,
  # nor find today what it did not find yesterday (that is the campaigns' job).
  local name runs="${CONCORD_FUZZ_SMOKE_RUNS:-4000}"
  scratch="$(mktemp -d "${TMPDIR:-/tmp}/concord-fuzz-smoke.XXXXXX")"  # global: the EXIT trap reads it
  trap 'rm -rf "$scratch"' EXIT
  for name in "${harnesses[@]}"; do
    local regressions=("$root/tests/fuzz/regressions/$name"/*)
    if [ -e "${regressions[0]}" ]; then
      "$build/fuzz/fuzz_$name" $(common_flags "$name") "${regressions[@]}" >"$scratch/$name.log" 2>&1 ||
        { cat "$scratch/$name.log"; echo "fuzz smoke: $name: a regression input fails again" >&2; exit 1; }
    fi
    mkdir -p "$scratch/$name"
    if ! "$build/fuzz/fuzz_$name" $(common_flags "$name") -seed=1 -runs="$runs" \
         -artifact_prefix="$scratch/" "$scratch/$name" "$root/tests/fuzz/corpus/$name" >>"$scratch/$name.log" 2>&1; then
      tail -40 "$scratch/$name.log"
      echo "fuzz smoke: $name found an input that fails (above); tests/fuzz/regressions/README.md says what to do" >&2
      exit 1
    fi
    echo "fuzz smoke: $name: $(grep -Eo '^#[0-9]+[[:space:]]+DONE[[:space:]]+cov: [0-9]+ ft: [0-9]+' "$scratch/$name.log" | tail -1)"
  done
}

coverage() {
  local cov="${build}-cov" name profiles=()
  build_into "$cov" -DCONCORD_FUZZ_COVERAGE=ON
  for name in "$@"; do
    known "$name" || usage
    rm -f "$cov/$name.profraw"
    mkdir -p "$work/$name/corpus"  # libFuzzer refuses a folder that does not exist (no campaign yet)
    LLVM_PROFILE_FILE="$cov/$name.profraw" "$cov/fuzz/fuzz_$name" -runs=0 -rss_limit_mb=4096 -timeout=60 \
      "$work/$name/corpus" "$root/tests/fuzz/corpus/$name" >"$cov/$name.replay.log" 2>&1 || true
    llvm-profdata-14 merge -sparse "$cov/$name.profraw" -o "$cov/$name.profdata"
    echo "== $name: $(grep -Eo 'Done [0-9]+ runs' "$cov/$name.replay.log") (file, lines, missed, cover)"
    # The loaders' lines: lib/scenario/*.cpp, lib/model/gains.cpp, studies/sweep/spec.cpp.
    llvm-cov-14 report "$cov/fuzz/fuzz_$name" -instr-profile="$cov/$name.profdata" >"$cov/$name.report.txt"
    awk '$1 ~ /lib\/scenario\/[^\/]*\.cpp$|lib\/model\/gains\.cpp$|studies\/sweep\/spec\.cpp$/ {
           printf "  %-40s %5d %5d %s\n", $1, $8, $9, $10; lines += $8; missed += $9 }
         END { printf "  loaders: %d of %d lines covered (%.1f%%)\n", lines - missed, lines, 100 * (lines - missed) / lines }' \
      "$cov/$name.report.txt"
    profiles+=("$cov/$name.profraw")
  done
  if [ $# -gt 1 ]; then  # the union: every harness' binary over every harness' counts
    local objects=() n
    for n in "$@"; do objects+=(-object "$cov/fuzz/fuzz_$n"); done
    llvm-profdata-14 merge -sparse "${profiles[@]}" -o "$cov/all.profdata"
    echo "== all: $*"
    llvm-cov-14 report "${objects[@]:1}" -instr-profile="$cov/all.profdata" >"$cov/all.report.txt"
    awk '$1 ~ /lib\/scenario\/[^\/]*\.cpp$|lib\/model\/gains\.cpp$|studies\/sweep\/spec\.cpp$/ {
           printf "  %-40s %5d %5d %s\n", $1, $8, $9, $10; lines += $8; missed += $9 }
         END { printf "  loaders: %d of %d lines covered (%.1f%%)\n", lines - missed, lines, 100 * (lines - missed) / lines }' \
      "$cov/all.report.txt"
  fi
}

minimise() {
  local name="$1"
  known "$name" || usage
  build_into "$build"
  # Into the seeds themselves: they stay as named, and only the working corpus' inputs that add
  # coverage beyond them are added (libFuzzer's -merge=1 writes new units to its first folder).
  "$build/fuzz/fuzz_$name" $(common_flags "$name") -merge=1 "$root/tests/fuzz/corpus/$name" "$work/$name/corpus" \
    >"$work/$name/minimise.log" 2>&1
  echo "minimise: tests/fuzz/corpus/$name: $(ls "$root/tests/fuzz/corpus/$name" | wc -l) files," \
       "$(cat "$root/tests/fuzz/corpus/$name"/* | wc -c) bytes"
}

case "${1:-}" in
  smoke) smoke ;;
  coverage) shift; [ $# -ge 1 ] || usage; coverage "$@" ;;
  minimise) [ $# -eq 2 ] || usage; minimise "$2" ;;
  *) [ $# -ge 2 ] && known "$1" && [[ "$2" =~ ^[0-9]+$ ]] || usage
     name="$1" seconds="$2"; shift 2; run_one "$name" "$seconds" "$@" ;;
esac
