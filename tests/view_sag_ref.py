#!/usr/bin/env python3
"""view_sag_ref.py — an independent check of the hanging ropes `cdpr view` draws (tests/cli_view.sh).

For every sagging rope of a replay page and frames of its time series, the rope's shape is recomputed here
from the row alone: the platform's pose, the rope's rest length l0 and its tension T_A at the platform.
The rope is the elastic catenary of docs/model.md ("Sagging cables"), written here from its equations
with numpy and calls nothing of cdpr: with s the rest length from the platform end A, H = T_A cos(phi),
V = T_A sin(phi), T(s) = sqrt(H^2 + (V + w s)^2), mean tension Tm = (1/l0) int T ds, the stretch D from the
law at rest Tm = sigma(D) P(k D) (eq. 3 x eq. 4, k = ES / l0, P the softplus of scale k / b), and
    x(s) = D H s / (l0 Tm) + (H / w) (asinh((V + w s) / H) - asinh(V / H))
    z(s) = D (V s + w s^2 / 2) / (l0 Tm) + (T(s) - T_A) / w.
phi is found (bisection) so that the end B = (x(l0), z(l0)) lies at the angle of the chord from A to the
rope's proximal anchor. The page stores, per rope, points at s = l0 k / 8 (k = 1..7) as f = x / x(l0) (less k / 8)
and dz = z - f z(l0); they must agree with these to the page's rounding (units of 1e-4: 0.5e-4) plus 1e-6.
Usage: view_sag_ref.py replay.html timeseries.csv E diameter density activation_a activation_b [g]
Prints the largest differences; exit status 1 when one is too large.
"""
import csv
import json
import math
import re
import sys

import numpy as np


def rot(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def main():
    html, series = sys.argv[1], sys.argv[2]
    E, dia, rho, a, b = (float(v) for v in sys.argv[3:8])
    g = float(sys.argv[8]) if len(sys.argv) > 8 else 9.81
    area = math.pi * dia * dia / 4.0
    w = rho * area * g
    D = json.loads(re.search(r'<script type="application/json" id="cdpr-data">(.*?)</script>', open(html).read(),
                             re.S).group(1))
    rows = list(csv.reader(open(series)))
    head, rows = rows[0], [list(map(float, r)) for r in rows[1:]]
    col = {n: i for i, n in enumerate(head)}
    F = D["frames"]
    K = F["sag_points"]
    cables = D["robot"]["cables"]
    nc, n = len(cables), F["n"]
    stride = D["run"]["stride"]
    xs, ws = np.polynomial.legendre.leggauss(80)

    def shape(T, l0, theta):
        k = E * area / l0
        eps = k / b

        def stretch_for(Tm):  # sigma(D) P(k D) = Tm, increasing in D: bisection
            lo, hi = -1.0, 1.0
            for _ in range(200):
                mid = 0.5 * (lo + hi)
                x = k * mid
                P = eps * (np.logaddexp(0.0, x / eps))
                f = P / (1.0 + math.exp(min(a - b * mid, 700.0)))
                lo, hi = (mid, hi) if f < Tm else (lo, mid)
            return 0.5 * (lo + hi)

        def ends(phi, s):
            H, V = T * math.cos(phi), T * math.sin(phi)
            q = 0.5 * l0 * (xs + 1.0)
            Tm = 0.5 * float(np.sum(ws * np.sqrt(H * H + (V + w * q) ** 2)))
            Dl = stretch_for(Tm)
            c = Dl / (l0 * Tm)
            x = c * H * s + (H / w) * (np.arcsinh((V + w * s) / H) - math.asinh(V / H))
            z = c * (V * s + 0.5 * w * s * s) + (np.sqrt(H * H + (V + w * s) ** 2) - T) / w
            return x, z

        lo, hi = theta - 0.6, min(theta + 0.6, 1.5)  # the end tangent rises above the chord
        for _ in range(100):
            mid = 0.5 * (lo + hi)
            x, z = ends(mid, l0)
            lo, hi = (mid, hi) if math.atan2(z, x) < theta else (lo, mid)
        phi = 0.5 * (lo + hi)
        s = l0 * np.arange(1, K + 1) / (K + 1.0)
        x, z = ends(phi, s)
        X, Z = ends(phi, l0)
        return x / X, z - x / X * Z

    worst_f = worst_dz = 0.0
    largest = 0.0
    checked = 0
    for fi in (0, n // 2, n - 1):
        r = min(fi * stride, len(rows) - 1)
        row = rows[r]
        p = np.array([row[col["x"]], row[col["y"]], row[col["z"]]])
        R = rot(row[col["roll"]], row[col["pitch"]], row[col["yaw"]])
        for i, c in enumerate(cables):
            if not c["sags"]:
                continue
            A = p + R @ np.array(c["distal"])
            B = np.array(c["proximal"])
            theta = math.atan2(B[2] - A[2], math.hypot(B[0] - A[0], B[1] - A[1]))
            T, l0 = row[col["cable%d_tension" % (i + 1)]], row[col["cable%d_rest_length" % (i + 1)]]
            f, dz = shape(T, l0, theta)
            o = fi * 2 * K * nc + 2 * K * i
            pf = np.arange(1, K + 1) / (K + 1.0) + np.array(F["sag"][o:o + 2 * K:2]) * F["units"]["sag"]
            pd = np.array(F["sag"][o + 1:o + 2 * K:2]) * F["units"]["sag"]
            worst_f = max(worst_f, float(np.max(np.abs(pf - f))))
            worst_dz = max(worst_dz, float(np.max(np.abs(pd - dz))))
            largest = max(largest, float(np.max(-dz)))
            checked += 1
    print("view_sag_ref: %d ropes checked; largest drop below the chord %.4f m; worst difference f %.2g, dz %.2g m"
          % (checked, largest, worst_f, worst_dz))
    tol = 0.5 * F["units"]["sag"] + 1e-6
    sys.exit(0 if checked > 0 and worst_f <= tol and worst_dz <= tol else 1)


if __name__ == "__main__":
    main()
