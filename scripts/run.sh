#!/usr/bin/env bash
# scripts/run.sh main: set up, build, run the main job (the paper study: Table 2, then the
# conditions of Theorem 1 for the printed gains, ending with the report's path).
# scripts/run.sh test: set up, build, run every test (ctest).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CONCORD_BUILD_DIR:-$root/build}"
job="${1:-}"
case "$job" in
  main|test) ;;
  *) echo "usage: scripts/run.sh main|test" >&2; exit 2 ;;
esac
CONCORD_BUILD_DIR="$build" "$root/scripts/setup.sh"
if [ "$job" = main ]; then
  out="${CONCORD_OUT:-$root/out}"
  "$build/concord" reproduce table2 --out "$out/table2" --force
  "$build/concord" verify "$root/data/paper/scenario.yaml" --out "$out/verify" --force
  echo "main job: Table 2 in $out/table2/table2.txt; conditions of Theorem 1: $out/verify/report.html"
else
  cd "$build"
  ctest --output-on-failure -j2
fi
