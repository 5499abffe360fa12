#!/usr/bin/env python3
"""Independent 50-digit reference values of the capillary-wave period
T = sqrt(rho*lambda^3/(2*pi*sigma)) (derivation/examples/capillary-wave-period.deriv),
computed with mpmath, for tests/formula_reference.rs.

The inputs are binary64 numbers (written as their shortest round-trip
decimals), drawn over the whole binary64 exponent range with a fixed seed,
so that the results cover normal values, subnormal ones, and values beyond
the range at both ends. Run: python3 scripts/reference/capillary_wave.py > tests/data/capillary-wave-reference.csv
"""
import random
import struct

import mpmath

mpmath.mp.dps = 60
rng = random.Random(20261215)


def binary64(exponent):
    mantissa = rng.getrandbits(52)
    if exponent < -1022:
        bits = max(exponent + 1074, 0)
        lead = 1 << bits
        return struct.unpack("<d", struct.pack("<Q", lead | (mantissa & (lead - 1))))[0]
    return struct.unpack("<d", struct.pack("<Q", ((exponent + 1023) << 52) | mantissa))[0]


def exponent():
    if rng.random() < 0.6:
        return rng.randint(-40, 40)
    return rng.randint(-1074, 1023)


print("rho,lambda,sigma,T")
for _ in range(1200):
    rho, lam, sigma = (binary64(exponent()) for _ in range(3))
    t = mpmath.sqrt(mpmath.mpf(rho) * mpmath.mpf(lam) ** 3 / (2 * mpmath.pi * mpmath.mpf(sigma)))
    print(f"{rho!r},{lam!r},{sigma!r},{mpmath.nstr(t, 50, min_fixed=0, max_fixed=0)}")
