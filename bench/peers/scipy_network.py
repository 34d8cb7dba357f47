#!/usr/bin/python3
"""The peer a user would write instead of concord: the same closed loop in NumPy/SciPy.

Reads a network written by bench_scale (network.json: agents, CSR in-neighbours, pinning, gains,
the proposed law's options), integrates the paper's law (4) as concord reads it by default
(eta-form sums, w = xi^T P xi, leakage -phi (c - 1)^2) with scipy's DOP853, and prints one JSON
line of figures. Vectorised over robots: the graph is a scipy.sparse CSR matrix, the per-robot
4 x 4 products are einsum calls; there is no Python loop over robots. The state carries the
per-robot ISE of v_x (as concord's metric quadratures do, under the same error control).

Run by Debian's interpreter (/usr/bin/python3: python3-numpy, python3-scipy).
"""
import argparse
import json
import sys
import time

import numpy as np
import scipy.sparse as sp
from scipy.integrate import solve_ivp


def load(path):
    with open(path) as f:
        d = json.load(f)
    net = {}
    net["horizon"] = float(d["horizon"])
    net["output_dt"] = float(d["output_dt"])
    net["atol"] = float(d["atol"])
    n, m = int(d["n"]), int(d["m"])
    net["n"], net["m"] = n, m
    L = d["leader"]
    net["A0"] = np.array(L["A"], dtype=float).reshape(n, n)
    net["B0"] = np.array(L["B"], dtype=float).reshape(n, m)
    net["x00"] = np.array(L["x0"], dtype=float)
    net["u0"] = np.array(L["u"], dtype=float)
    F = d["followers"]
    N = int(F["count"])
    net["N"] = N
    net["A"] = np.array(F["A"], dtype=float).reshape(N, n, n)
    net["B"] = np.array(F["B"], dtype=float).reshape(N, n, m)
    net["x0"] = np.array(F["x0"], dtype=float).reshape(N, n)
    net["offset"] = np.array(F["offset"], dtype=float).reshape(N, n)
    net["vx"] = int(F["vx_index"])
    G = d["graph"]
    adj = sp.csr_matrix((np.array(G["weights"], dtype=float), np.array(G["cols"], dtype=np.int64),
                         np.array(G["rows"], dtype=np.int64)), shape=(N, N))
    g = np.array(G["pinning"], dtype=float)
    deg = np.asarray(adj.sum(axis=1)).ravel()
    # eta = (L + G) xi with L = D - Adj: one sparse product per evaluation.
    net["LG"] = (sp.diags(deg + g) - adj).tocsr()
    K = d["gains"]
    net["P"] = np.array(K["P"], dtype=float).reshape(N, n, n)
    net["K"] = np.array(K["K"], dtype=float).reshape(N, m, n)
    net["Gamma"] = np.array(K["Gamma"], dtype=float).reshape(N, n, n)
    law = d["law"]
    if law["name"] != "proposed":
        raise SystemExit("scipy_network.py: only the proposed law is written here, found " + law["name"])
    net["r"] = np.array(law["r"], dtype=float)
    net["phi"] = np.array(law["phi"], dtype=float)
    net["c0"] = np.array(law["c0"], dtype=float)
    net["beta0"] = np.array(law["beta0"], dtype=float)
    return net


def make_rhs(net):
    n, N = net["n"], net["N"]
    A0, B0, u0 = net["A0"], net["B0"], net["u0"]
    A, B, P, K, Gam = net["A"], net["B"], net["P"], net["K"], net["Gamma"]
    D, LG, r, phi, vx = net["offset"], net["LG"], net["r"], net["phi"], net["vx"]
    Bt = np.ascontiguousarray(np.transpose(B, (0, 2, 1)))  # N x m x n
    drift0 = B0 @ u0
    nx = n * (N + 1)

    def rhs(t, y):
        x0 = y[:n]
        X = y[n:nx].reshape(N, n)
        c = y[nx:nx + N]
        beta = y[nx + N:nx + 2 * N]
        xi = X - x0 - D
        eta = LG @ xi
        w = np.einsum("ij,ijk,ik->i", xi, P, xi)
        ke = np.einsum("imk,ik->im", K, eta)
        bx = np.einsum("imk,ik->im", Bt, X)
        u = beta[:, None] * bx + (c + w)[:, None] * ke
        dX = np.einsum("ijk,ik->ij", A, X) + np.einsum("ijm,im->ij", B, u)
        dc = -phi * (c - 1.0) ** 2 + np.einsum("ij,ijk,ik->i", eta, Gam, eta)
        db = r * np.einsum("im,im->i", bx, ke)
        ev = X[:, vx] - x0[vx]
        return np.concatenate((A0 @ x0 + drift0, dX.ravel(), dc, db, ev * ev))

    return rhs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("network", help="network.json written by bench_scale")
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--atol", type=float, help="default: the scenario's (network.json)")
    ap.add_argument("--method", default="DOP853")
    ap.add_argument("--out", help="write the trajectory on the output grid here (.npy)")
    args = ap.parse_args()

    start = time.perf_counter()
    net = load(args.network)
    if args.atol is None:
        args.atol = net["atol"]
    n, N = net["n"], net["N"]
    y0 = np.concatenate((net["x00"], net["x0"].ravel(), net["c0"], net["beta0"], np.zeros(N)))
    rhs = make_rhs(net)
    T, dt = net["horizon"], net["output_dt"]
    grid = np.linspace(0.0, T, int(round(T / dt)) + 1) if args.out else None
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, T), y0, method=args.method, rtol=args.rtol, atol=args.atol, t_eval=grid)
    t1 = time.perf_counter()
    if not sol.success:
        print(json.dumps({"status": "failed", "message": sol.message}))
        return 1
    if args.out:
        np.save(args.out, sol.y[: n * (N + 1) + 2 * N].T)
    ise = sol.y[n * (N + 1) + 2 * N:, -1]
    steps = len(sol.t) - 1 if grid is None else None  # with t_eval, sol.t is the grid
    print(json.dumps({
        "status": "ok", "N": N, "method": args.method, "rtol": args.rtol, "atol": args.atol,
        "rhs_evals": int(sol.nfev), "steps": steps, "integrate_s": t1 - t0,
        "whole_s": time.perf_counter() - start, "ise_total": float(np.sum(ise)),
        "ise": [float(v) for v in ise] if N <= 10 else None,
    }))
    return 0


if __name__ == "__main__":
    sys.exit(main())
