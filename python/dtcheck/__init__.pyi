"""Type hints of the Python package dtcheck (see __init__.py for the docs)."""

import os
from typing import Any, Optional, Union

import numpy as np
import numpy.typing as npt

__version__: str
BINARY_ARITHMETICS: tuple[str, ...]

ArrayLike = Union[float, int, npt.ArrayLike]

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
    out: Optional[npt.NDArray[np.float64]] = None,
) -> Union[npt.NDArray[np.float64], npt.NDArray[np.object_], float, str]:
    """Δt of the bound (1.9) for every point of the broadcast arguments:
    float64 for f64, correct, f64-naive and f32; decimal strings for dd,
    mpfr:BITS and interval:BITS."""

def verify(
    path: Union[str, os.PathLike[str]],
    *,
    precision: int = 256,
    points: int = 24,
    seed: int = 1,
) -> dict[str, Any]:
    """The JSON report of `dtcheck verify --format json` as a dict."""

def scene(path: Union[str, os.PathLike[str]]) -> dict[str, Any]:
    """The report of one scene file, as `dtcheck scene --format json` gives it."""
