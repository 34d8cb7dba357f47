#!/usr/bin/python3
"""The peer a Python user would pick for concord's LMIs: CVXOPT (Debian python3-cvxopt) solving the
problems `concord synth --export-sdpa DIR` writes in SDPA's sparse format (.dat-s).

  /usr/bin/python3 bench/peers/cvxopt_lmi.py FILE.dat-s [FILE.dat-s ...]

prints one line per file: its name, CVXOPT's status, the primal objective c^T x (SDPA's primal,
minimise c^T x subject to sum_k x_k F_k - F_0 >= 0), the dual objective, and the milliseconds of
the solve (reading excluded). Exit 1 when a file is not solved to 'optimal'.
"""
import re
import sys
import time

from cvxopt import matrix, solvers, spmatrix


def read_sdpa_sparse(path):
    """(c, blocks, entries): entries are (k, block, i, j, value), 1-based as in the file."""
    with open(path) as f:
        lines = [l for l in f if not l.lstrip().startswith(('"', '*'))]
    # Separators of SDPA's format: commas, braces, parentheses and '=' comments after the numbers.
    tokens = lambda l: [t for t in re.split(r"[\s,{}()]+", l.split("=")[0]) if t]
    m = int(tokens(lines[0])[0])
    nblocks = int(tokens(lines[1])[0])
    blocks = [int(t) for t in tokens(lines[2])][:nblocks]
    rest = [t for l in lines[3:] for t in tokens(l)]
    c = [float(t) for t in rest[:m]]
    nums = rest[m:]
    entries = [(int(nums[p]), int(nums[p + 1]), int(nums[p + 2]), int(nums[p + 3]), float(nums[p + 4]))
               for p in range(0, len(nums) - 4, 5)]
    return c, blocks, entries


def to_cvxopt(c, blocks, entries):
    """CVXOPT's sdp(c, Gl, hl, Gs, hs): s = h - G x >= 0 with h = -F_0 and G x = -sum x_k F_k."""
    m = len(c)
    lp = [b for b, size in enumerate(blocks, 1) if size < 0]
    lp_offset, off = {}, 0
    for b in lp:
        lp_offset[b] = off
        off += -blocks[b - 1]
    nl = off
    Gl = [[0.0] * m for _ in range(nl)]
    hl = [0.0] * nl
    Gs = {b: [[0.0] * (size * size) for _ in range(m)] for b, size in enumerate(blocks, 1) if size > 0}
    hs = {b: [0.0] * (size * size) for b, size in enumerate(blocks, 1) if size > 0}
    for k, b, i, j, v in entries:
        size = blocks[b - 1]
        if size < 0:
            r = lp_offset[b] + i - 1
            if k == 0:
                hl[r] -= v
            else:
                Gl[r][k - 1] -= v
            continue
        for (a, d) in {(i - 1, j - 1), (j - 1, i - 1)}:
            idx = d * size + a  # column-major
            if k == 0:
                hs[b][idx] -= v
            else:
                Gs[b][k - 1][idx] -= v
    sdp_blocks = sorted(Gs)
    args = dict(c=matrix(c))
    if nl:
        args["Gl"] = matrix([[Gl[r][k] for r in range(nl)] for k in range(m)], (nl, m))
        args["hl"] = matrix(hl)
    args["Gs"] = [matrix(Gs[b], (blocks[b - 1] ** 2, m)) for b in sdp_blocks]
    args["hs"] = [matrix(hs[b], (blocks[b - 1], blocks[b - 1])) for b in sdp_blocks]
    return args


def main(paths):
    solvers.options["show_progress"] = False
    solvers.options["abstol"] = 1e-9
    solvers.options["reltol"] = 1e-9
    solvers.options["feastol"] = 1e-9
    failed = 0
    for path in paths:
        args = to_cvxopt(*read_sdpa_sparse(path))
        t0 = time.perf_counter()
        try:
            sol = solvers.sdp(**args)
        except (ArithmeticError, ValueError) as e:  # CVXOPT's own numerical failures
            sol = {"status": "error:" + type(e).__name__, "primal objective": float("nan"),
                   "dual objective": float("nan")}
        ms = 1e3 * (time.perf_counter() - t0)
        failed += sol["status"] != "optimal"
        print(f"{path} {sol['status']} {sol['primal objective']!r} {sol['dual objective']!r} {ms:.3f}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
