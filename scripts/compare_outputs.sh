#!/usr/bin/env bash
# scripts/compare_outputs.sh OLD_BIN NEW_BIN [--only REGEX] [--keep DIR]
#
# Runs every command of concord on every file in data/ (and the README's examples) with two
# binaries and compares every output file byte for byte: stdout, stderr and the exit code of each
# case are outputs too. A difference is allowed only where scripts/compare_outputs.py lists its
# cause (wall-clock timings are masked; a listed numeric cause allows 1e-12 relative). Exit 0
# when nothing differs beyond the listed causes, 1 otherwise, 2 for bad usage.
#
# Build both binaries from the same source path (the binary embeds it to find data/), e.g. the
# old one in a second build folder of the same checkout before changing it:
#   cmake -S . -B build-old -DCMAKE_BUILD_TYPE=Release && cmake --build build-old -j2 --target concord
set -euo pipefail
# One OpenBLAS thread per process: this script runs many concord processes (and ctest -j) at once.
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

usage() { echo "usage: scripts/compare_outputs.sh OLD_BIN NEW_BIN [--only REGEX] [--keep DIR]" >&2; exit 2; }
[ $# -ge 2 ] || usage
old_bin="$(realpath "$1")"; new_bin="$(realpath "$2")"; shift 2
only="" keep=""
while [ $# -gt 0 ]; do
  case "$1" in
    --only) only="$2"; shift 2 ;;
    --keep) keep="$2"; shift 2 ;;
    *) usage ;;
  esac
done
for b in "$old_bin" "$new_bin"; do [ -x "$b" ] || { echo "compare_outputs: $b is not an executable" >&2; exit 2; }; done

work="$(mktemp -d /tmp/concord-compare.XXXXXX)"
out="$work/out"   # both binaries write here in turn, so paths inside the outputs are the same

