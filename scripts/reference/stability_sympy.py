#!/usr/bin/env python3
"""Independent computation, with SymPy, of the stability analysis of the
note's scheme for tests/model_reference.rs.

The displaced particle of the note: state (D, V), velocity update (1.3)
with the curvature (1.1) (viscous term implicit, surface tension explicit),

    (V+ - V)/dt = -sigma*(D*nu/H^2)/(rho*B*H) - eta/rho*V+*(C/H^2),

and three position updates: symplectic (D+ = D + dt*V+), explicit
(D+ = D + dt*V) and trapezoidal (D+ = D + dt*(V + V+)/2). For each, the
amplification matrix G = d(D+, V+)/d(D, V), its characteristic polynomial
det(lambda*I - G) = lambda^2 + a1*lambda + a0, the Jury conditions for the
closed unit disc (p(1) >= 0, p(-1) >= 0, 1 - a0 >= 0), the stability bound
(the positive root of the condition that binds), and the bound's value at
three scenes to 40 digits. Nothing here uses dtcheck.

Run (SymPy 1.12 or later):

    python3 -m pip install sympy
    python3 scripts/reference/stability_sympy.py > tests/data/stability-reference.json
"""
import json

import sympy as sp

A, B, C, H, sigma, nu, rho, dt = sp.symbols("A B C H sigma nu rho dt", positive=True)
eta = sp.symbols("eta", nonnegative=True)
D, V, Vp, lam = sp.symbols("D V Vp lam")

# (1.3) with (1.1), solved for the new velocity.
kappa = D * nu / H**2
velocity = sp.Eq((Vp - V) / dt, -sigma * kappa / (rho * B * H) - eta / rho * Vp * (C / H**2))
v_new = sp.solve(velocity, Vp)[0]

positions = {
    "symplectic": D + dt * v_new,
    "explicit": D + dt * V,
    "trapezoidal": D + dt * (V + v_new) / 2,
}

scenes = {
    "water": {sigma: sp.Rational("0.07286"), rho: sp.Rational("998.2"), eta: sp.Rational("1.002e-3")},
    "glycerol": {sigma: sp.Rational("0.0634"), rho: sp.Rational("1261"), eta: sp.Rational("1.41")},
    "mercury": {sigma: sp.Rational("0.4865"), rho: sp.Rational("13546"), eta: sp.Rational("1.55e-3")},
}
common = {A: sp.Rational(1, 2), B: sp.Rational(1, 2), C: 4, nu: 2, H: sp.Rational(1, 1000)}


def text(e):
    """An expression in the derivation format's syntax."""
    return str(sp.factor(sp.together(e))).replace("**", "^")


out = {}
for name, d_new in positions.items():
    G = sp.Matrix([[sp.diff(d_new, D), sp.diff(d_new, V)], [sp.diff(v_new, D), sp.diff(v_new, V)]])
    G = G.applyfunc(sp.simplify)
    p = sp.Poly(sp.expand(sp.together((lam * sp.eye(2) - G).det())), lam)
    # Monic in lambda: divide by the leading coefficient (1 here).
    coeffs = [sp.together(c / p.LC()) for c in reversed(p.all_coeffs())]  # a0, a1, 1
    a0, a1 = coeffs[0], coeffs[1]
    jury = {
        "p(1)": sp.together(1 + a1 + a0),
        "p(-1)": sp.together(1 - a1 + a0),
        "1 - a0": sp.together(1 - a0),
    }
    # The binding condition: the one whose numerator has a positive root in
    # dt (at the water scene; the others keep one sign for dt > 0).
    water = dict(common)
    water.update(scenes["water"])
    bound = None
    binding = None
    for key, cond in jury.items():
        num, den = sp.fraction(sp.factor(cond))
        roots = [r for r in sp.solve(sp.Eq(num, 0), dt) if sp.N(r.subs(water)) > 0]
        if roots:
            binding, bound = key, roots[0]
    values = {}
    for scene, subs in scenes.items():
        s = dict(common)
        s.update(subs)
        values[scene] = sp.N(bound.subs(s), 40)
    out[name] = {
        "matrix": [[text(G[i, j]) for j in range(2)] for i in range(2)],
        "a0": text(a0),
        "a1": text(a1),
        "jury": {k: text(v) for k, v in jury.items()},
        "binding": binding,
        "bound": text(bound),
        "bound_at": {k: str(v) for k, v in values.items()},
    }

print(json.dumps({"scenes": {"A": "1/2", "B": "1/2", "C": "4", "nu": "2", "H": "1/1000",
                             "water": {"sigma": "0.07286", "rho": "998.2", "eta": "1.002e-3"},
                             "glycerol": {"sigma": "0.0634", "rho": "1261", "eta": "1.41"},
                             "mercury": {"sigma": "0.4865", "rho": "13546", "eta": "1.55e-3"}},
                  "schemes": out}, indent=2))
