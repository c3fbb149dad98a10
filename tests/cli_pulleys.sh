#!/bin/bash
# cli_pulleys.sh CDPR SRC — swivel pulleys from the robot file (examples/pulleys.yaml; docs/model.md, "Pulleys"):
# `cdpr check` accepts the example, also in closed loop; bad pulley keys are reported as file:line:col with exit
# status 2, and so is eq. 8-10's frustum estimator, which needs fixed lower anchors; `cdpr ik`'s lengths are the whole runs, against the
# pulley geometry worked out here independently (the tangent from the platform anchor to the pulley's circle,
# in Python); a run completes, and its resolved.yaml reproduces it byte for byte; `cdpr view` rebuilds the towers'
# deflections from the pulleys' resultants as the plant loads them, and draws the ropes from the exit points; the
# closed loop over pulleys against the point anchors' (the estimator's error, the compensated e_z, radius -> 0); sagging
# ropes over the pulleys on rigid towers holding an off-centre target from the sag-aware rest lengths.
set -u
CDPR=$1
SRC=$2
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
T=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] || rm -rf "$T"' EXIT
EX=$SRC/examples/pulleys.yaml

"$CDPR" check "$EX" >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 0 ] || fail "check pulleys.yaml: exit status $rc: $(cat "$T/err")"

# ---- bad keys: where and what ----
cat >"$T/bad.yaml" <<'YAML'
robot:
  towers:
    - {base: [0, 0, 0], height: 10, rigid: true}
  platform: {mass: 10, shape: {type: box, size: [0.2, 0.2, 0.2]}}
  cables:
    - {tower: 1, height: 10, distal: [0, 0, 0], pulley: {radius: -1, winch: [0, 0, 0]}}
    - {point: [5, 0, 10], distal: [0, 0, 0], pulley: {winch: [0, 0, 0]}}
    - {point: [5, 5, 10], distal: [0, 0, 0], pulley: {radius: 0.1, winch: [5, 5, 10], axis: [0, 0, 0]}}
    - {point: [0, 5, 10], distal: [0, 0, 0], sag: irvine, pulley: {radius: 0.1, winch: [0, 5, 0], axis: [0, 1, 1]}}
YAML
"$CDPR" check "$T/bad.yaml" >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 2 ] || fail "bad pulleys: exit status $rc, expected 2"
for want in "bad.yaml:6:66: robot.cables\[1\].pulley.radius: must be a positive length" \
            "bad.yaml:7:54: robot.cables\[2\].pulley.radius: missing required key 'radius'" \
            "bad.yaml:8:75: robot.cables\[3\].pulley.winch: coincides with the pulley's entry point" \
            "bad.yaml:8:93: robot.cables\[3\].pulley.axis: must be a finite, nonzero direction" \
            "bad.yaml:9:.*: robot.cables\[4\].pulley.axis: must be vertical, \[0, 0, 1\] or \[0, 0, -1\], under a sagging rope"; do
    grep -q "$want" "$T/err" || fail "bad pulleys: no line '$want' in: $(cat "$T/err")"
done

# ---- a start with a platform anchor on a pulley's swivel axis: refused where the pulley is ----
cat >"$T/axis.yaml" <<'YAML'
robot:
  platform: {mass: 10, shape: {type: box, size: [0.2, 0.2, 0.2]}}
  cables:
    - {point: [0, 0, 10], distal: [0, 0, 0], pulley: {radius: 0.1, winch: [0, 0, 0]}}
    - {point: [5, 0, 10], distal: [0, 0, 0]}
    - {point: [0, 5, 10], distal: [0, 0, 0]}
trajectory: {kind: hold, center: [0, 0, 5]}
YAML
"$CDPR" check "$T/axis.yaml" >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 2 ] || fail "anchor on the swivel axis: exit status $rc, expected 2"
grep -q "axis.yaml:4:54: robot.cables\[1\].pulley: at the start the platform's anchor (0.000, 0.000, 5.000) m lies on" "$T/err" ||
    fail "anchor on the swivel axis: $(cat "$T/err")"

