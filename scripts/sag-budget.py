#!/usr/bin/env python3
"""sag-budget.py CDPR OUT — where the ropes' sag starts to dominate a large robot's static error budget.

The robot of examples/large-sag.yaml (four steel tube towers, a 2 t platform held at (0, 0, 4) m on 24 mm
Dyneema ropes, 975 kg/m^3) scaled with its span S, the distance between neighbouring towers: the towers at
(+-S/2, +-S/2), their height 0.4 S, their tube's diameter and wall in proportion (1.5 m and 25 mm at
S = 100 m), the lower ropes' anchors at 4.4 m; the platform and the ropes do not change. For each span, three
errors of the platform at its target, each what one effect leaves when a controller's inverse kinematics
ignores it and nothing else disturbs (every one from `cdpr fk --rest-lengths`, the elasto-static pose):

  stretch  rest lengths = the geometric lengths (`cdpr ik`), massless ropes, rigid towers: the ropes' elastic
           stretch under the platform's weight;
  bending  rest lengths that make up for the stretch (`simulation.rest_lengths: pretension` of the massless
           robot), massless ropes, bending towers: the towers' deflection;
  sag      the same massless rest lengths, sagging ropes, rigid towers: the catenary's extra length;

and a check: the sag-aware pretension rest lengths (of the sagging robot) put it back on the target.
Writes OUT/block.sag-budget (the Markdown table of docs/model.md) and OUT/values (sagb:KEY<TAB>VALUE lines);
scripts/update-docs.sh calls it. It changes nothing itself.
"""
import csv
import json
import math
import os
import subprocess
import sys

SPANS = [20, 30, 50, 70, 100, 150, 200]
R = 0.5656854249492381  # the platform anchors' offset in x and y (0.8 m radius at 45 degrees)


def robot_yaml(span, rigid, sag):
    h = 0.4 * span
    scale = (span / 100.0) ** 0.75  # tube D and wall in proportion: I ~ D^4 ~ h^3, the tip stiffness 3 E I / h^3 kept
    d, wall = 1.5 * scale, 0.025 * scale
    tower = "rigid: true" if rigid else f"E: 200e9, outer_diameter: {d:.6g}, wall: {wall:.6g}"
    lines = [
        "gravity: [0, 0, -9.81]",
        "damping: {linear: 50, angular: 20}",
        "tower_coupling: paper",
        "towers:",
    ]
    for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
        lines.append(f"  - {{base: [{sx * span / 2:.6g}, {sy * span / 2:.6g}, 0], height: {h:.6g}, {tower}}}")
    lines += [
        "platform:",
        "  mass: 2000",
        "  com: [0, 0, 0]",
        "  shape: {type: cylinder, radius: 0.8, height: 0.8}",
        "cable_defaults: {E: 130e9, eta: 1e8, diameter: 0.024, activation_a: 5, activation_b: 2e5, force_min: 0,",
        f"                 force_max: 100000, sag: {sag}, density: 975}}",
        "cables:",
    ]
    for role, z, height in (("upper", -0.4, h), ("lower", 0.4, 4.4)):
        for t, (sx, sy) in enumerate(((-1, -1), (1, -1), (1, 1), (-1, 1)), start=1):
            lines.append(f"  - {{name: {role}{t}, role: {role}, tower: {t}, height: {height:.6g}, "
                         f"distal: [{sx * R!r}, {sy * R!r}, {z}]}}")
    return "\n".join(lines) + "\n"


