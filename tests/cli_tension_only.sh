#!/bin/bash
# cli_tension_only.sh CDPR SRC — cables never push, the tower solve never fails, and runs that slacken
# cables quickly converge as the tolerance is tightened:
#  - every row of every run of `cdpr paper` has every tension >= -1e-9 N and no tower solve failed;
#  - the paper robot released off equilibrium (BDF, rtol = atol = 1e-7, the run that failed at 0.18 s
#    when eq. 3 x eq. 4 could push) completes and agrees with a dp45 reference at 1e-12 within 1e-6 m;
#  - examples/small.yaml (paper coupling) released 10 mm off its target with a fast twist (its cables slacken within
#    milliseconds, towers bending) at rtol = atol = 1e-8, 1e-10, 1e-12: each completes, tensions stay
#    >= -1e-9 N, and the positions converge: |x(1e-10) - x(1e-12)| at least 20x below
#    |x(1e-8) - x(1e-12)|, and each below 1e5 times its tolerance (the error growth that the slack
#    phases give; measured 2e-4 m and 1.2e-6 m);
#  - the paper's wind_unfiltered run (a lower cable goes slack) at rtol = atol = 1e-8 and 1e-10
#    completes with no failed tower solve, and the two agree within 1e-6 m up to t = 170 s (after
#    that the unstable loop amplifies any difference; docs/model.md).
set -u
CDPR=$1
SRC=$2
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
die() { echo "FAIL: $*"; exit 1; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

# min_tension CSV: the smallest value of any *_tension column in any row
min_tension() {
    awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i ~ /_tension$/) c[++n] = i; next }
             { for (k = 1; k <= n; ++k) { v = $(c[k]) + 0; if (!seen || v < m) { m = v; seen = 1 } } }
             END { if (!seen) print "none"; else printf "%.6g\n", m }' "$1"
}
# tensions_ok DIR LABEL: every tension >= -1e-9 N and no failed tower solve in DIR's run
tensions_ok() {
    local csv=$1/timeseries.csv sum=$1/summary.json
    [ -s "$csv" ] || { fail "$2: $csv missing"; return; }
    local m
    m=$(min_tension "$csv")
    awk -v m="$m" 'BEGIN { exit !(m != "none" && m >= -1e-9) }' || fail "$2: a tension of $m N"
    grep -q '"tower_solve_failures": 0,' "$sum" || fail "$2: tower solves failed: $(grep -o '"tower_solve_failures": [0-9]*' "$sum")"
    echo "$2: min tension $m N, $(grep -o '"tower_solve_failures": [0-9]*' "$sum")"
}
# maxdiff A.csv B.csv [TMAX]: the largest |x|, |y|, |z| difference between the rows of two runs (t <= TMAX)
maxdiff() {
    awk -F, -v tmax="${3:-1e300}" '
        FNR == 1 { for (i = 1; i <= NF; ++i) if ($i == "x" || $i == "y" || $i == "z") c[++n] = i; n = n > 3 ? 3 : n; next }
        NR == FNR { for (k = 1; k <= 3; ++k) a[FNR, k] = $(c[k]); rows = FNR; next }
        $1 + 0 <= tmax { for (k = 1; k <= 3; ++k) { d = $(c[k]) - a[FNR, k]; if (d < 0) d = -d; if (d > m) m = d } ; cnt++ }
        END { if (cnt < 10) print "none"; else printf "%.3g\n", m }' "$1" "$2"
}
run() { # DIR ARGS...: a quiet run that must complete
    local dir=$1
    shift
    "$CDPR" run "$@" -o "$dir" --quiet >"$T/out" 2>"$T/err"
    local rc=$?
    [ $rc -eq 0 ] || { cat "$T/err"; fail "cdpr run $* exited $rc"; return 1; }
}

