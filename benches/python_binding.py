"""The cost of the Python binding at 10⁶ elements: dtcheck.dt on eight
contiguous float64 arrays (into a reused `out`) against the same batch call timed inside Rust
(`_dtcheck.kernel_seconds`), in one process and one run, best of REPEATS.

    make python && python3 benches/python_binding.py [N] [REPEATS]
"""

import sys
import time

import numpy as np

import dtcheck
from dtcheck import _dtcheck

n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 20
rng = np.random.default_rng(14)
cols = [
    rng.uniform(0.1, 1.0, n), rng.uniform(0.1, 1.0, n), rng.uniform(1.0, 10.0, n),
    10.0 ** rng.uniform(-7, -2, n), rng.uniform(0.01, 1.5, n),
    rng.integers(1, 3, n).astype(np.float64), 10.0 ** rng.uniform(-5, 1, n),
    rng.uniform(500, 14000, n),
]
out = np.empty(n)
print(f"{n} points, best of {repeats}")
print(f"{'arith':10} {'ns/pt binding':>14} {'ns/pt in Rust':>14} {'overhead':>9}")
for arith in ("f64", "correct", "f64-naive"):
    # Interleaved, so that both see the same machine (it may be shared).
    inner = best = float("inf")
    for _ in range(repeats):
        inner = min(inner, _dtcheck.kernel_seconds(cols, arith, out, 1))
        start = time.perf_counter()
        dtcheck.dt(*cols, arith=arith, out=out)
        best = min(best, time.perf_counter() - start)
    print(f"{arith:10} {best / n * 1e9:14.2f} {inner / n * 1e9:14.2f} {best / inner - 1:9.1%}")
