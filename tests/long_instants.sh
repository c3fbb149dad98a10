#!/bin/bash
# long_instants.sh CDPR SRC — a closed-loop run reaches its end at the sample index where sample instants
# computed as k * (1 / f_s) used to land one ulp after an output row and stop the run with "step size too small".
# That happened once an ulp of t exceeded the fixed absorption 1e-9 / f_s, i.e. after f_s t of about 1.3e7 to
# 1.6e7 samples whatever the rate: at t = 16,384 s at 1 kHz (100 Hz rows), at t = 128.01 s at 100 kHz. This test
# runs the paper's compensated closed loop at 100 kHz for 130 s (13 million samples, the same floating-point
# situation as a 16,400 s run at 1 kHz, at 1/125 of its simulated time) and checks that it completes with every
# row, the last at exactly 130 s. (A 100,000 s run at 1 kHz is 6 to 10 minutes of CPU: see docs/reliability.md.)
set -u
CDPR=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
"$CDPR" run --quiet -o "$T/run" --set simulation.sample_rate=1e5 --set simulation.duration=130 --set output.rate=100 \
    --set output.columns='[pose]' --set control.enabled=true --set sensors.ideal=true --set wind.enabled=false \
    --set damper.enabled=false >"$T/out" 2>"$T/err" || fail "the run stopped: exit $? ($(tail -1 "$T/err"))"
# it ends complete (with warnings: the paper robot's upper and lower cables cross, preflight_cable_contact),
# and no warning says the numbers broke on the way
grep -Eq '"status": "complete(_with_warnings)?"' "$T/run/summary.json" 2>/dev/null || fail "status is not complete"
grep -Eq '"code": "(nonfinite_output|tower_solve_failed)"' "$T/run/summary.json" && fail "a numerical warning in the run"
rows=$(($(wc -l <"$T/run/timeseries.csv") - 1))
[ "$rows" -eq 13001 ] || fail "$rows rows, expected 13001 (0 to 130 s at 100 Hz)"
last=$(tail -1 "$T/run/timeseries.csv" | cut -d, -f1)
[ "$last" = "130" ] || fail "the last row is at t = $last, expected 130"
[ $fails -eq 0 ] && echo "long_instants: a 130 s closed loop at 100 kHz ran to its end ($rows rows)"
exit $((fails > 0))
