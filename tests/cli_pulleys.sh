#!/bin/bash
# cli_pulleys.sh CDPR SRC — swivel pulleys from the robot file (examples/pulleys.yaml; docs/model.md, "Pulleys"):
# `cdpr check` accepts the example, also in closed loop; bad pulley keys are reported as file:line:col with exit
# status 2, and so is eq. 8-10's frustum estimator, which needs fixed lower anchors; `cdpr ik`'s lengths are the whole runs, against the
# pulley geometry worked out here independently (the tangent from the platform anchor to the pulley's circle,
# in Python); a run completes, and its resolved.yaml reproduces it byte for byte; `cdpr view` rebuilds the towers'
# deflections from the pulleys' resultants as the plant loads them.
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
    - {point: [0, 5, 10], distal: [0, 0, 0], sag: irvine, pulley: {radius: 0.1, winch: [0, 5, 0]}}
YAML
"$CDPR" check "$T/bad.yaml" >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 2 ] || fail "bad pulleys: exit status $rc, expected 2"
for want in "bad.yaml:6:66: robot.cables\[1\].pulley.radius: must be a positive length" \
            "bad.yaml:7:54: robot.cables\[2\].pulley.radius: missing required key 'radius'" \
            "bad.yaml:8:75: robot.cables\[3\].pulley.winch: coincides with the pulley's entry point" \
            "bad.yaml:8:93: robot.cables\[3\].pulley.axis: must be a finite, nonzero direction" \
            "bad.yaml:9:.*: robot.cables\[4\].sag: irvine over a pulley is not modelled"; do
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

[ $fails -eq 0 ] && echo "cli_pulleys: all checks passed"
exit $fails
