#!/bin/bash
# cli_fk_mirror.sh CDPR SRC — which of two poses with the same lengths `cdpr fk --lengths` gives first. The paper
# robot's layout is mirror-symmetric: at the centre, yaw +a and -a have the same eight lengths exactly (checked
# here through `cdpr ik`), and off the centre a mirror pose with the same lengths sits near yaw -a. fk gives first
# the pose nearer --guess (or the bounding-box estimate), and says the lengths do not tell the two apart when the
# start is about as near both (the estimate, at yaw 0, is 10 degrees from either).
set -u
CDPR=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
lengths() { "$CDPR" ik --pose "$1" --json 2>/dev/null | grep -o '"length": [-0-9.e+]*' | sed 's/.*: //' | paste -sd, -; }
fk() { "$CDPR" fk --lengths "$1" ${2:+--guess "$2"} --json > "$T/fk.json" 2>/dev/null || fail "fk $1 ${2:-} exited $?"; }
# check WANT_YAW_DEG OTHER_YAW_DEG AMBIGUOUS(true|false) WHAT (from a guess the octant starts take its attitude and
# may find no other pose: then only the first is checked)
check() {
    python3 - "$T/fk.json" "$1" "$2" "$3" "$4" <<'PY' || fails=$((fails + 1))
import json, math, sys
j = json.load(open(sys.argv[1]))
want, other, amb, what = float(sys.argv[2]), float(sys.argv[3]), sys.argv[4] == "true", sys.argv[5]
bad = 0
yaw, oyaw = math.degrees(j["pose"][5]), math.degrees(j["other_pose"][5]) if "other_pose" in j else float("nan")
if not (j["converged"] and abs(yaw - want) < 1e-7 and (j["other_solutions"] == 0 or abs(oyaw - other) < 1e-7)):
    print(f"FAIL: {what}: yaw {yaw} (other {oyaw}), expected {want} (other {other})"); bad = 1
if j["other_solutions"] > 0 and j.get("ambiguous") != amb:
    print(f"FAIL: {what}: ambiguous {j.get('ambiguous')}, expected {amb}"); bad = 1
print(f"{what}: yaw {yaw:.9f} deg first, {oyaw:.9f} deg other, ambiguous {j.get('ambiguous')}")
sys.exit(bad)
PY
}
# at the centre the mirror pair is exact: the same lengths to the last digits
Lp=$(lengths 0,0,4,0,0,10)
Lm=$(lengths 0,0,4,0,0,-10)
python3 -c "
import sys
a, b = [float(v) for v in sys.argv[1].split(',')], [float(v) for v in sys.argv[2].split(',')]
d = max(abs(x - y) for x, y in zip(a, b))
print(f'centre, yaw +10 and -10: lengths differ by {d:.3g} m')
sys.exit(0 if d < 1e-12 else 1)" "$Lp" "$Lm" || fail "the mirror poses at the centre do not have the same lengths"
fk "$Lp" 0,0,4,0,0,5;  check 10 -10 false "centre, guess yaw 5"
fk "$Lp" 0,0,4,0,0,-5; check -10 10 false "centre, guess yaw -5"
fk "$Lp"
python3 -c "
import json, math, sys
j = json.load(open('$T/fk.json'))
ys = sorted([round(math.degrees(j['pose'][5]), 6), round(math.degrees(j['other_pose'][5]), 6)])
sys.exit(0 if ys == [-10.0, 10.0] and j['ambiguous'] else 1)" || fail "centre without a guess: not the pair +-10 flagged ambiguous"
"$CDPR" fk --lengths "$Lp" > "$T/fk.txt" 2>&1
grep -q "do not tell these two apart" "$T/fk.txt" || fail "fk (text) does not say the lengths cannot tell the pair apart"
# off the centre: the true pose and its mirror
L=$(lengths 0.5,-0.3,4.2,0,0,10)
fk "$L" 0.5,-0.3,4.2,0,0,8
python3 -c "
import json, math, sys
j = json.load(open('$T/fk.json'))
p = j['pose']
ok = max(abs(a - b) for a, b in zip(p[:5], [0.5, -0.3, 4.2, 0, 0])) < 1e-9 and abs(math.degrees(p[5]) - 10) < 1e-7
print(f'off the centre, guess yaw 8: pose yaw {math.degrees(p[5]):.9f}')
sys.exit(0 if ok else 1)" || fail "off the centre with a guess near the pose: not the pose first"
fk "$L" 0.503,-0.295,4.2,0,0,-8
python3 -c "
import json, math, sys
j = json.load(open('$T/fk.json'))
print(f\"off the centre, guess near the mirror: pose yaw {math.degrees(j['pose'][5]):.6f} at ({j['pose'][0]:.6f}, {j['pose'][1]:.6f})\")
sys.exit(0 if math.degrees(j['pose'][5]) < -9 and j['converged'] else 1)" ||
    fail "off the centre with a guess near the mirror: not the mirror first"
fk "$L"
python3 -c "
import json, math, sys
j = json.load(open('$T/fk.json'))
ys = sorted([math.degrees(j['pose'][5]), math.degrees(j['other_pose'][5])])
print(f'off the centre without a guess: yaw {ys[0]:.6f} and {ys[1]:.6f}, ambiguous {j[\"ambiguous\"]}')
sys.exit(0 if ys[0] < -9 and abs(ys[1] - 10) < 1e-7 and j['ambiguous'] else 1)" || fail "off the centre without a guess"
[ $fails = 0 ] && echo "cli_fk_mirror: ok"
exit $fails