# 1. the paper's runs
"$CDPR" paper --no-run-plots -o "$T/paper" --quiet >"$T/paper.out" 2>"$T/paper.err"
rc=$?
[ $rc -eq 0 ] || { cat "$T/paper.err"; fail "cdpr paper exited $rc"; }
n=0
for d in "$T"/paper/runs/*/; do
    tensions_ok "${d%/}" "paper $(basename "$d")"
    n=$((n + 1))
done
[ $n -eq 7 ] || fail "cdpr paper made $n runs, expected 7"

# 2. off equilibrium, BDF
OFF=(--set control.enabled=false --set wind.enabled=false --set damper.enabled=false --set simulation.duration=4
     --set 'simulation.initial_state={pose: [0.01, 0, 3.99, 0, 0, 0], twist: [0.01, -0.01, 0.005, 0, 0, 0.002]}')
if run "$T/bdf" "${OFF[@]}" --set simulation.method=bdf --set simulation.rtol=1e-7 --set simulation.atol=1e-7 &&
   run "$T/ref" "${OFF[@]}" --set simulation.rtol=1e-12 --set simulation.atol=1e-12; then
    tensions_ok "$T/bdf" "off equilibrium, bdf 1e-7"
    tensions_ok "$T/ref" "off equilibrium, dp45 1e-12"
    d=$(maxdiff "$T/ref/timeseries.csv" "$T/bdf/timeseries.csv")
    echo "off equilibrium: bdf at 1e-7 against dp45 at 1e-12: $d m"
    awk -v d="$d" 'BEGIN { exit !(d != "none" && d <= 1e-6) }' || fail "bdf at 1e-7 is $d m from the reference"
fi

# 3. convergence study on a robot whose cables slacken fast. Under the paper's tower coupling, as
# measured when the law was made tension-only; with the reciprocal (or projected) stretch the same
# release is more sensitive: 0.59 mm at 1e-8 and 57 um at 1e-10 against 1e-12, and the projected
# rule, which shares its stretch but not its wrench term, is as sensitive (docs/model.md)
FAST=("$SRC/examples/small.yaml" --set simulation.duration=6 --set robot.tower_coupling=paper
      --set 'simulation.initial_state={pose: [0.01, 0, 3.99, 0, 0, 0], twist: [0.05, -0.05, 0.025, 0, 0, 0.01]}')
ok=1
for tol in 1e-8 1e-10 1e-12; do
    run "$T/s$tol" "${FAST[@]}" --set simulation.rtol=$tol --set simulation.atol=$tol || { ok=0; continue; }
    tensions_ok "$T/s$tol" "small robot, fast slackening, tolerance $tol"
done
if [ $ok -eq 1 ]; then
    m=$(min_tension "$T/s1e-12/timeseries.csv")
    awk -v m="$m" 'BEGIN { exit !(m < 1e-3) }' || fail "the small robot's cables did not slacken (min tension $m N): the case tests nothing"
    e8=$(maxdiff "$T/s1e-12/timeseries.csv" "$T/s1e-8/timeseries.csv")
    e10=$(maxdiff "$T/s1e-12/timeseries.csv" "$T/s1e-10/timeseries.csv")
    echo "small robot: |x(1e-8) - x(1e-12)| = $e8 m, |x(1e-10) - x(1e-12)| = $e10 m"
    awk -v a="$e8" -v b="$e10" 'BEGIN { exit !(a != "none" && b != "none" && b * 20 <= a && a <= 1e-3 && b <= 1e-5) }' ||
        fail "no convergence: $e8 m at 1e-8, $e10 m at 1e-10"
fi

# 4. the unstable loop of the paper at tight tolerances
for tol in 1e-8 1e-10; do
    "$CDPR" paper --only wind_unfiltered --no-run-plots --set simulation.rtol=$tol --set simulation.atol=$tol \
        -o "$T/wu$tol" --quiet >/dev/null 2>"$T/wu.err"
    rc=$?
    [ $rc -eq 0 ] || { cat "$T/wu.err"; fail "wind_unfiltered at $tol exited $rc"; }
    tensions_ok "$T/wu$tol/runs/wind_unfiltered" "wind_unfiltered, tolerance $tol"
done
d=$(maxdiff "$T/wu1e-10/runs/wind_unfiltered/timeseries.csv" "$T/wu1e-8/runs/wind_unfiltered/timeseries.csv" 170)
echo "wind_unfiltered: |x(1e-8) - x(1e-10)| up to 170 s = $d m"
awk -v d="$d" 'BEGIN { exit !(d != "none" && d <= 1e-6) }' || fail "wind_unfiltered at 1e-8 and 1e-10 differ by $d m before 170 s"

if [ $fails -ne 0 ]; then echo "cli_tension_only: $fails failure(s)"; exit 1; fi
echo "cli_tension_only: all checks passed"