# ---- the closed loop: accepted (the estimator takes the lower ropes from the pulleys' exit points); eq. 8-10's
# frustum, which needs fixed anchors, is refused where the file asks for it ----
"$CDPR" check "$EX" --set control.enabled=true >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 0 ] || fail "closed loop with pulleys: exit status $rc: $(cat "$T/err")"
sed 's/^  enabled: false .*/  enabled: true\n  estimator:\n    method: frustum/' "$EX" >"$T/frustum.yaml"
line=$(grep -n "^    method: frustum" "$T/frustum.yaml" | cut -d: -f1)
"$CDPR" check "$T/frustum.yaml" >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 2 ] || fail "frustum with pulleys: exit status $rc, expected 2"
grep -q "frustum.yaml:$line:13: control.estimator.method: FRUSTUM needs fixed lower anchors" "$T/err" ||
    fail "frustum with pulleys: $(cat "$T/err")"

# ---- cdpr ik: the whole runs at the target, against the geometry by hand ----
"$CDPR" ik "$EX" --pose 1.5,-2,4,0,0,10 --json >"$T/ik.json" 2>/dev/null || fail "ik: exit status $?"
python3 - "$T/ik.json" <<'PY' || fail "ik lengths against the hand geometry"
import json, math, sys
ik = json.load(open(sys.argv[1]))
r = 0.15
bases = [(-10, -10), (10, -10), (10, 10), (-10, 10)]
c = 0.28284271247461906
sx, sy = [-1, 1, 1, -1], [-1, -1, 1, 1]
px, py, pz, yaw = 1.5, -2.0, 4.0, math.radians(10)
worst = 0.0
for i in range(8):
    j = i % 4
    A = (bases[j][0], bases[j][1], 15.0 if i < 4 else 4.10)
    b = (c * sx[j], c * sy[j], -0.25 if i < 4 else 0.25)
    P = (px + math.cos(yaw) * b[0] - math.sin(yaw) * b[1], py + math.sin(yaw) * b[0] + math.cos(yaw) * b[1], pz + b[2])
    # the pulley's plane: radial coordinate x (away from the tower's vertical through A), height y
    x = math.hypot(P[0] - A[0], P[1] - A[1]); y = P[2] - A[2]
    cx, cy = r, 0.0                       # the centre; the rope enters at (0, 0) going up
    dx, dy = x - cx, y - cy
    D = math.hypot(dx, dy)
    # the two tangent points from P; the rope (clockwise about the centre) leaves where its direction, the
    # clockwise tangent (sin t, -cos t) at angle t, points at P
    best = None
    for sgn in (1, -1):
        base = math.atan2(dy, dx); t = base + sgn * math.acos(r / D)
        ex, ey = cx + r * math.cos(t), cy + r * math.sin(t)
        if (x - ex) * math.sin(t) + (y - ey) * (-math.cos(t)) > 0:
            best = (t, ex, ey)
    t, ex, ey = best
    wrap = (math.pi - t) % (2 * math.pi)  # clockwise from the entry at angle pi
    L = A[2] + r * wrap + math.hypot(x - ex, y - ey)   # winch at the tower's foot: A[2] straight down
    got = ik["cables"][i]["length"]
    worst = max(worst, abs(got - L))
    print("cable %d: run %.9f m (hand %.9f m), wrap %.4f rad" % (i + 1, got, L, wrap))
print("worst |ik - hand| = %.3g m" % worst)
sys.exit(0 if worst < 1e-9 else 1)
PY

# ---- a run completes; its resolved.yaml reproduces it byte for byte ----
"$CDPR" run "$EX" --quiet -o "$T/a" --set simulation.duration=20 >/dev/null 2>"$T/err" || fail "run: $(cat "$T/err")"
python3 -c "import json,sys; s=json.load(open('$T/a/summary.json')); sys.exit(0 if s['status']=='complete_with_warnings' and s['solver']['tower_solve_failures']==0 else 1)" ||
    fail "run: not complete: $(head -c 400 "$T/a/summary.json")"
grep -q "pulley:" "$T/a/resolved.yaml" || fail "resolved.yaml has no pulley"
"$CDPR" run "$T/a/resolved.yaml" --quiet -o "$T/b" >/dev/null 2>&1 || fail "run of resolved.yaml"
cmp -s "$T/a/timeseries.csv" "$T/b/timeseries.csv" || fail "resolved.yaml does not reproduce the run"

