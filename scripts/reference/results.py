#!/usr/bin/env python3
"""Independent 50-digit reference values of the results of example
derivations, computed with mpmath, for tests/formula_reference.rs.

    python3 scripts/reference/results.py galusinski-vigneaux > tests/data/galusinski-vigneaux-reference.csv
    python3 scripts/reference/results.py explicit-viscous-limit > tests/data/explicit-viscous-limit-reference.csv
    python3 scripts/reference/results.py capillary-time-step > tests/data/capillary-time-step-reference.csv
    python3 scripts/reference/results.py geostationary-orbit > tests/data/geostationary-orbit-reference.csv

Each formula is written here again, by hand, from the derivation's text
(not read from the file), so that the reference is independent of the
parser and the compiled evaluator. The inputs are binary64 numbers (written
as their shortest round-trip decimals), drawn with a fixed seed: mostly with
moderate exponents, a fifth over the whole binary64 exponent range
(subnormals included), and a few at its extremes (the largest finite value,
the smallest normal and subnormal ones), so that the results cover normal
values, subnormal ones and values beyond the range at both ends. The last
column is the exact result to 50 significant digits.
"""
import random
import struct
import sys

import mpmath

mpmath.mp.dps = 60

EXTREMES = [
    struct.unpack("<d", struct.pack("<Q", 0x7FEFFFFFFFFFFFFF))[0],  # largest finite
    struct.unpack("<d", struct.pack("<Q", 0x0010000000000000))[0],  # smallest normal
    struct.unpack("<d", struct.pack("<Q", 0x0000000000000001))[0],  # smallest subnormal
    struct.unpack("<d", struct.pack("<Q", 0x000FFFFFFFFFFFFF))[0],  # largest subnormal
    1.0,
]


def mp(x):
    return mpmath.mpf(x)


def galusinski_vigneaux(c_2, mu, h, sigma, c_1, rho):
    half_b = mp(c_2) * mp(mu) * mp(h) / (2 * mp(sigma))
    return half_b + mpmath.sqrt(half_b**2 + mp(c_1) * mp(rho) * mp(h) ** 3 / mp(sigma))


def explicit_viscous_limit(h, c, nu_k):
    return 2 * mp(h) ** 2 / (mp(c) * mp(nu_k))


def capillary_time_step(rho_bar, h, sigma):
    return mpmath.sqrt(mp(rho_bar) * mp(h) ** 3 / (2 * mpmath.pi * mp(sigma)))


def geostationary_orbit(g, m, t):
    # The real cube root (mpmath's cbrt of a positive number).
    return mpmath.cbrt(mp(g) * mp(m) * mp(t) ** 2 / (4 * mpmath.pi**2))


# Name: (columns in the formula's input order, function, which columns may be zero, rows, seed)
DERIVATIONS = {
    "galusinski-vigneaux": (
        ["c_2", "mu", "h", "sigma", "c_1", "rho"],
        galusinski_vigneaux,
        {"mu"},
        2000,
        20261220,
    ),
    "explicit-viscous-limit": (["H", "C", "nu_k"], explicit_viscous_limit, set(), 1500, 20261221),
    "capillary-time-step": (["rho_bar", "H", "sigma"], capillary_time_step, set(), 1500, 20261222),
    "geostationary-orbit": (["G", "M", "T"], geostationary_orbit, set(), 1500, 20261223),
}


def main():
    name = sys.argv[1]
    columns, function, zeros, rows, seed = DERIVATIONS[name]
    rng = random.Random(seed)

    def binary64(exponent):
        mantissa = rng.getrandbits(52)
        if exponent < -1022:
            bits = max(exponent + 1074, 0)
            lead = 1 << bits
            return struct.unpack("<d", struct.pack("<Q", lead | (mantissa & (lead - 1))))[0]
        return struct.unpack("<d", struct.pack("<Q", ((exponent + 1023) << 52) | mantissa))[0]

    def value(column):
        r = rng.random()
        if column in zeros and r < 0.05:
            return 0.0
        if r < 0.08:
            return rng.choice(EXTREMES)
        if r < 0.8:
            return binary64(rng.randint(-40, 40))
        return binary64(rng.randint(-1074, 1023))

    print(",".join(columns + ["result"]))
    for _ in range(rows):
        xs = [value(c) for c in columns]
        y = function(*xs)
        print(",".join([repr(x) for x in xs] + [mpmath.nstr(y, 50, min_fixed=0, max_fixed=0)]))


main()
