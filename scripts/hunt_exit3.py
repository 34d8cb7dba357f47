#!/usr/bin/python3
"""Throws edge values at every numeric scenario key via --set for simulate, synth and verify and
lists the runs that end in exit 3 (a bug), a crash (a signal) or a timeout (issue 11).

    scripts/hunt_exit3.py CONCORD [--jobs 2] [--timeout 20] [--only REGEX]

Every run uses horizon 2 (the horizon key itself excepted) so that the whole hunt takes minutes.
"""
import argparse, concurrent.futures, os, re, shutil, subprocess, sys, tempfile

SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PAPER = os.path.join(SRC, "data/paper/scenario.yaml")
PLATOON = os.path.join(SRC, "data/scenarios/platoon.yaml")

SCALARS = ["0", "-0", "-1", "1e308", "-1e308", "1e-308", "5e-324", "1e300", "1e-300",
           "9007199254740993", "1e19", "-1e19", "2147483648", "[]", "[1, 2]"]
VECTORS = ["[]", "[1, 2]", "[1e308, 1e308, 1e308, 1e308]", "[1e-308, 0, 0, 0]", "[5e-324, 5e-324, 5e-324, 5e-324]",
           "[1e300, 0, -1e300, 0]", "[[1]]", "0"]

PAPER_KEYS = {
    "horizon": SCALARS, "leader.mass": SCALARS, "leader.u": VECTORS, "leader.x0": VECTORS,
    "state.px_index": SCALARS, "state.vx_index": SCALARS,
    "robots.1.mass": SCALARS, "robots.1.x0": VECTORS, "robots.1.offset": VECTORS,
    "law.r": SCALARS, "law.phi": SCALARS, "law.c0": SCALARS, "law.beta0": SCALARS, "law.hu_feedforward": SCALARS,
    "faults.scale": SCALARS, "faults.robot_scale.2": SCALARS, "faults.noise_sigma": SCALARS,
    "faults.seed": SCALARS, "faults.sample_period": SCALARS,
    "lyapunov.gamma1": SCALARS, "lyapunov.gamma2": SCALARS,
    "integrator.rtol": SCALARS, "integrator.atol": SCALARS, "integrator.step": SCALARS,
    "integrator.max_steps": SCALARS, "integrator.max_step": SCALARS,
    "output.dt": SCALARS, "output.decimate": SCALARS, "metrics.band": SCALARS,
    "isolation.threshold": SCALARS, "isolation.dwell": SCALARS,
}
PLATOON_KEYS = {
    "agents.n": SCALARS, "agents.seed": SCALARS, "agents.mass": SCALARS,
    "topology.k": SCALARS, "topology.seed": SCALARS, "topology.weights": SCALARS,
}
# Structured keys: lists of maps whose items carry counts, ids, times and weights.
STRUCTURED = {
    PAPER: [
        "faults.placement=[{count: 1e9, seed: 1, type: constant, window: [0, 1]}]",
        "faults.placement=[{count: 0, seed: 1, type: constant, window: [0, 1]}]",
        "faults.placement=[{count: 6, seed: 1, type: constant, window: [0, 1]}]",
        "faults.placement=[{robots: [1e19], type: constant, window: [0, 1]}]",
        "faults.placement=[{robots: [], type: constant, window: [0, 1]}]",
        "faults.placement=[{robots: [1], type: ramp, window: [0, 1e308], slope: 1e308}]",
        "output.robots=1-1000000000", "output.robots=[0]", "output.robots=[-1]", "output.robots=5-1",
        "output.robots=[]", "output.decimate=1e15",
        "topology_edits=[{t: 1, add: [[1, 2, 1e308]]}]", "topology_edits=[{t: 0, add: [[1, 2]]}]",
        "topology_edits=[{t: 1e308, add: [[1, 2]]}]", "topology_edits=[{t: 1, remove: [[1, 1]]}]",
        "topology_edits=[{t: 1, add: [[1, 9]]}]", "topology_edits=[{t: 1, add: [[2, 0, 5e-324]]}]",
        "faults.signals=[{robot: 1e19, component: vx, window: [0, 1], constant: 1}]",
        "faults.signals=[{robot: 1, component: 99, window: [0, 1], constant: 1}]",
        "faults.signals=[{robot: 1, component: vx, window: [1, 0], constant: 1}]",
        "faults.signals=[{robot: 1, component: vx, window: [0, 1e308], constant: 1}]",
        "faults.signals=[{robot: 1, component: vx, window: [0, 1], noise: {sigma: 1e308, stream: 1e19}}]",
        "topology=random:18446744073709551616", "topology={generator: grid, k: 2147483647}",
        "law.name=lv", "law={name: hu, hu_feedforward: 1e38}", "isolation={enabled: true, threshold: 1e-300, dwell: 1e308}",
        "isolation={enabled: true, signal: u, threshold: 5e-324, dwell: 0}",
        "robots.1.A=[[0, 0, 1e38, 0], [0, 0, 0, 1], [0, 0, 0, 0], [0, 0, 0, 0]]",
        "metrics.band=1e308", "lyapunov.gamma1={all: 1, 9: 2}",
    ],
    PLATOON: [
        "topology={generator: knearest, k: 2147483647}", "topology={generator: tree, k: 2147483647}",
        "topology={generator: random, k: 0, seed: 18446744073709551615}", "topology={generator: grid, k: 1}",
        "agents.mass={distribution: loguniform, min: 1e-300, max: 1e300}",
        "agents.mass={distribution: uniform, min: 5e-324, max: 5e-324}",
        "faults.placement=[{count: 21, seed: 1, type: noisy, window: [0, 1]}]",
    ],
}
COMMANDS = {"simulate": ["--no-plots"], "verify": [], "synth": ["--backend", "care"]}


