#!/usr/bin/env python3
"""sag_hanging_ref.py — an independent reference for the symmetric hanging platform of tests/cli_sag_hanging.sh.

Four equal ropes from fixed points (+-a, +-a, h) to platform anchors (+-c, +-c, 0) at the platform origin
(0, 0, z0) hold a platform of mass m; by symmetry each carries a quarter of the weight vertically, V = m g / 4,
and the four horizontal pulls cancel. Each rope is Irvine's elastic catenary (linear law, strain T / EA),
with s the unstretched length from the platform end A:
    x(s) = H s / EA + (H / w) (asinh((V + w s) / H) - asinh(V / H))
    z(s) = (V s + w s^2 / 2) / EA + (sqrt(H^2 + (V + w s)^2) - sqrt(H^2 + V^2)) / w
and x(l0) = span, z(l0) = rise fix H and the rest length l0 (Newton here, with its own Jacobian by central
differences). Written from the textbook equations with numpy only; it calls nothing of cdpr.
Prints one JSON object: tension, H, V, rest_length, arc (l0 + integral of T / EA), sag (largest vertical
drop below the chord, by golden-section search on a fine grid) and the straight cable's tension.
Usage: sag_hanging_ref.py a h c z0 mass E diameter density [g]
"""
import json
import math
import sys

import numpy as np


def main():
    a, h, c, z0, mass, E, dia, rho = (float(v) for v in sys.argv[1:9])
    g = float(sys.argv[9]) if len(sys.argv) > 9 else 9.81
    area = math.pi * dia * dia / 4.0
    EA = E * area
    w = rho * area * g
    span = math.sqrt(2.0) * (a - c)
    rise = h - z0
    V = mass * g / 4.0

    def xz(H, l0, s):
        q = V + w * s
        x = H * s / EA + (H / w) * (np.arcsinh(q / H) - math.asinh(V / H))
        z = (V * s + 0.5 * w * s * s) / EA + (np.sqrt(H * H + q * q) - math.hypot(H, V)) / w
        return x, z

    def resid(p):
        x, z = xz(p[0], p[1], p[1])
        return np.array([x - span, z - rise])

    # start: the straight cable, its tension along the chord carrying V
    C = math.hypot(span, rise)
    p = np.array([V * span / rise, C])
    for _ in range(100):
        r = resid(p)
        J = np.zeros((2, 2))
        for k in range(2):
            d = np.zeros(2)
            d[k] = 1e-6 * abs(p[k])
            J[:, k] = (resid(p + d) - resid(p - d)) / (2.0 * d[k])
        step = np.linalg.solve(J, -r)
        p = p + step
        if abs(step[0]) < 1e-13 * p[0] and abs(step[1]) < 1e-14 * p[1]:
            break
    H, l0 = float(p[0]), float(p[1])
    # the stretch: the integral of T(s) / EA over the rest length (Gauss-Legendre, 60 points: the integrand is smooth)
    xs, ws = np.polynomial.legendre.leggauss(60)
    s = 0.5 * l0 * (xs + 1.0)
    stretch = 0.5 * l0 * float(np.sum(ws * np.sqrt(H * H + (V + w * s) ** 2))) / EA
    # the sag: max over s of (rise / span) x(s) - z(s)
    def drop(s):
        x, z = xz(H, l0, s)
        return rise / span * x - z
    grid = np.linspace(0.0, l0, 2001)
    k = int(np.argmax(drop(grid)))
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    phi = (math.sqrt(5.0) - 1.0) / 2.0
    for _ in range(200):
        m1, m2 = hi - phi * (hi - lo), lo + phi * (hi - lo)
        if drop(m1) > drop(m2):
            hi = m2
        else:
            lo = m1
    sag = float(drop(0.5 * (lo + hi)))
    print(json.dumps({"tension": math.hypot(H, V), "H": H, "V": V, "rest_length": l0, "arc": l0 + stretch,
                      "chord": C, "sag": sag, "straight_tension": V * C / rise, "residual": [float(v) for v in resid(p)]}))


if __name__ == "__main__":
    main()
