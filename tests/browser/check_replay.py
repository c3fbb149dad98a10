#!/usr/bin/env python3
"""check_replay.py — checks screenshots of cdpr's replay page (tests/cli_view_browser.sh).

    check_replay.py REPLAY.html SHOT...   where SHOT is  T:COLOR:PNG:DOM
      T      the time the page was opened at (#t=T)
      COLOR  tension or cable (the page's colour mode)
      PNG    Chromium's screenshot, DOM its --dump-dom of the same URL and window

For each shot: the page says it is ready without errors; every tower is drawn where an independent
projection of its geometry (the camera the page reports, the robot and frames of the page's data)
puts it; every cable is drawn there (a sagging rope along the shape of the frames' "sag") in the colour its tension (or its index) calls for; by cable,
each of the robot's cables shows in its own colour; the plots' cursor stands at the shot's time.
Across shots: the cursor moved with the time. PNGs are decoded here with zlib (no imaging library).
Exit status 0 when every check passes, 1 otherwise.
"""
import html
import json
import math
import re
import struct
import sys
import zlib

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)
    return ok


# ---- PNG: 8-bit RGB or RGBA, not interlaced (what Chromium writes) ----
def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(path + ": not a PNG")
    pos, idat, w = 8, [], None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or ctype not in (2, 6) or interlace:
                raise ValueError("%s: unsupported PNG (depth %d, colour type %d)" % (path, depth, ctype))
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    raw = zlib.decompress(b"".join(idat))
    stride = w * bpp
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + ((a + b) >> 1)) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return Image(w, h, bpp, rows)


class Image:
    def __init__(self, w, h, bpp, rows):
        self.w, self.h, self.bpp, self.rows = w, h, bpp, rows

    def px(self, x, y):
        r = self.rows[y]
        i = x * self.bpp
        return r[i], r[i + 1], r[i + 2]

    def window(self, x, y, half):
        for yy in range(max(0, int(y) - half), min(self.h, int(y) + half + 1)):
            for xx in range(max(0, int(x) - half), min(self.w, int(x) + half + 1)):
                yield self.px(xx, yy)


def near(c, e, tol):
    return max(abs(c[0] - e[0]), abs(c[1] - e[1]), abs(c[2] - e[2])) <= tol


# ---- the page's data and status ----
def page_data(path):
    text = open(path, encoding="utf-8").read()
    m = re.search(r'<script type="application/json" id="cdpr-data">(.*?)</script>', text, re.S)
    return json.loads(m.group(1))


def page_status(path):
    text = open(path, encoding="utf-8", errors="replace").read()
    m = re.search(r'<div id="cdpr-status"([^>]*)>', text)
    if not m:
        return None, text
    attrs = dict((k, html.unescape(v)) for k, v in re.findall(r'([\w-]+)="([^"]*)"', m.group(1)))
    return attrs, text


# ---- geometry, written here independently of the page ----
def sub(a, b): return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
def dot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
def cross(a, b): return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
def unit(a):
    n = math.sqrt(dot(a, a))
    return [a[0] / n, a[1] / n, a[2] / n]


def project(cam, p):
    """Page pixel of world point p for a perspective camera (eye, target, up, vertical fov) whose
    image is the window (offset) of a larger one, as three.js's setViewOffset draws it."""
    eye, f = cam["position"], unit(sub(cam["target"], cam["position"]))
    r = unit(cross(f, cam["up"]))
    u = cross(r, f)
    d = sub(p, eye)
    xc, yc, zc = dot(d, r), dot(d, u), dot(d, f)
    full_w, full_h, off_x, off_y = cam["offset"]
    t = math.tan(math.radians(cam["fov"]) / 2)
    nx, ny = xc / (zc * t * full_w / full_h), yc / (zc * t)
    left, top = cam["view"][0], cam["view"][1]
    return left + (nx + 1) / 2 * full_w - off_x, top + (1 - ny) / 2 * full_h - off_y