def cases(only):
    for scenario, sets_list in STRUCTURED.items():
        for v in sets_list:
            for cmd in ("simulate", "verify", "synth"):
                sets = ["horizon=2", v]
                label = f"{cmd} {os.path.basename(scenario)} " + " ".join(f"--set '{s}'" for s in sets)
                if only and not re.search(only, label): continue
                yield cmd, scenario, sets, label
    for scenario, keys in ((PAPER, PAPER_KEYS), (PLATOON, PLATOON_KEYS)):
        for key, values in keys.items():
            for v in values:
                for cmd in COMMANDS:
                    sets = ([] if key == "horizon" else ["horizon=2"]) + [f"{key}={v}"]
                    if key.startswith("isolation."): sets.append("isolation.enabled=true")
                    if key.startswith("integrator.step") or key == "integrator.max_steps":
                        sets.append("integrator.name=rk4")
                    label = f"{cmd} {os.path.basename(scenario)} " + " ".join(f"--set '{s}'" for s in sets)
                    if only and not re.search(only, label): continue
                    yield cmd, scenario, sets, label


def run(concord, timeout, case):
    cmd, scenario, sets, label = case
    out = tempfile.mkdtemp(prefix="hunt_")
    argv = [concord, cmd, scenario, "--out", os.path.join(out, "o")] + COMMANDS[cmd]
    for s in sets: argv += ["--set", s]
    try:
        p = subprocess.run(argv, capture_output=True, text=True, timeout=timeout)
        code, err = p.returncode, p.stderr.strip().splitlines()[-1:] if p.stderr.strip() else [""]
    except subprocess.TimeoutExpired:
        code, err = "timeout", [""]
    shutil.rmtree(out, ignore_errors=True)
    return code, label, err[0]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("concord")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=20)
    ap.add_argument("--only", default="")
    a = ap.parse_args()
    todo = list(cases(a.only))
    bad = 0
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        for code, label, err in pool.map(lambda c: run(a.concord, a.timeout, c), todo):
            if code == 3 or code == "timeout" or (isinstance(code, int) and code < 0):
                bad += 1
                print(f"{code}: {label}\n    {err}", flush=True)
    print(f"{len(todo)} runs, {bad} ended in exit 3, a signal or a timeout")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
