#!/bin/bash
# bench_paper.sh [CDPR] [OUT] — how long the whole `cdpr paper` takes on one core (budget: 60 s).
# Not a test: prints the wall time of each run (simulation, and its plots/), of the figures, and the
# total, read from OUT/results.md, plus the CPU time of the whole command. Use a Release build:
#   cmake -S . -B build-rel -DCMAKE_BUILD_TYPE=Release && cmake --build build-rel && bench/bench_paper.sh build-rel/cdpr
set -u
CDPR=${1:-build/cdpr}
OUT=${2:-$(mktemp -d)/paper}
BUDGET=60
[ -x "$CDPR" ] || { echo "bench_paper: no cdpr binary at $CDPR (give its path)"; exit 2; }
mkdir -p "$(dirname "$OUT")" || exit 2
pin=()
command -v taskset >/dev/null && pin=(taskset -c 0) # one core, as the budget says

TIMEFORMAT='%R %U %S'
t=$({ time "${pin[@]}" "$CDPR" paper -o "$OUT" --force --quiet >/dev/null 2>"$OUT.stderr"; } 2>&1)
rc=$?
read -r wall user sys <<<"$t"
echo "cdpr paper -> $OUT (exit status $rc)"
[ $rc -eq 0 ] || echo "  (not everything was made: see $OUT/results.md and $OUT.stderr)"
echo
printf "%-18s %14s %10s %10s  %s\n" run "simulated (s)" "wall (s)" "plots (s)" status
awk -F'|' '/^## Runs/ { on = 1; next } /^## / { on = 0 }
           on && /^\| [a-z_]+ \|/ && $2 !~ /run/ {
               gsub(/^ +| +$/, "", $2); for (i = 5; i <= 8; i++) gsub(/^ +| +$/, "", $i)
               split($8, s, ":"); printf "%-18s %14s %10s %10s  %s\n", $2, $5, $6, $7, s[1] }' "$OUT/results.md"
figs=$(sed -n 's/.*(figures \([0-9.]*\) s).*/\1/p' "$OUT/results.md")
echo
echo "figures 1-11:      ${figs:-?} s"
echo "total wall time:   $wall s (CPU: user $user s, system $sys s; gnuplot included)"
awk -v w="$wall" -v b=$BUDGET 'BEGIN { printf "budget %d s: %s\n", b, (w <= b ? "met" : "EXCEEDED") }'
