#!/bin/bash
# cli_warnings.sh CDPR SRC — a run says what should not be trusted: each warning of `cdpr run` is checked against
# the time series it comes with, recomputed here from the columns (stretch = length - rest_length, eq. 3's
# half-activation at a/b, tensions, the platform's anchors from its pose, the corrections); summary.json's
# status is "complete" only without warnings; stderr has one line per warning, capped; --strict fails the
# run with exit 3; ez_est_error is null when no estimator ran.
set -u
CDPR=$1
SRC=$2
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
T=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] || rm -rf "$T"' EXIT
command -v python3 >/dev/null || { echo "python3 missing"; exit 1; }

# warn DIR CODE CABLE FIELD: a field of the warning (code, cable) of DIR/summary.json ('' when absent)
warn() {
    python3 - "$1/summary.json" "$2" "$3" "$4" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
for w in s["warnings"]:
    if w["code"] == sys.argv[2] and w["cable"] == int(sys.argv[3]):
        print(w[sys.argv[4]])
        break
EOF
}

# ---- the issue's circle: radius 3 m at 6 m height, closed loop: the lower cables go slack ----
D=$T/circle
"$CDPR" run --quiet -o "$D" --set trajectory.kind=ellipse --set trajectory.radius_x=3 --set trajectory.radius_y=3 \
    --set 'trajectory.center=[0,0,6]' --set simulation.duration=40 --set output.precision=17 >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 0 ] || fail "circle: exit status $rc"
grep -q '"status": "complete_with_warnings"' "$D/summary.json" || fail "circle: status is not complete_with_warnings"
n_lines=$(grep ': warning: ' "$T/err" | grep -vc ': pre-flight: ')
[ "$n_lines" -ge 4 ] && [ "$n_lines" -le 13 ] || fail "circle: $n_lines warning lines on stderr (4 to 12 + 1 expected)"
grep -q "warnings (stderr, $D/summary.json)" "$T/out" || fail "circle: stdout does not count the warnings"
# per cable from the time series: slack rows (stretch < a/b = 5 / 2e5 m), pushing rows (tension < 0)
python3 - "$D/timeseries.csv" >"$T/facts" <<'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for i in range(1, 9):
    slack = [float(r["t"]) for r in rows
             if float(r["cable%d_length" % i]) - float(r["cable%d_rest_length" % i]) < 5 / 2e5]
    push = [float(r["t"]) for r in rows if float(r["cable%d_tension" % i]) < 0]
    print(i, len(slack), slack[0] if slack else "-", slack[-1] if slack else "-", len(push))
corr = max(abs(float(r[k])) for r in rows for k in r if k.endswith("_correction"))
print("corr", corr)
EOF
lower_slack=0
while read -r i n first last push; do
    [ "$i" = corr ] && { [ "$n" = 0.0 ] || fail "circle: a correction is $n, not 0"; continue; }
    got=$(warn "$D" cable_slack "$i" count)
    if [ "$n" -eq 0 ]; then
        [ -z "$got" ] || fail "circle: cable $i warned slack ($got rows) but never slack in the series"
    else
        [ "$got" = "$n" ] || fail "circle: cable $i slack in $n rows of the series, the warning counts '$got'"
        [ "$i" -ge 5 ] && lower_slack=$((lower_slack + 1))
        awk -v a="$(warn "$D" cable_slack "$i" first_t)" -v b="$first" -v c="$(warn "$D" cable_slack "$i" last_t)" -v d="$last" \
            'BEGIN { exit !(a == b && c == d) }' || fail "circle: cable $i slack from $first to $last s, the warning says otherwise"
    fi
    gotp=$(warn "$D" cable_negative_tension "$i" count)
    [ "${gotp:-0}" = "$push" ] || fail "circle: cable $i pushes in $push rows, cable_negative_tension counts '${gotp:-0}'"
done <"$T/facts"
[ $lower_slack -ge 2 ] || fail "circle: $lower_slack lower cables slack (the issue found two)"
[ -n "$(warn "$D" compensation_never_acted 0 code)" ] || fail "circle: compensation_never_acted missing"
[ -n "$(warn "$D" estimator_invalid_slack 0 code)" ] || fail "circle: estimator_invalid_slack missing"
# --strict: a run with a warning of its own (no pre-flight finding: the six-tower robot, rtol under atol's
# shadow) fails with exit status 3, its summary says failed
"$CDPR" run "$SRC/examples/six-towers.yaml" --quiet --strict -o "$T/strict" --set simulation.duration=0.5 \
    --set simulation.rtol=1e-12 >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 3 ] || fail "--strict: exit status $rc, expected 3"
grep -q '"status": "failed"' "$T/strict/summary.json" || fail "--strict: summary.json does not say failed"
grep -q -- '--strict: the run has' "$T/err" || fail "--strict: no failure line on stderr"

# ---- winches at their speed limit: a row interval where a correction moved at the limit the whole time ----
D=$T/winch
"$CDPR" run --quiet -o "$D" --set simulation.duration=5 --set control.winch.speed_max=1e-5 --set output.precision=17 \
    >"$T/out" 2>"$T/err" || fail "winch: exit status $?"
python3 - "$D/timeseries.csv" >"$T/facts" <<'EOF2'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for i in range(1, 5):
    c = [float(r["cable%d_correction" % i]) for r in rows]
    t = [float(r["t"]) for r in rows]
    v = max(abs(c[k + 1] - c[k]) / (t[k + 1] - t[k]) for k in range(len(c) - 1))
    print(i, "limit" if v >= 0.999e-5 else "free", "%.6g" % v, "over" if v > 1.001e-5 else "ok")
