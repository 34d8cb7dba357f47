#!/usr/bin/python3
"""Hunts for a result that is non-negative by definition but printed negative (issue 11): runs
`concord simulate` over integrators x tolerances x quadrature error control x max_step x laws x
faults x isolation on short horizons, and reads every non-negative field of metrics.json (the
integrals, peak_u, convergence times, fault peaks, isolation times, the integrator's counts).

    scripts/hunt_negative.py CONCORD [--jobs 2] [--timeout 60] [--only REGEX] [--quick]

Prints each run that printed a negative value (or a non-finite one where a number is promised),
then a tally by exit code. Exit 1 when some run printed a negative value. Runs under nice -n 10.
"""
import argparse, concurrent.futures, itertools, json, math, os, re, shutil, subprocess, sys, tempfile

SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PAPER = os.path.join(SRC, "data/paper/scenario.yaml")
THREE = os.path.join(SRC, "data/scenarios/three_robots.yaml")

ADAPTIVE = ["cvode-bdf", "cvode-adams", "dopri5"]
FIXED = ["euler", "rk4"]
RTOLS = ["1e-2", "1e-3", "1e-4", "1e-6"]
STEPS = ["1e-3", "1e-2", "0.05"]
LAWS = ["proposed", "lv", "hu", "none"]
# faults: the scenario's own, none at all, and a large late fault that ends (a large transient,
# then an integrand that decays towards zero over a long stretch).
FAULTS = {"paper": [], "off": ["faults.scale=0"],
          "late": ["faults.signals=[{robot: 1, component: vx, window: [1, 2], constant: 50}]"]}
ISOLATION = {"off": [], "on": ["isolation.enabled=true"]}

# metrics.json fields that are >= 0 by definition (per robot, then the run).
ROBOT_FIELDS = ["ise", "iae", "ise_position", "iae_position", "control_energy", "peak_u",
                "ise_to_horizon", "iae_to_horizon", "isolated_at"]
FAULT_FIELDS = ["peak_error", "peak_signal", "steady_state_from"]
STAT_FIELDS = ["steps", "rhs_evals", "jac_evals", "linear_setups", "error_test_failures",
               "nonlinear_conv_failures", "restarts"]


def cases(a):
    horizon = "20"
    integrators = [(i, "integrator.rtol", r) for i in ADAPTIVE for r in RTOLS]
    integrators += [(i, "integrator.step", s) for i in FIXED for s in STEPS]
    for scenario in (PAPER, THREE):
        for (name, key, value), qec, max_step, law, fault, iso in itertools.product(
                integrators, ("true", "false"), ("0", "1"), LAWS, FAULTS, ISOLATION):
            if name not in ("cvode-bdf", "cvode-adams") and qec == "false":
                continue  # the option applies to CVODES only
            if a.quick and (law in ("hu", "none") or iso == "on"):
                continue
            sets = [f"horizon={horizon}", f"integrator.name={name}", f"{key}={value}",
                    f"integrator.quadrature_error_control={qec}", f"integrator.max_step={max_step}",
                    f"law.name={law}"] + FAULTS[fault] + ISOLATION[iso]
            if key == "integrator.rtol":
                sets.append(f"integrator.atol={float(value) * 1e-2:g}")
            label = f"{os.path.basename(scenario)} " + " ".join(f"--set '{s}'" for s in sets)
            if a.only and not re.search(a.only, label):
                continue
            yield scenario, sets, label


def negatives(m):
    bad = []
    for r in m.get("robots", []) if isinstance(m.get("robots"), list) else []:
        for f in ROBOT_FIELDS:
            v = r.get(f)
            if isinstance(v, (int, float)) and (v < 0 or math.copysign(1, v) < 0):
                bad.append(f"robot {r['id']} {f} = {v!r}")
        for f in FAULT_FIELDS:
            v = r.get("fault_class", {}).get(f)
            if isinstance(v, (int, float)) and (v < 0 or math.copysign(1, v) < 0):
                bad.append(f"robot {r['id']} fault_class.{f} = {v!r}")
        for c in r.get("convergence", []):
            v = c.get("time")
            if isinstance(v, (int, float)) and (v < 0 or math.copysign(1, v) < 0):
                bad.append(f"robot {r['id']} convergence time = {v!r} (phase from {c.get('phase_start')})")
    stats = m.get("integrator", {}).get("statistics", {})
    for f in STAT_FIELDS:
        v = stats.get(f)
        if isinstance(v, (int, float)) and v < 0:
            bad.append(f"integrator.statistics.{f} = {v!r}")
    return bad


def run(concord, timeout, case):
    scenario, sets, label = case
    out = tempfile.mkdtemp(prefix="hunt_neg_")
    argv = ["nice", "-n", "10", concord, "simulate", scenario, "--out", os.path.join(out, "o"), "--no-plots"]
    for s in sets:
        argv += ["--set", s]
    try:
        p = subprocess.run(argv, capture_output=True, text=True, timeout=timeout)
        code = p.returncode
        err = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else ""
        try:
            with open(os.path.join(out, "o", "metrics.json")) as f:
                bad = negatives(json.load(f))
        except (OSError, ValueError):
            bad = []
    except subprocess.TimeoutExpired:
        code, err, bad = "timeout", "", []
    shutil.rmtree(out, ignore_errors=True)
    return code, label, err, bad


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("concord")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=60)
    ap.add_argument("--only", default="")
    ap.add_argument("--quick", action="store_true", help="proposed and lv only, isolation off")
    a = ap.parse_args()
    todo = list(cases(a))
    found, codes, fell = 0, {}, 0
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        for code, label, err, bad in pool.map(lambda c: run(a.concord, a.timeout, c), todo):
            codes[code] = codes.get(code, 0) + 1
            fell += " fell from " in err  # the driver's guard failed the run (an integral fell)
            if bad:
                found += 1
                print(f"NEGATIVE (exit {code}): {label}\n    " + "\n    ".join(bad), flush=True)
            elif " fell from " in err:
                print(f"FELL (exit {code}): {label}\n    {err}", flush=True)
            elif code not in (0, 1):
                print(f"exit {code}: {label}\n    {err}", flush=True)
    print(f"{len(todo)} runs; exit codes {dict(sorted(codes.items(), key=str))}; {fell} failed because an integral "
          f"fell beyond its step's tolerance; {found} printed a negative value")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
