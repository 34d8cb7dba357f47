#!/usr/bin/python3
"""Writes a large scenario for measuring outputs before the generators land (issue 10).

usage: make_scenario.py N DIR [--horizon T] [--k K]

DIR/net_N.yaml: robots 1..N (mass 1, or seeded masses in [0.2, 10]), robot i hears its k nearest
predecessors (inline edges, the leader pinning robot 1), the proposed law, no faults, dopri5 at
rtol 1e-6, output.dt 0.1; DIR/net_N_gains.yaml: one entry per robot (robot 1's entry of
data/scenarios/three_robots_gains.yaml for all).
"""
import argparse
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
GAINS = os.path.join(HERE, "..", "..", "data", "scenarios", "three_robots_gains.yaml")


def robot_one_entry():
    lines = open(GAINS).read().splitlines()
    start = next(k for k, l in enumerate(lines) if l.strip() == "1:")
    body = []
    for l in lines[start + 1:]:
        if l.startswith("  ") and not l.startswith("    ") :
            break
        body.append(l)
    return body


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("n", type=int)
    ap.add_argument("dir")
    ap.add_argument("--horizon", type=float, default=100)
    ap.add_argument("--k", type=int, default=3)
    ap.add_argument("--random-masses", action="store_true",
                    help="masses uniform in [0.2, 10] (the gains stay robot 1's: a stiffer, slower run)")
    a = ap.parse_args()
    os.makedirs(a.dir, exist_ok=True)
    rng = random.Random(1)
    name = f"net_{a.n}"
    with open(os.path.join(a.dir, name + "_gains.yaml"), "w") as g:
        g.write("schema: concord.gains/1\nconvention: paper\nrobots:\n")
        body = "\n".join(robot_one_entry())
        for i in range(1, a.n + 1):
            g.write(f"  {i}:\n{body}\n")
    with open(os.path.join(a.dir, name + ".yaml"), "w") as f:
        f.write(f"name: {name}\nhorizon: {a.horizon:g}\nleader: {{mass: 0.5, u: [1, 0]}}\nrobots:\n")
        for i in range(1, a.n + 1):
            mass = rng.uniform(0.2, 10) if a.random_masses else 1.0
            f.write(f"  {i}: {{mass: {mass:.3f}}}\n")
        edges = [f"[{i}, {j}]" for i in range(2, a.n + 1) for j in range(max(1, i - a.k), i)]
        f.write("topology:\n  pinning: {1: 1}\n  edges: [" + ", ".join(edges) + "]\n")
        f.write(f"gains: {name}_gains.yaml\nlaw: {{name: proposed}}\nfaults: {{enabled: false}}\n")
        f.write("integrator: {name: dopri5, rtol: 1.0e-6, atol: 1.0e-8}\noutput: {dt: 0.1}\n")


if __name__ == "__main__":
    main()
