"""dtcheck: the surface-tension time-step bound (1.9) of a meshfree
particle method, over NumPy arrays, in any arithmetic.

    Δt < b/2 + √(b²/4 + c),  b = A·B·C·η·H/(σ·ν),  c = A·B·ρ·H³/(σ·ν)

>>> import dtcheck, numpy as np
>>> H = np.logspace(-6, -2, 5)
>>> dtcheck.dt(0.5, 0.5, 4.0, H, 0.0728, 2, 1e-3, 998.2)       # doctest: +SKIP
array([...])

- :func:`dt` broadcasts its eight arguments like a NumPy ufunc and runs
  the library's vectorised batch kernels with the GIL released
  (contiguous float64 arrays are read in place, never copied).
- :func:`verify` certifies a derivation file and returns the JSON report
  of ``dtcheck verify --format json`` as a dict.
- :func:`scene` evaluates a scene file, as ``dtcheck scene --format json``.
"""

from __future__ import annotations

import json
import os
from typing import Any, Union

import numpy as np

from . import _dtcheck

__all__ = ["dt", "verify", "scene", "BINARY_ARITHMETICS", "__version__"]
__version__: str = _dtcheck.__version__

#: The arithmetics whose Δt is a binary64 number (a float64 array).
BINARY_ARITHMETICS = ("f64", "f64-naive", "correct", "f32")

ArrayLike = Union[float, int, np.ndarray, "list[float]"]


def _column(x: Any, shape: tuple[int, ...]) -> np.ndarray:
    """One parameter as the flat float64 array the kernels read: the array
    itself when it already has the broadcast shape and is C-contiguous
    float64 (a view, no copy), one element for a constant, otherwise the
    broadcast materialised once."""
    a = np.asarray(x, dtype=np.float64)
    if a.size == 1:
        return a.reshape(1)
    if a.shape == shape and a.flags.c_contiguous:
        return a.reshape(-1)
    return np.ascontiguousarray(np.broadcast_to(a, shape)).reshape(-1)


def dt(
    A: ArrayLike,
    B: ArrayLike,
    C: ArrayLike,
    H: ArrayLike,
    sigma: ArrayLike,
    nu: ArrayLike,
    eta: ArrayLike,
    rho: ArrayLike,
    arith: str = "f64",
    out: "np.ndarray | None" = None,
) -> Union[np.ndarray, float, str]:
    """Δt of the bound (1.9) for every point of the broadcast arguments.

    Parameters: A, B, C > 0 (the model's constants), H > 0 (particle
    spacing, m), sigma ≥ 0 (surface tension, N/m), nu ∈ {0, 1, 2} (space
    dimensions minus one), eta ≥ 0 (dynamic viscosity, Pa·s), rho > 0
    (density, kg/m³); scalars or arrays of any broadcastable shapes.

    arith: ``"f64"`` (default; within 1 ulp of the exact bound),
    ``"correct"`` (correctly rounded binary64), ``"f64-naive"`` (the
    formula as written), ``"f32"``: a float64 array. ``"dd"``,
    ``"mpfr:BITS"`` (e.g. ``"mpfr:256"``) and ``"interval:BITS"``: an
    object array of decimal strings with every digit the arithmetic gives
    (an enclosure ``"[lo, hi]"`` for an interval).

    Where there is no limit (sigma·nu = 0) Δt is ``inf`` (``"inf"``). In a
    binary arithmetic a Δt beyond the binary64 range is ``inf`` or ``0``.
    All-scalar arguments give a scalar (float or str).

    out: for a binary arithmetic, a C-contiguous float64 array of the
    broadcast shape to write into (and return), instead of a new one.

    Raises ValueError for a parameter outside its domain (naming the
    point's flat index) or an unknown arithmetic.
    """
    args = (A, B, C, H, sigma, nu, eta, rho)
    shape = np.broadcast_shapes(*(np.shape(x) for x in args))
    cols = [_column(x, shape) for x in args]
    n = int(np.prod(shape, dtype=np.int64))
    if n == 0:
        cols = [c[:0] for c in cols]
    if arith.strip() in BINARY_ARITHMETICS:
        if out is None:
            out = np.empty(shape, dtype=np.float64)
        elif out.shape != shape or out.dtype != np.float64 or not out.flags.c_contiguous:
            raise ValueError(f"out must be a C-contiguous float64 array of shape {shape}")
        _dtcheck.dt_into(cols, arith, out.reshape(-1))
        return float(out) if not shape else out
    if out is not None:
        raise ValueError(f"out is for the binary arithmetics {BINARY_ARITHMETICS}, not {arith}")
    texts = _dtcheck.dt_text(cols, arith)
    if len(texts) < n:
        # Every column was a constant: one evaluation for all points.
        texts = texts * n
    if not shape:
        return texts[0]
    out = np.empty(n, dtype=object)
    out[:] = texts
    return out.reshape(shape)


def verify(
    path: Union[str, os.PathLike],
    *,
    precision: int = 256,
    points: int = 24,
    seed: int = 1,
) -> dict:
    """Certify the derivation file at ``path`` and return the report as
    ``dtcheck verify --format json`` prints it (schema: docs/verify-json.md),
    as a dict. ``report["steps"]`` holds one verdict per step.

    Raises ValueError with the rendered diagnostics (file:line:column) for a
    file that does not parse, OSError for one that cannot be read.
    """
    if not 53 <= precision <= 8192:
        raise ValueError(f"precision {precision} is outside 53..8192 bits")
    if not 1 <= points <= 10000:
        raise ValueError(f"points {points} is outside 1..10000")
    return json.loads(_dtcheck.verify_json(os.fspath(path), precision, points, seed))


def scene(path: Union[str, os.PathLike]) -> dict:
    """Evaluate the scene file at ``path`` (TOML; derivation/scenes/README.md)
    and return its report as one entry of ``dtcheck scene --format json
    --no-timing`` gives it, as a dict.

    Raises ValueError with the rendered errors for an invalid scene.
    """
    return json.loads(_dtcheck.scene_json(os.fspath(path)))