# name|command line (run from the repository root; $OUT is the case's output folder, $RUNS the
# folder of every case of the same binary, for cases that read an earlier case's output)
cases() {
  local p=data/paper/scenario.yaml t=data/scenarios/three_robots.yaml
  cat <<EOF
version|--version
help|--help
sim_paper|simulate $p --out \$OUT
sim_lv|simulate $p --out \$OUT --law lv
sim_hu|simulate $p --out \$OUT --law hu
sim_none|simulate $p --out \$OUT --law none
sim_hu_high|simulate $p --out \$OUT --law hu --set faults.robot_scale.2=10
sim_euler|simulate $p --out \$OUT --integrator euler --step 0.001
sim_printed|simulate $p --out \$OUT --set law.sum_form=printed --set law.w_source=eta
sim_linear_leak|simulate $p --out \$OUT --set law.leakage=linear
sim_rk4|simulate $p --out \$OUT --integrator rk4 --no-plots
sim_bdf|simulate $p --out \$OUT --integrator cvode-bdf --set faults.noise_sigma=0 --no-plots
sim_adams|simulate $p --out \$OUT --integrator cvode-adams --set faults.noise_sigma=0 --no-plots
sim_klu|simulate $p --out \$OUT --integrator cvode-bdf --set integrator.linear_solver=klu --set faults.noise_sigma=0 --no-plots
sim_spgmr|simulate $p --out \$OUT --integrator cvode-bdf --set integrator.linear_solver=spgmr --set faults.noise_sigma=0 --no-plots
sim_iso|simulate $p --out \$OUT --set isolation.enabled=true --set faults.robot_scale.2=10
sim_iso_fig14|simulate $p --out \$OUT --set isolation.enabled=true --set faults.robot_scale.2=10 --set topology=fig14 --no-plots
sim_iso_sb|simulate $p --out \$OUT --set isolation.enabled=true --set faults.robot_scale.2=10 --set isolation.reading=stopped_broadcast --no-plots
sim_iso_coast_u|simulate $p --out \$OUT --set isolation.enabled=true --set faults.robot_scale.2=10 --set isolation.signal=u --set isolation.braking=coast --no-plots
sim_iso_bdf|simulate $p --out \$OUT --set isolation.enabled=true --set faults.robot_scale.2=10 --set faults.noise_sigma=0 --integrator cvode-bdf --no-plots
sim_iso_rk4|simulate $p --out \$OUT --set isolation.enabled=true --set faults.robot_scale.2=10 --set faults.noise_sigma=0 --integrator rk4 --no-plots
sim_iso_euler|simulate $p --out \$OUT --set isolation.enabled=true --set faults.robot_scale.2=10 --set faults.noise_sigma=0 --integrator euler --step 0.0005 --no-plots
sim_edits|simulate $p --out \$OUT --set 'topology_edits=[{t: 60, add: [[3, 1]], remove: [[3, 2]]}, {t: 70.5, remove: [[5, 4], [5, 3]]}]' --no-plots
sim_ring|simulate $p --out \$OUT --set topology=ring --set faults.noise_sigma=0 --no-plots
sim_random|simulate $p --out \$OUT --set topology=random:3 --set faults.noise_sigma=0 --no-plots
sim_three|simulate $t --out \$OUT
synth_default|synth $p --out \$OUT
synth_readme|synth $p --out \$OUT --objective min-trace --qmin 3 --backend all
synth_form8_qmin|synth $p --out \$OUT --form form8 --objective max-qmin
synth_proof_feasible_all|synth $p --out \$OUT --form proof --objective feasible --backend all
synth_proof_maxqmin_all|synth $p --out \$OUT --form proof --objective max-qmin --backend all
synth_proof_maxqmin_norm|synth $p --out \$OUT --form proof --objective max-qmin --normalise --backend all
synth_proof_maxrate_all|synth $p --out \$OUT --form proof --objective max-rate --backend all
synth_proof_mincond|synth $p --out \$OUT --form proof --objective min-cond --backend all
synth_form8_feasible_all|synth $p --out \$OUT --form form8 --objective feasible --qmin 0.01 --backend all
synth_form8_maxqmin_all|synth $p --out \$OUT --form form8 --objective max-qmin --backend all
synth_form8_maxrate_all|synth $p --out \$OUT --form form8 --objective max-rate --qmin 0.01 --backend all
synth_form8_mintrace_all|synth $p --out \$OUT --form form8 --objective min-trace --qmin 0.01 --backend all
synth_form8_mincond_all|synth $p --out \$OUT --form form8 --objective min-cond --qmin 0.01 --backend all
synth_form8_infeasible|synth $p --out \$OUT --form form8 --objective feasible --qmin 3
synth_inverse|synth $p --out \$OUT --gain-convention inverse --robots 1,3
synth_cobyla|synth $p --out \$OUT --backend nlopt --algorithm cobyla --objective min-trace
synth_three|synth $t --out \$OUT --objective min-trace --qmin 1
sim_synth_gains|simulate $p --out \$OUT --gains \$RUNS/synth_readme/gains.yaml --no-plots
verify_paper|verify $p --out \$OUT
verify_synth|verify $p --out \$OUT --gains \$RUNS/synth_readme/gains.yaml
verify_lv_iso|verify $p --out \$OUT --law lv --set isolation.enabled=true --set faults.robot_scale.2=10
verify_three|verify $t --out \$OUT
verify_strict|verify $p --out \$OUT --strict
reproduce_all|reproduce all --scenario $p --out \$OUT
reproduce_table2|reproduce table2 --scenario $p --out \$OUT --set horizon=60 --no-plots
reproduce_table3|reproduce table3 --scenario $p --out \$OUT --no-plots
reproduce_figures|reproduce figures --scenario $p --out \$OUT --set horizon=60
EOF
  # Every other scenario of data/scenarios/ (three_robots has its cases above; *_gains.yaml are
  # gains files): simulated, synthesised and verified.
  for sc in data/scenarios/*.yaml; do
    local n; n="$(basename "$sc" .yaml)"
    case "$n" in three_robots|*_gains) continue ;; esac
    echo "sim_scn_$n|simulate $sc --out \$OUT --no-plots"
    echo "synth_scn_$n|synth $sc --out \$OUT --backend care --objective min-trace --qmin 1"
    echo "verify_scn_$n|verify $sc --out \$OUT"
  done
  for spec in data/studies/*.yaml; do
    local s; s="$(basename "$spec" .yaml)"
    echo "sweep_$s|sweep $spec --out \$OUT --jobs 2 --quiet"
  done
  cat <<EOF
err_missing_file|simulate data/paper/nope.yaml --out \$OUT
err_unknown_key|simulate $p --out \$OUT --set law.rr=5
err_bad_value|simulate $p --out \$OUT --set robots.2.mass=-1
err_nan|simulate $p --out \$OUT --set horizon=.nan
err_unknown_law|simulate $p --out \$OUT --law nope
err_unknown_integrator|simulate $p --out \$OUT --integrator nope
err_bad_set|simulate $p --out \$OUT --set nokey
err_synth_form|synth $p --out \$OUT --form nope
err_synth_care_form8|synth $p --out \$OUT --backend care --form form8
err_sweep_spec|sweep data/paper/scenario.yaml --out \$OUT
err_gains_from_file|simulate $p --out \$OUT --set law.gains_from=file
err_exists|simulate $p --out data
EOF
}

run_all() {  # $1: binary, $2: old|new
  local bin="$work/bin/concord" side="$2" n=0
  # One path for both binaries (help texts print argv[0]).
  mkdir -p "$work/bin"; ln -sfn "$1" "$bin"
  rm -rf "$out"; mkdir -p "$out"
  while IFS='|' read -r name cmd; do
    [ -z "$name" ] && continue
    if [ -n "$only" ] && ! [[ "$name" =~ $only ]]; then continue; fi
    n=$((n + 1))
    local dir="$out/$name" meta="$work/$side.meta/$name"
    mkdir -p "$meta"
    local line="${cmd//\$OUT/$dir}"; line="${line//\$RUNS/$out}"
    local start=$SECONDS
    ( cd "$root" && eval "\"$bin\" $line" ) >"$meta/stdout" 2>"$meta/stderr" </dev/null && rc=0 || rc=$?
    echo "$rc" >"$meta/exit_code"
    printf '  %-28s exit %s  %3ss\n' "$name" "$rc" "$((SECONDS - start))" >&2
  done < <(cases)
  mv "$out" "$work/$side"
  [ "$n" -gt 0 ] || { echo "compare_outputs: no case matches --only '$only'" >&2; exit 2; }
}

echo "compare_outputs: old $old_bin" >&2
run_all "$old_bin" old
echo "compare_outputs: new $new_bin" >&2
run_all "$new_bin" new

status=0
/usr/bin/python3 "$root/scripts/compare_outputs.py" "$work" "$out" || status=$?
if [ -n "$keep" ]; then
  rm -rf "$keep"; mv "$work" "$keep"; echo "compare_outputs: outputs kept in $keep" >&2
else
  rm -rf "$work"
fi
exit "$status"