def rot_zyx(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


class Frames:
    """The page's frames, linearly interpolated at t as the page does."""
    def __init__(self, D, t):
        F = D["frames"]
        ts = F["t"]
        i = 0
        while i + 1 < len(ts) - 1 and ts[i + 1] <= t:
            i += 1
        a = 0.0 if len(ts) < 2 else min(max((t - ts[i]) / (ts[i + 1] - ts[i]), 0.0), 1.0)
        self.F, self.i, self.a, self.n = F, i, a, len(ts)

    def val(self, key, width, k):
        arr, j = self.F[key], min(self.i + 1, self.n - 1)
        return (arr[self.i * width + k] * (1 - self.a) + arr[j * width + k] * self.a) * self.F["units"][key]


# the tension scale of docs/viewer.md: 0 N blue ... the scale's top red
STOPS = [(0.00, 0x3b4cc0), (0.20, 0x2f8fe0), (0.40, 0x21c4b0), (0.55, 0x6fd34f), (0.70, 0xe1d539),
         (0.85, 0xf5902b), (1.00, 0xe03a2f)]


def hexrgb(h): return ((h >> 16) & 255, (h >> 8) & 255, h & 255)


def tension_rgb(x):
    x = min(max(x, 0.0), 1.0)
    for k in range(1, len(STOPS)):
        if x <= STOPS[k][0]:
            a = (x - STOPS[k - 1][0]) / (STOPS[k][0] - STOPS[k - 1][0])
            c0, c1 = hexrgb(STOPS[k - 1][1]), hexrgb(STOPS[k][1])
            return tuple(round(c0[c] + a * (c1[c] - c0[c])) for c in range(3))
    return hexrgb(STOPS[-1][1])


def nice_ceil(x):
    p = 10 ** math.floor(math.log10(x))
    m = x / p
    for s in (1, 2, 2.5, 5, 10):
        if m <= s + 1e-12:
            return s * p


TOWER = hexrgb(0x9aa6b8)
SLACK = hexrgb(0xe8ebf0)
CURSOR = hexrgb(0xff3b6b)


def tower_like(c):
    """A lit pixel of the towers' grey: the towers' colour times a light level (Lambert shading)."""
    s = dot(c, TOWER) / dot(TOWER, TOWER)
    res = max(abs(c[k] - s * TOWER[k]) for k in range(3))
    return 0.5 < s < 1.4 and res <= 14


def geometry(D, fr, K, E):
    """World positions of each tower's samples and of each cable's two ends at the frame."""
    R = D["robot"]
    towers, off = [], 0
    n_samples = sum(len(t["samples"]) for t in R["towers"])
    for t in R["towers"]:
        pts = []
        for s, z in enumerate(t["samples"]):
            dx = fr.val("deflection", 2 * n_samples, 2 * (off + s))
            dy = fr.val("deflection", 2 * n_samples, 2 * (off + s) + 1)
            pts.append([t["base"][0] + K * dx, t["base"][1] + K * dy, t["base"][2] + z])
        towers.append(pts)
        off += len(t["samples"])
    pos = [fr.val("ref_pos", 3, k) + E * fr.val("err_pos", 3, k) for k in range(3)]
    rot = [fr.val("ref_rot", 3, k) + E * fr.val("err_rot", 3, k) for k in range(3)]
    Rm = rot_zyx(*rot)
    cables = []
    for c in R["cables"]:
        a = towers[c["tower"]][c["sample"]] if c["tower"] >= 0 else c["proximal"]
        b = [pos[r] + sum(Rm[r][k] * c["distal"][k] for k in range(3)) for r in range(3)]
        cables.append((a, b))
    return towers, cables


def along(D, fr, i, a, b):
    """Points where cable i is drawn between its tower end a and platform end b: on the chord, or for a rope
    that sags, its middle points of the frames' "sag" (f = (j + 1) / (K + 1) + df of the way from b to a, dz above the chord)."""
    F, R = D["frames"], D["robot"]
    K = F.get("sag_points", 0)
    if not (F.get("sag") and R["cables"][i].get("sags") and K):
        return [[b[k] + f * (a[k] - b[k]) for k in range(3)] for f in (0.3, 0.4, 0.5, 0.6, 0.7)]
    W, pts = 2 * K * len(R["cables"]), []
    for j in range(1, K - 1):
        f = (j + 1.0) / (K + 1.0) + fr.val("sag", W, 2 * K * i + 2 * j)
        dz = fr.val("sag", W, 2 * K * i + 2 * j + 1)
        pts.append([b[0] + f * (a[0] - b[0]), b[1] + f * (a[1] - b[1]), b[2] + f * (a[2] - b[2]) + dz])
    return pts


def inside(x, y, rect, margin=4):
    return rect[0] + margin <= x < rect[0] + rect[2] - margin and rect[1] + margin <= y < rect[1] + rect[3] - margin


def check_shot(D, t, color, png, dom):
    st, text = page_status(dom)
    name = "shot t=%g (%s)" % (t, color)
    if not check(st is not None, name + ": the page has its status element"):
        return None
    errs = re.search(r'<pre id="cdpr-errors"[^>]*>(.*?)</pre>', text, re.S)
    check(st.get("data-state") == "ready" and st.get("data-errors") == "0",
          name + ": page ready without JavaScript errors (state %s, errors %s%s)" %
          (st.get("data-state"), st.get("data-errors"), (": " + html.unescape(errs.group(1))[:300]) if errs and errs.group(1) else ""))
    check(st.get("data-webgl") == "1", name + ": WebGL available")
    check(abs(float(st.get("data-t", "nan")) - t) < 1e-9, name + ": the page is at t = %s s" % st.get("data-t"))
    img = read_png(png)
    cam = json.loads(st["data-camera"])
    free = cam["free"]
    K, E = D["scales"]["deflection"], D["scales"]["error"]
    fr = Frames(D, t)
    towers, cables = geometry(D, fr, K, E)
    # towers: mid-height of each, where the projection puts it
    for j, pts in enumerate(towers):
        zs = D["robot"]["towers"][j]["samples"]
        s = min(range(len(zs)), key=lambda k: abs(zs[k] - 0.45 * zs[-1]))
        x, y = project(cam, pts[s])
        hits = sum(1 for c in img.window(x, y, 3) if tower_like(c))
        check(inside(x, y, free) and hits >= 3,
              name + ": tower%d drawn at its projection (%.0f, %.0f): %d tower-grey pixels" % (j + 1, x, y, hits))
    # cables: along each, the colour its tension (or its index) calls for
    tmax = nice_ceil(D["scales"]["tension_max"] * 1.0001)
    check(abs(float(st["data-tension-max"]) - tmax) < 1e-9, name + ": tension scale 0..%g N" % tmax)
    palette = [tuple(c) for c in json.loads(st["data-palette"])]
    for i, (a, b) in enumerate(cables):
        T = fr.val("tension", len(cables), i)
        want = SLACK if T < D["scales"]["slack_below"] else (tension_rgb(T / tmax) if color == "tension" else palette[i])
        best = 0
        for p in along(D, fr, i, a, b):
            x, y = project(cam, p)
            if inside(x, y, free):
                best = max(best, sum(1 for c in img.window(x, y, 3) if near(c, want, 24)))
        check(best >= 2, name + ": cable%d (%s, %.0f N) drawn in rgb%s: %d pixels at its projection" %
              (i + 1, D["robot"]["cables"][i]["name"], T, str(want), best))
    if color == "cable":
        n = len(cables)
        check(len(set(palette)) == n and all(not near(p, q, 40) for k, p in enumerate(palette) for q in palette[k + 1:]),
              name + ": %d distinct cable colours" % n)
        counts = [0] * n
        for y in range(int(free[1]), min(img.h, int(free[1] + free[3]))):
            for x in range(int(free[0]), min(img.w, int(free[0] + free[2]))):
                c = img.px(x, y)
                for k, p in enumerate(palette):
                    if near(c, p, 10):
                        counts[k] += 1
                        break
        drawn = sum(1 for k in counts if k >= 40)
        check(drawn == n and st.get("data-cables-drawn") == str(n),
              name + ": %d of %d cables visible in their own colour (pixels: %s)" % (drawn, n, counts))
    # the plots' cursor at the shot's time
    plots = json.loads(st["data-plots"])
    frac = (t - D["run"]["t0"]) / (D["run"]["t1"] - D["run"]["t0"])
    xs = []
    for p in plots:
        cols = []
        for x in range(int(p["left"]) - 3, int(p["right"]) + 4):
            hits = sum(1 for y in range(int(p["top"]) + 2, int(p["bottom"]) - 2) if near(img.px(x, y), CURSOR, 40))
            if hits >= 0.6 * (p["bottom"] - p["top"] - 4):
                cols.append(x)
        want = p["left"] + frac * (p["right"] - p["left"])
        got = sum(cols) / len(cols) if cols else float("nan")
        check(bool(cols) and abs(got - want) <= 2.0,
              name + ": %s plot's cursor at x = %.1f (t = %g s puts it at %.1f)" % (p["key"], got, t, want))
        xs.append(got)
    return xs


def main(argv):
    D = page_data(argv[1])
    cursors = []
    for spec in argv[2:]:
        t, color, png, dom = spec.split(":", 3)
        cursors.append((float(t), check_shot(D, float(t), color, png, dom)))
    # the cursor moved with the time
    for (t0, a), (t1, b) in zip(cursors, cursors[1:]):
        if a and b and t1 != t0:
            check(all(y - x > 20 for x, y in zip(a, b)) if t1 > t0 else all(x - y > 20 for x, y in zip(a, b)),
                  "the cursor moved from t = %g s to t = %g s (x %s -> %s)" % (t0, t1, [round(v) for v in a], [round(v) for v in b]))
    print("%d failed" % len(failures) if failures else "all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
