"""The compiled module of dtcheck: conversions only, called by dtcheck/__init__.py."""

from typing import Sequence

import numpy as np
import numpy.typing as npt

__version__: str

def dt_into(
    cols: Sequence[npt.NDArray[np.float64]], arith: str, out: npt.NDArray[np.float64]
) -> None:
    """Δt of every point into `out` (eight contiguous 1-D columns, each of
    the length of `out` or of length 1); the GIL is released."""

def dt_text(cols: Sequence[npt.NDArray[np.float64]], arith: str) -> list[str]:
    """Δt of every point with every digit the arithmetic gives."""

def kernel_seconds(
    cols: Sequence[npt.NDArray[np.float64]],
    arith: str,
    out: npt.NDArray[np.float64],
    repeats: int,
) -> float:
    """The best time of `repeats` batch calls on these columns, measured in Rust."""

def verify_json(path: str, precision: int, points: int, seed: int) -> str:
    """The JSON report of a derivation file."""

def scene_json(path: str) -> str:
    """The JSON report of a scene file."""
