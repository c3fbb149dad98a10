#!/bin/bash
# cli_preflight.sh CDPR SRC — the pre-flight check of `cdpr check` and `cdpr run`: along the trajectory, the
# platform at rest under the commanded rest lengths; its findings are checked against `cdpr fk --rest-lengths`
# (the elasto-static forward kinematics of src/analysis, another solver) at the rest lengths the run records:
# a lower cable is slack exactly when its tension there is under eq. 3's half-activation tension
# 0.5 E S (a/b) / l0, a cable is above force_max at the first instant named and not at the instant before.
# Warnings without --strict (exit 0, the run goes on and lists them first in summary.json); with --strict
# `check` exits 3 and `run` exits 3 before the output directory exists.
set -u
CDPR=$1
SRC=$2
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
T=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] || rm -rf "$T"' EXIT
CIRCLE=(--set trajectory.kind=ellipse --set trajectory.radius_x=3 --set trajectory.radius_y=3 --set 'trajectory.center=[0,0,6]')

# codes DIR: "code cable first_t" of every warning of DIR/summary.json, one a line
codes() {
    python3 -c "
import json
for w in json.load(open('$1/summary.json'))['warnings']:
    print(w['code'], w['cable'], w['first_t'])"
}

# ---- check: the issue's circle at 6 m height, the lower cables slack from the start ----
"$CDPR" check "${CIRCLE[@]}" >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 0 ] || fail "check circle: exit status $rc, expected 0 (warnings only)"
n=$(grep -c 'pre-flight: warning: preflight_lower_slack: at t = [0-9.]* s, the platform at rest at (' "$T/err")
[ "$n" -ge 2 ] || fail "check circle: $n lower cables slack in the pre-flight (the issue found two): $(head -2 "$T/err")"
grep -q 'the pre-flight check found [0-9]* problem' "$T/out" || fail "check circle: stdout does not count the findings"
"$CDPR" check --strict "${CIRCLE[@]}" >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 3 ] || fail "check --strict circle: exit status $rc, expected 3"
grep -q 'pre-flight: error: preflight_lower_slack' "$T/err" || fail "check --strict: the findings are not errors"

# ---- the same facts from another solver: cdpr fk at the rest lengths of t = 0 ----
D=$T/circle
"$CDPR" run --quiet -o "$D" "${CIRCLE[@]}" --set control.enabled=false --set wind.enabled=false \
    --set simulation.duration=1 --set output.precision=17 >"$T/out" 2>"$T/err" || fail "run circle: exit status $?"
grep -q 'pre-flight: warning: preflight_lower_slack' "$T/err" || fail "run circle: no pre-flight warning on stderr"
codes "$D" | head -1 | grep -q '^preflight_' || fail "run circle: summary.json does not list the pre-flight first"
L=$(python3 -c "
import csv
r = next(csv.DictReader(open('$D/timeseries.csv')))
print(','.join(r['cable%d_rest_length' % i] for i in range(1, 9)))")
"$CDPR" fk "${CIRCLE[@]}" --rest-lengths "$L" --json >"$T/fk.json" || fail "fk at t = 0 failed"
python3 - "$T/fk.json" "$L" >"$T/slack" <<'EOF'
import json, math, sys
fk = json.load(open(sys.argv[1]))
l0 = [float(x) for x in sys.argv[2].split(",")]
ES = 130e9 * math.pi * 0.006 ** 2          # the paper robot's Dyneema: E, 12 mm
for i in range(4, 8):                      # the lower cables 5..8
    half = 0.5 * ES * (5 / 2e5) / l0[i]    # tension at eq. 3's half activation (a = 5, b = 2e5)
    if fk["tensions"][i] < half:
        print(i + 1)
EOF
want=$(tr '\n' ' ' <"$T/slack")
got=$(codes "$D" | awk '$1 == "preflight_lower_slack" && $3 == 0 { printf "%s ", $2 }')
[ "$got" = "$want" ] || fail "circle at t = 0: fk finds lower cables '$want' slack, the pre-flight '$got'"
[ "$(wc -w <"$T/slack")" -ge 2 ] || fail "circle at t = 0: fk finds fewer than two lower cables slack ($want)"

# ---- --strict run: refused before the output directory exists ----
"$CDPR" run --quiet --strict -o "$T/strict" "${CIRCLE[@]}" >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 3 ] || fail "run --strict circle: exit status $rc, expected 3"
[ ! -e "$T/strict" ] || fail "run --strict circle: the output directory was created"
grep -q 'not run: --strict and the pre-flight check found' "$T/err" || fail "run --strict: no refusal line"

# ---- a cable above force_max: the first instant named is the first where fk says so ----
"$CDPR" check --set 'robot.cables[3].force_max=1600' >"$T/out" 2>"$T/err"
t1=$(sed -n 's/.*preflight_over_max: at t = \([0-9.]*\) s.*/\1/p' "$T/err" | head -1)
if [ -z "$t1" ]; then
    fail "force_max 1600: no preflight_over_max ($(head -1 "$T/err"))"
else
    D=$T/fmax
    "$CDPR" run --quiet -o "$D" --set 'robot.cables[3].force_max=1600' --set control.enabled=false \
        --set wind.enabled=false --set simulation.duration="$(awk -v t="$t1" 'BEGIN { print t + 0.5 }')" \
        --set output.precision=17 >"$T/out" 2>"$T/err" || fail "force_max run: exit status $?"
    for tt in "$(awk -v t="$t1" 'BEGIN { printf "%.2f", t - 0.1 }')" "$t1"; do
        L=$(python3 -c "
import csv
for r in csv.DictReader(open('$D/timeseries.csv')):
    if abs(float(r['t']) - $tt) < 1e-9:
        print(','.join(r['cable%d_rest_length' % i] for i in range(1, 9)))")
        [ -n "$L" ] || { fail "force_max: no row at t = $tt"; continue; }
        T3=$("$CDPR" fk --set 'robot.cables[3].force_max=1600' --rest-lengths "$L" --json |
            python3 -c "import json, sys; print(json.load(sys.stdin)['tensions'][2])")
        if [ "$tt" = "$t1" ]; then
            awk -v x="$T3" 'BEGIN { exit !(x > 1600) }' || fail "force_max: at t = $tt fk gives cable 3 $T3 N, not above 1600"
        elif [ "$(awk -v t="$tt" 'BEGIN { print (t >= 0) }')" = 1 ]; then
            awk -v x="$T3" 'BEGIN { exit !(x <= 1600) }' || fail "force_max: already $T3 N at t = $tt, before the first instant named"
        fi
    done
fi

# ---- the platform under the ground ----
"$CDPR" check --set 'trajectory.center=[0,0,0.2]' >"$T/out" 2>"$T/err"
grep -q 'preflight_below_ground: at t = 0.000 s, the platform at rest at (.*) m has an anchor below the ground' "$T/err" ||
    fail "centre at 0.2 m: no preflight_below_ground at t = 0 ($(head -1 "$T/err"))"

[ -n "${KEEP:-}" ] && echo "kept $T"
[ $fails -eq 0 ] && echo "ok: cli_preflight"
exit $((fails > 0))