# ---- the towers' load: cdpr view rebuilds each tower's deflection from the recorded tensions with the pulley's
# resultant (its own code), and must meet the plant's recorded tips; one winch is off its tower's axis ----
"$CDPR" run "$EX" --quiet -o "$T/w" --set simulation.duration=5 --set 'robot.cables[5].pulley.winch=[-9,-11,0]' \
    >/dev/null 2>&1 || fail "run with a winch off the axis"
"$CDPR" view "$T/w" >"$T/view.out" 2>&1 || fail "view: $(cat "$T/view.out")"
tip=$(sed -n 's/.*tips within \([-0-9.e+]*\) m of the recorded ones.*/\1/p' "$T/view.out")
python3 -c "import sys; sys.exit(0 if float('${tip:-nan}') < 1e-9 else 1)" ||
    fail "view's towers from the pulleys' resultants differ from the plant's by ${tip:-?} m: $(cat "$T/view.out")"
# the same with the ropes sagging over the pulleys (winches on the axes): the towers from the catenaries' H
"$CDPR" run "$EX" --quiet -o "$T/ws" --set simulation.duration=5 --set robot.cable_defaults.sag=irvine \
    --set robot.cable_defaults.density=975 >/dev/null 2>&1 || fail "run with sagging ropes over the pulleys"
"$CDPR" view "$T/ws" >"$T/views.out" 2>&1 || fail "view of sagging ropes: $(cat "$T/views.out")"
tip=$(sed -n 's/.*tips within \([-0-9.e+]*\) m of the recorded ones.*/\1/p' "$T/views.out")
python3 -c "import sys; sys.exit(0 if float('${tip:-nan}') < 1e-9 else 1)" ||
    fail "view's towers from the sagging ropes over pulleys differ from the plant's by ${tip:-?} m: $(cat "$T/views.out")"
grep -q "warning" "$T/views.out" && fail "view of sagging ropes over pulleys warns: $(cat "$T/views.out")"
# and it draws each rope from its pulley's exit point: the page's offsets of the exit points from the entry points
# against the tangent from the platform's anchor to the pulley's circle, worked out here from the CSV's poses
python3 - "$T/w" <<'PY' || fail "view's exit points against the hand geometry"
import csv, json, math, re, sys
d = sys.argv[1]
D = json.loads(re.search(r'<script type="application/json" id="cdpr-data">(.*?)</script>', open(d + "/replay.html").read(),
                         re.S).group(1))
F, rows = D["frames"], list(csv.DictReader(open(d + "/timeseries.csv")))
stride, n, NC, u = D["run"]["stride"], F["n"], len(D["robot"]["cables"]), F["units"]["exit"]
r = 0.15
bases = [(-10, -10), (10, -10), (10, 10), (-10, 10)]
c = 0.28284271247461906
sx, sy = [-1, 1, 1, -1], [-1, -1, 1, 1]
worst = 0.0
for fi in range(0, n, 37):
    row = rows[fi * stride if fi < n - 1 else len(rows) - 1]   # every stride-th row, and the last
    px, py, pz = float(row["x"]), float(row["y"]), float(row["z"])
    ro, pi, ya = float(row["roll"]), float(row["pitch"]), float(row["yaw"])
    cr, sr, cp, sp, cy, sy_ = math.cos(ro), math.sin(ro), math.cos(pi), math.sin(pi), math.cos(ya), math.sin(ya)
    Rm = [[cy * cp, cy * sp * sr - sy_ * cr, cy * sp * cr + sy_ * sr],
          [sy_ * cp, sy_ * sp * sr + cy * cr, sy_ * sp * cr - cy * sr],
          [-sp, cp * sr, cp * cr]]
    for i in range(8):
        j = i % 4
        A = (bases[j][0], bases[j][1], 15.0 if i < 4 else 4.10)
        b = (c * sx[j], c * sy[j], -0.25 if i < 4 else 0.25)
        P = [(px, py, pz)[k] + sum(Rm[k][m] * b[m] for m in range(3)) for k in range(3)]
        ex_, ey_ = P[0] - A[0], P[1] - A[1]
        rho = math.hypot(ex_, ey_); er = (ex_ / rho, ey_ / rho)
        x, y = rho, P[2] - A[2]
        dx, dy = x - r, y
        D_ = math.hypot(dx, dy)
        for sgn in (1, -1):   # the tangent point whose clockwise tangent (sin t, -cos t) points at P
            t = math.atan2(dy, dx) + sgn * math.acos(r / D_)
            qx, qy = r + r * math.cos(t), r * math.sin(t)
            if (x - qx) * math.sin(t) + (y - qy) * (-math.cos(t)) > 0:
                hand = (qx * er[0], qx * er[1], qy)
        got = [F["exit"][fi * 3 * NC + 3 * i + k] * u for k in range(3)]
        worst = max(worst, max(abs(got[k] - hand[k]) for k in range(3)))