def g3(v):
    """3 significant digits, without an exponent for the magnitudes of the table."""
    if v == 0 or not math.isfinite(v) or not (1e-3 <= abs(v) < 1e6):
        return f"{v:.3g}"
    digits = max(0, 2 - int(math.floor(math.log10(abs(v)))))
    return f"{round(v, digits):.{digits}f}"


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"sag-budget.py: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    return p.stdout


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: sag-budget.py CDPR OUT")
    cdpr, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)

    def robot(span, rigid, sag):
        path = os.path.join(out, f"robot-{span}-{'rigid' if rigid else 'flex'}-{sag}.yaml")
        with open(path, "w") as f:
            f.write(robot_yaml(span, rigid, sag))
        return path

    def ik_lengths(path):
        d = json.loads(run([cdpr, "ik", path, "--pose", "0,0,4,0,0,0", "--json"]))
        return [c["length"] for c in d["cables"]]

    def pretension(path):
        o = os.path.join(out, "run-" + os.path.basename(path)[:-5])
        run([cdpr, "run", path, "--quiet", "--force", "-o", o, "--set", "simulation.duration=0.01",
             "--set", "output.rate=100"])
        with open(os.path.join(o, "timeseries.csv")) as f:
            row = next(csv.DictReader(f))
        return [float(row[f"cable{i}_rest_length"]) for i in range(1, 9)]

    def error_mm(path, rest):
        d = json.loads(run([cdpr, "fk", path, "--rest-lengths", ",".join(f"{x:.17g}" for x in rest), "--json"]))
        if not d["converged"]:
            sys.exit(f"sag-budget.py: cdpr fk {path} did not converge")
        p = d["pose"]
        if abs(p[0]) > 1e-9 or abs(p[1]) > 1e-9:
            sys.exit(f"sag-budget.py: {path}: the symmetric robot moved sideways ({p[0]}, {p[1]})")
        return 1e3 * (p[2] - 4.0), d

    rows, values = [], []
    for s in SPANS:
        rigid0, flex0, rigid_sag = robot(s, True, "none"), robot(s, False, "none"), robot(s, True, "irvine")
        geo = ik_lengths(rigid0)
        e_stretch, _ = error_mm(rigid0, geo)
        e_bend, _ = error_mm(flex0, pretension(flex0))
        e_sag, d_sag = error_mm(rigid_sag, pretension(rigid0))
        e_check, _ = error_mm(rigid_sag, pretension(rigid_sag))
        # the lower rope's mid-span sag at its tension in the sag case: w L^2 / (8 H), H = T cos(theta)
        low = geo[4]
        w = 975.0 * math.pi / 4 * 0.024 ** 2 * 9.81
        t_low = d_sag["tensions"][4]
        sag_mid = w * low ** 2 / (8.0 * t_low) if t_low > 0 else float("inf")
        terms = {"stretch": abs(e_stretch), "bending": abs(e_bend), "sag": abs(e_sag)}
        top = max(terms, key=terms.get)
        rows.append((s, low, t_low, sag_mid, e_stretch, e_bend, e_sag, e_check, top))
        for k, v in (("low_len", low), ("stretch", e_stretch), ("bend", e_bend), ("sag", e_sag),
                     ("check", e_check), ("mid", 1e3 * sag_mid)):
            values.append(f"sagb:{s}:{k}\t{g3(v)}")
    first = next((r[0] for r in rows if r[8] == "sag"), None)
    values.append(f"sagb:dominant_from\t{first if first is not None else 'none'}")

    with open(os.path.join(out, "block.sag-budget"), "w") as f:
        f.write("| span S (m) | lower rope (m) | its tension with sag (N) | its mid-span sag (mm) | stretch (mm) | bending (mm)"
                " | sag (mm) | largest | sag-aware rest lengths (mm) |\n")
        f.write("|---:|---:|---:|---:|---:|---:|---:|---|---:|\n")
        for s, low, t_low, mid, es, eb, eg, ec, top in rows:
            # the check is a solver's residual (~1e-5 mm): shown against a bound, not by its digits
            check = "< 1e-3" if abs(ec) < 1e-3 else g3(ec)
            f.write(f"| {s} | {low:.1f} | {t_low:.0f} | {g3(1e3 * mid)} | {g3(es)} | {g3(eb)} | {g3(eg)} | {top}"
                    f" | {check} |\n")
    with open(os.path.join(out, "values"), "w") as f:
        f.write("\n".join(values) + "\n")


if __name__ == "__main__":
    main()
