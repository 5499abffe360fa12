"""dtcheck.dt over NumPy arrays: the values, the broadcasting, the
arithmetics and the errors."""

import numpy as np
import pytest

import dtcheck
from dtcheck import _column

WATER = dict(A=0.5, B=0.5, C=4.0, H=1e-3, sigma=0.0728, nu=2, eta=1e-3, rho=998.2)
# The correctly rounded Δt of the README's water point (dtcheck eval ... --arith correct).
WATER_DT = 0.0013126147641194415


def naive(A, B, C, H, sigma, nu, eta, rho):
    b = A * B * C * eta * H / (sigma * nu)
    c = A * B * rho * H**3 / (sigma * nu)
    return b / 2 + np.sqrt(b * b / 4 + c)


def sweep(n=10_000, seed=5):
    rng = np.random.default_rng(seed)
    return dict(
        A=rng.uniform(0.1, 1.0, n),
        B=rng.uniform(0.1, 1.0, n),
        C=rng.uniform(1.0, 10.0, n),
        H=10.0 ** rng.uniform(-7, -1, n),
        sigma=rng.uniform(0.01, 1.5, n),
        nu=rng.integers(1, 3, n).astype(np.float64),
        eta=10.0 ** rng.uniform(-5, 1, n),
        rho=rng.uniform(500, 14000, n),
    )


def test_a_scalar_point_gives_a_float_and_the_correctly_rounded_value():
    assert dtcheck.dt(**WATER, arith="correct") == WATER_DT
    got = dtcheck.dt(**WATER)
    assert isinstance(got, float)
    assert abs(got - WATER_DT) <= np.spacing(WATER_DT)


def test_f64_agrees_with_the_formula_within_a_few_ulp_and_correct_within_one():
    p = sweep()
    want = naive(**p)
    for arith, ulps in (("f64", 4), ("correct", 4), ("f64-naive", 8)):
        got = dtcheck.dt(**p, arith=arith)
        assert got.shape == want.shape and got.dtype == np.float64
        assert np.all(np.abs(got - want) <= ulps * np.spacing(want)), arith
    f64 = dtcheck.dt(**p)
    correct = dtcheck.dt(**p, arith="correct")
    assert np.all(np.abs(f64 - correct) <= np.spacing(correct))


def test_correct_is_the_nearest_binary64_of_the_mpfr_digits():
    p = {k: v[:300] for k, v in sweep().items()}
    correct = dtcheck.dt(**p, arith="correct")
    digits = dtcheck.dt(**p, arith="mpfr:256")
    assert digits.dtype == object and all(isinstance(s, str) for s in digits)
    # Python reads a decimal string correctly rounded.
    assert np.array_equal(correct, np.array([float(s) for s in digits]))


def test_intervals_enclose_the_correctly_rounded_value():
    texts = dtcheck.dt(**{**WATER, "H": np.array([1e-4, 1e-3])}, arith="interval:128")
    for text, h in zip(texts, [1e-4, 1e-3]):
        lo, hi = (float(x) for x in text.strip("[]").split(","))
        want = dtcheck.dt(**{**WATER, "H": h}, arith="correct")
        assert lo <= want <= hi and hi - lo < 1e-30


def test_mpfr_keeps_more_digits_than_binary64():
    text = dtcheck.dt(**WATER, arith="mpfr:256")
    assert isinstance(text, str) and text.startswith("1.31261476411944")
    assert len(text.replace(".", "").split("e")[0]) > 70


def test_arguments_broadcast_like_numpy():
    H = np.logspace(-6, -2, 5)
    eta = np.array([[0.0], [1e-3], [1.0]])
    got = dtcheck.dt(0.5, 0.5, 4.0, H, 0.0728, 2, eta, 998.2)
    assert got.shape == (3, 5)
    for i in range(3):
        for j in range(5):
            point = dict(WATER, H=H[j], eta=eta[i, 0])
            assert got[i, j] == dtcheck.dt(**point)
    # Δt grows with H and with η.
    assert np.all(np.diff(got, axis=1) > 0) and np.all(np.diff(got, axis=0) > 0)
    strings = dtcheck.dt(0.5, 0.5, 4.0, H, 0.0728, 2, eta, 998.2, arith="mpfr:64")
    assert strings.shape == (3, 5)
    assert dtcheck.dt(**{**WATER, "H": np.array([])}).shape == (0,)


def test_contiguous_float64_columns_are_read_in_place_and_others_converted():
    a = np.linspace(1e-6, 1e-3, 1000)
    assert np.shares_memory(_column(a, a.shape), a)
    strided = np.linspace(1e-6, 1e-3, 2000)[::2]
    assert not np.shares_memory(_column(strided, strided.shape), strided)
    assert np.array_equal(
        dtcheck.dt(**{**WATER, "H": strided}), dtcheck.dt(**{**WATER, "H": strided.copy()})
    )
    ints = dtcheck.dt(**{**WATER, "nu": np.array([1, 2])})
    assert ints[0] > ints[1]


def test_no_limit_is_infinity():
    got = dtcheck.dt(**{**WATER, "sigma": np.array([0.0728, 0.0])})
    assert np.isfinite(got[0]) and got[1] == np.inf
    assert dtcheck.dt(**{**WATER, "nu": 0}) == np.inf
    assert dtcheck.dt(**{**WATER, "nu": 0}, arith="mpfr:100") == "inf"


@pytest.mark.parametrize(
    "name, value, words",
    [
        ("H", -1e-3, "H = -0.001 must be greater than zero"),
        ("sigma", np.nan, "not a finite number"),
        ("nu", 3, "must be 0, 1 or 2"),
        ("eta", -1.0, "must not be negative"),
    ],
)
def test_a_bad_point_is_refused_with_its_index(name, value, words):
    column = np.full(2000, WATER[name], dtype=np.float64)
    column[1500] = value
    for arith in ("f64", "correct", "mpfr:64"):
        with pytest.raises(ValueError, match="point 1500") as e:
            dtcheck.dt(**{**WATER, name: column}, arith=arith)
        assert words in str(e.value)


def test_an_unknown_arithmetic_is_refused():
    with pytest.raises(ValueError, match="unknown arithmetic"):
        dtcheck.dt(**WATER, arith="f128")
    with pytest.raises(ValueError, match="bits"):
        dtcheck.dt(**WATER, arith="mpfr:many")


def test_out_receives_the_result_in_place():
    H = np.logspace(-6, -2, 7)
    out = np.zeros(7)
    got = dtcheck.dt(**{**WATER, "H": H}, out=out)
    assert got is out and np.array_equal(out, dtcheck.dt(**{**WATER, "H": H}))
    with pytest.raises(ValueError, match="shape"):
        dtcheck.dt(**{**WATER, "H": H}, out=np.zeros(3))
    with pytest.raises(ValueError, match="binary"):
        dtcheck.dt(**{**WATER, "H": H}, arith="mpfr:64", out=out)