EOF2
while read -r i state v over; do
    [ "$over" = ok ] || fail "winch: cable $i moved at $v m/s, over its 1e-5 m/s limit"
    got=$(warn "$D" winch_speed_limit "$i" code)
    [ "$state" = limit ] && [ -z "$got" ] && fail "winch: cable $i ran at its limit ($v m/s) without winch_speed_limit"
    [ "$state" = free ] && [ -n "$got" ] && fail "winch: cable $i never at its limit ($v m/s), yet winch_speed_limit"
done <"$T/facts"
grep -q ' limit ' "$T/facts" || fail "winch: no cable at its limit (the test needs one): $(cat "$T/facts")"

# ---- a cable above its force_max: rows above it, from the series ----
D=$T/fmax
"$CDPR" run --quiet -o "$D" --set simulation.duration=20 --set 'robot.cables[3].force_max=1600' \
    --set output.precision=17 >"$T/out" 2>"$T/err" || fail "force_max: exit status $?"
n=$(python3 -c "
import csv, sys
print(sum(float(r['cable3_tension']) > 1600 for r in csv.DictReader(open('$D/timeseries.csv'))))")
[ "$n" -gt 0 ] || fail "force_max: cable 3 never above 1600 N in the series (the test needs it)"
[ "$(warn "$D" cable_over_max 3 count)" = "$n" ] || fail "force_max: $n rows above 1600 N, cable_over_max counts '$(warn "$D" cable_over_max 3 count)'"

# ---- the platform's anchors below the ground: from z, roll, pitch and the distal anchors ----
D=$T/ground
"$CDPR" run --quiet -o "$D" --set simulation.duration=5 --set 'trajectory.center=[0,0,0.2]' --set control.enabled=false \
    --set wind.enabled=false --set output.precision=17 >"$T/out" 2>"$T/err" || fail "ground: exit status $?"
n=$(python3 -c "
import csv, math
n = 0
for r in csv.DictReader(open('$D/timeseries.csv')):
    z, a, b, c = (float(r[k]) for k in ('z', 'roll', 'pitch', 'yaw'))
    low = 1e9
    for bx, by, bz in [(sx * 0.28284271247461906, sy * 0.28284271247461906, sz * 0.25)
                       for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]:
        # world z of R b, R = Rz(yaw) Ry(pitch) Rx(roll): its third row
        wz = -math.sin(b) * bx + math.cos(b) * math.sin(a) * by + math.cos(b) * math.cos(a) * bz
        low = min(low, z + wz)
    n += low < 0
print(n)")
[ "$n" -gt 0 ] || fail "ground: no row below the ground (the test needs some)"
[ "$(warn "$D" platform_below_ground 0 count)" = "$n" ] || fail "ground: $n rows below, the warning counts '$(warn "$D" platform_below_ground 0 count)'"

# ---- tolerances: rtol under atol's shadow; a tolerance the 1 kHz sample leaves without effect ----
D=$T/rtol
"$CDPR" run --quiet -o "$D" --set simulation.duration=1 --set simulation.rtol=1e-12 >"$T/out" 2>"$T/err"
[ -n "$(warn "$D" tolerance_masked 0 code)" ] || fail "rtol 1e-12 with atol 1e-6: tolerance_masked missing"
D=$T/tol9
"$CDPR" run --quiet -o "$D" --set simulation.duration=2 --set simulation.rtol=1e-9 --set simulation.atol=1e-9 >"$T/out" 2>"$T/err"
steps=$(python3 -c "import json; s = json.load(open('$D/summary.json'))['solver']; print(s['steps'] - s['samples'], s['rejected_steps'])")
if [ "$steps" = "2 0" ]; then
    [ -n "$(warn "$D" tolerance_no_effect 0 code)" ] || fail "tolerance 1e-9: one step per sample, tolerance_no_effect missing"
else
    [ -z "$(warn "$D" tolerance_no_effect 0 code)" ] || fail "tolerance 1e-9: steps beyond the samples ($steps), yet tolerance_no_effect"
fi
# a run with nothing to warn about is "complete", and quiet: the six-tower robot in open loop, no estimator
D=$T/plain
"$CDPR" run "$SRC/examples/six-towers.yaml" --quiet -o "$D" --set simulation.duration=2 --set control.enabled=false \
    --set control.observe=false >"$T/out" 2>"$T/err" || fail "six towers 2 s: exit status $?"
grep -q '"status": "complete",' "$D/summary.json" || fail "six towers 2 s run: not complete ($(grep -o '"code": "[a-z_]*"' "$D/summary.json" | head -3))"
[ ! -s "$T/err" ] || fail "six towers 2 s run: stderr is not empty: $(head -1 "$T/err")"

# ---- no estimator (the small robot has no lower cables): ez_est_error is null ----
D=$T/small
"$CDPR" run "$SRC/examples/small.yaml" --quiet -o "$D" --set simulation.duration=1 >"$T/out" 2>"$T/err"
grep -q '"ez_est_error": {"rms": null, "max_abs": null}' "$D/summary.json" || fail "small robot: ez_est_error is not null"

[ -n "${KEEP:-}" ] && echo "kept $T"
[ $fails -eq 0 ] && echo "ok: cli_warnings"
exit $((fails > 0))
