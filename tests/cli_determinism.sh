#!/bin/bash
# cli_determinism.sh CDPR SRC — a run is a function of its scenario: the paper's robot with wind,
# closed-loop control and noisy (seeded) sensors, run twice, gives byte-identical timeseries.csv and
# resolved.yaml, and a summary.json that differs at most in its "timing" line; running the written
# resolved.yaml gives the same time series byte for byte. A different wind seed must change the time
# series (the comparison is sensitive to the inputs it claims to cover).
set -u
CDPR=$1
SRC=$2
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
die() { echo "FAIL: $*"; exit 1; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

SETS=(--set simulation.duration=4 --set wind.enabled=true --set wind.mean_speed=8 --set control.enabled=true)
run() { # DIR ARGS...: a quiet run that must succeed
    local dir=$1
    shift
    "$CDPR" run "$@" -o "$dir" --quiet >"$T/out" 2>"$T/err" || { cat "$T/err"; die "cdpr run $* exited $?"; }
}
run "$T/a" "$SRC/examples/paper.yaml" "${SETS[@]}"
run "$T/b" "$SRC/examples/paper.yaml" "${SETS[@]}"

# the runs are what they claim: 4 s at 100 Hz (header + 401 rows), wind and control on
[ "$(wc -l <"$T/a/timeseries.csv")" -eq 402 ] || fail "timeseries.csv has $(wc -l <"$T/a/timeseries.csv") lines, expected 402"
grep -A1 '^wind:' "$T/a/resolved.yaml" | grep -q 'enabled: true' || fail "resolved.yaml: the wind is not enabled"
grep -A1 '^control:' "$T/a/resolved.yaml" | grep -q 'enabled: true' || fail "resolved.yaml: control is not enabled"

cmp -s "$T/a/timeseries.csv" "$T/b/timeseries.csv" || fail "timeseries.csv differs between two identical runs: $(cmp "$T/a/timeseries.csv" "$T/b/timeseries.csv")"
cmp -s "$T/a/resolved.yaml" "$T/b/resolved.yaml" || fail "resolved.yaml differs between two identical runs"

# summary.json: exactly one "timing" line, and everything else identical (compared by hash)
for r in a b; do
    [ "$(grep -c '"timing"' "$T/$r/summary.json")" -eq 1 ] || fail "summary.json of run $r: expected one \"timing\" line"
done
[ "$(grep -vc '"timing"' "$T/a/summary.json")" -ge 20 ] || fail "summary.json is nearly empty"
ha=$(grep -v '"timing"' "$T/a/summary.json" | sha256sum | cut -d' ' -f1)
hb=$(grep -v '"timing"' "$T/b/summary.json" | sha256sum | cut -d' ' -f1)
[ "$ha" = "$hb" ] || { fail "summary.json differs beyond its timing line"; diff <(grep -v '"timing"' "$T/a/summary.json") <(grep -v '"timing"' "$T/b/summary.json") | head -5; }

# the resolved file reproduces the run, and resolves to itself
run "$T/c" "$T/a/resolved.yaml"
cmp -s "$T/a/timeseries.csv" "$T/c/timeseries.csv" || fail "cdpr run DIR/resolved.yaml: timeseries.csv differs: $(cmp "$T/a/timeseries.csv" "$T/c/timeseries.csv")"
cmp -s <(grep -v '^# source:' "$T/a/resolved.yaml") <(grep -v '^# source:' "$T/c/resolved.yaml") ||
    fail "the resolved file of a resolved run differs (beyond its source comment)"
hc=$(grep -v '"timing"\|"scenario"' "$T/c/summary.json" | sha256sum | cut -d' ' -f1)
ha2=$(grep -v '"timing"\|"scenario"' "$T/a/summary.json" | sha256sum | cut -d' ' -f1)
[ "$hc" = "$ha2" ] || fail "summary.json of the resolved run differs beyond its timing and scenario lines"

# sensitivity: another wind seed gives another time series (same length)
run "$T/d" "$SRC/examples/paper.yaml" "${SETS[@]}" --set wind.seed=2
[ "$(wc -l <"$T/d/timeseries.csv")" -eq 402 ] || fail "the run with wind.seed=2 has another length"
cmp -s "$T/a/timeseries.csv" "$T/d/timeseries.csv" && fail "wind.seed=2 gives the same time series: the wind is not in the run"

if [ $fails -ne 0 ]; then echo "cli_determinism: $fails failure(s)"; exit 1; fi
echo "cli_determinism: all checks passed"