print("view: exit points' offsets within %.3g m of the hand geometry" % worst)
sys.exit(0 if worst < 2e-6 else 1)   # the page's 1e-6 m units
PY

# ---- the closed loop over pulleys (docs/estimation.md, "Pulleys") ----
ideal="--set sensors.ideal=true"
paper_cfg="--set wind.enabled=false --set damper.enabled=false --set filter.enabled=false"
rms() { python3 -c "import json,sys; print(json.load(open(sys.argv[1] + '/summary.json'))['errors'][sys.argv[2]]['rms'])" "$1" "$2"; }
# the estimator's error, ideal sensors, open loop: pulleys against the paper's point anchors, both kinds. Over
# pulleys the length model adds only kappa dn^2 / 2 L_f (nm at these offsets), so the error must stay that of the
# point anchors (the shifts' prediction, the zero rotation of the paper's kind): within a factor 1.5 of it
for kind in paper cables; do
    "$CDPR" run "$EX" --quiet -o "$T/ol_$kind" $ideal --set control.estimator.kind=$kind >/dev/null 2>&1 ||
        fail "open loop over pulleys, $kind estimator"
    "$CDPR" run "$SRC/examples/paper.yaml" --quiet -o "$T/olp_$kind" $ideal $paper_cfg --set control.enabled=false \
        --set control.estimator.kind=$kind >/dev/null 2>&1 || fail "open loop on point anchors, $kind estimator"
    a=$(rms "$T/ol_$kind" ez_est_error); b=$(rms "$T/olp_$kind" ez_est_error)
    echo "estimator ($kind) error RMS, ideal sensors: pulleys $a m, point anchors $b m"
    python3 -c "import sys; a, b = float('$a'), float('$b'); sys.exit(0 if a < 1.5 * b and a > b / 1.5 else 1)" ||
        fail "estimator ($kind) error over pulleys $a m against $b m on point anchors"
done
"$CDPR" run "$EX" --quiet -o "$T/cl" $ideal --set control.enabled=true >/dev/null 2>&1 || fail "closed loop over pulleys"
"$CDPR" run "$SRC/examples/paper.yaml" --quiet -o "$T/clp" $ideal $paper_cfg --set control.enabled=true >/dev/null 2>&1 ||
    fail "closed loop on point anchors"
a=$(rms "$T/cl" ez); b=$(rms "$T/clp" ez)
echo "compensated e_z RMS, ideal sensors: pulleys $a m, point anchors $b m"
python3 -c "import sys; sys.exit(0 if float('$a') < 1.5 * float('$b') else 1)" || fail "compensated e_z over pulleys $a m against $b m"

# ---- radius -> 0: the closed loop converges to the point anchors' run. Pulleys of radius r at the paper's anchors,
# winches r below them on the axis: every length moves by O(r) (the exit point r (1 + cos phi) out and r sin phi up,
# the run longer by r (1 + wrap)), so the difference must fall linearly with r. The paper's estimator amplifies a
# length by L/h ~ 1e4 at the sub-millimetre drops of the compensated run, the `cables` fit by ~1: measured 1.9e-5 m
# (r = 1e-6 m) and 1.9e-7 m (r = 1e-8 m) for the paper's kind, below the output's 1e-9 m for `cables`. Against the
# point anchors' run with method lsq, which the paper's kind takes over pulleys. ----
small() {
    local r=$1 S="" i j b
    local B=("-10,-10" "10,-10" "10,10" "-10,10")
    for i in 1 2 3 4; do
        j=$((i + 4)); b=${B[$((i - 1))]}
        S="$S --set robot.cables[$i].pulley.radius=$r --set robot.cables[$i].pulley.winch=[$b,$(python3 -c "print(15 - $r)")]"
        S="$S --set robot.cables[$j].pulley.radius=$r --set robot.cables[$j].height=4.25"
        S="$S --set robot.cables[$j].pulley.winch=[$b,$(python3 -c "print(4.25 - $r)")]"
    done
    echo "$S"
}
short="--set simulation.duration=60 --set control.enabled=true"
for kind in paper cables; do
    method=auto; [ $kind = paper ] && method=lsq
    "$CDPR" run "$SRC/examples/paper.yaml" --quiet -o "$T/r0p_$kind" $ideal $paper_cfg $short \
        --set control.estimator.kind=$kind --set control.estimator.method=$method >/dev/null 2>&1 || fail "r -> 0: point anchors"
    for r in 1e-6 1e-8; do
        "$CDPR" run "$EX" --quiet -o "$T/r0_${kind}_$r" $ideal $short --set control.estimator.kind=$kind $(small $r) \
            >/dev/null 2>&1 || fail "r -> 0: pulleys of radius $r"
    done
    python3 - "$T/r0p_$kind" "$T/r0_${kind}_1e-6" "$T/r0_${kind}_1e-8" "$kind" <<'PY' || fail "r -> 0 ($kind estimator)"
import csv, sys
ref, a, b, kind = sys.argv[1:5]
def load(d):
    return list(csv.DictReader(open(d + "/timeseries.csv")))
R = load(ref)
def worst(d, key):
    rows = load(d)
    assert len(rows) == len(R)
    return max(abs(float(x[key]) - float(y[key])) for x, y in zip(rows, R))
za, zb = worst(a, "z"), worst(b, "z")
print("r -> 0, %s estimator: closed loop's z off the point anchors' by %.3g m at r = 1e-6, %.3g m at r = 1e-8"
      % (kind, za, zb))
if kind == "paper":
    ok = zb < 1e-6 and 30 < za / max(zb, 1e-300) < 300   # linear in r (a ratio of 100)
else:
    ok = za < 1e-8 and zb < 1e-8                         # the output's 1e-9 m digits
sys.exit(0 if ok else 1)
PY
done

# ---- sagging ropes over the pulleys (docs/model.md, "Sagging cables over pulleys"): on rigid towers the sag-aware
# pre-tensioned rest lengths of the whole runs hold the platform at an off-centre target (3 s at rtol 1e-10; measured
# 1.4e-12 m), every catenary solve converging ----
python3 - "$EX" "$T/rigid.yaml" <<'PY'
import re, sys
s = open(sys.argv[1]).read()
a, b = s.index("  towers:"), s.index("  platform:")
t = s[a:b]
for key in ("E: 200e9", "outer_diameter:", "wall:"):
    t = re.sub(r"\n      " + key + r"[^\n]*", "", t)
t = t.replace("      height: 15", "      height: 15\n      rigid: true")
open(sys.argv[2], "w").write(s[:a] + t + s[b:])
PY
[ "$(grep -c 'rigid: true' "$T/rigid.yaml")" = 4 ] || fail "sag over pulleys: the towers of examples/pulleys.yaml changed"
"$CDPR" run "$T/rigid.yaml" --set robot.cable_defaults.sag=irvine --set robot.cable_defaults.density=975 \
    --set trajectory.kind=hold --set "trajectory.center=[0.5,-0.3,4]" --set simulation.duration=3 \
    --set simulation.rtol=1e-10 --set simulation.atol=1e-10 --set control.enabled=false --set wind.enabled=false \
    --set damper.enabled=false -o "$T/sag_hold" >"$T/sag_hold.log" 2>&1 || fail "sag over pulleys: run failed: $(cat "$T/sag_hold.log")"
python3 - "$T/sag_hold" <<'PY' || fail "sag over pulleys: the platform left its target"
import csv, json, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/timeseries.csv")))
err = max(abs(float(r[k])) for r in rows for k in ("ex", "ey", "ez"))
fails = json.load(open(d + "/summary.json"))["solver"]["tower_solve_failures"]
print(f"sag over pulleys, rigid towers: largest pose error over 3 s {err:.3g} m, solve failures {fails}")
sys.exit(0 if err < 1e-9 and fails == 0 else 1)
PY

[ $fails -eq 0 ] && echo "cli_pulleys: all checks passed"
exit $fails
