#!/bin/bash
# bench_paper.sh [CDPR] [OUT] — how long the whole `cdpr paper` takes (every figure and every run's
# plots), on all cores (budget: 15 s on a 2-core machine) and, to compare, on one thread (-j 1).
# Not a test: prints, for each, the wall and processor time of the command (`time`, gnuplot
# included), the ratio of the serial wall time to the parallel one, and the breakdown of OUT/timing.md;
# and checks that both wrote the same results.md and time series (byte for byte). On a machine that
# other jobs share, the wall times are what those jobs leave: compare the ratio, or the processor
# times. Use a Release build:
#   cmake -S . -B build-rel -DCMAKE_BUILD_TYPE=Release && cmake --build build-rel && bench/bench_paper.sh build-rel/cdpr
set -u
CDPR=${1:-build/cdpr}
OUT=${2:-$(mktemp -d)/paper}
BUDGET=15
[ -x "$CDPR" ] || { echo "bench_paper: no cdpr binary at $CDPR (give its path)"; exit 2; }
mkdir -p "$(dirname "$OUT")" || exit 2

TIMEFORMAT='%R %U %S'
measure() { # NAME ARGS...: runs cdpr paper into $OUT.NAME, sets wall_NAME and cpu_NAME
    local name=$1 t rc
    shift
    t=$({ time "$CDPR" paper -o "$OUT.$name" --force --quiet "$@" >/dev/null 2>"$OUT.$name.stderr"; } 2>&1)
    rc=$?
    read -r w u s <<<"$t"
    printf -v "wall_$name" '%s' "$w"
    printf -v "cpu_$name" '%s' "$(awk -v u="$u" -v s="$s" 'BEGIN { printf "%.1f", u + s }')"
    echo "cdpr paper $* -> $OUT.$name (exit status $rc): wall $w s, CPU $(eval echo \$cpu_$name) s (user $u, system $s)"
    [ $rc -eq 0 ] || echo "  (not everything was made: see $OUT.$name/results.md and $OUT.$name.stderr)"
    sed -n '3p' "$OUT.$name/timing.md"
    awk -F'|' '/^\| run \|/ { on = 1 } on && /^\| [a-z_]+ \|/ && $2 !~ /run/ {
        for (i = 2; i <= 6; i++) gsub(/^ +| +$/, "", $i)
        printf "  %-18s simulation %7s s (%6sx real time), its plots %6s s\n", $2, $4, $5, $6 }' "$OUT.$name/timing.md"
    sed -n 's/^Figures 1–11: /  figures 1-11: /p' "$OUT.$name/timing.md"
}
load_before=$(cut -d' ' -f1 /proc/loadavg)
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"
measure parallel
measure serial -j 1
load_after=$(cut -d' ' -f1 /proc/loadavg)
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"

same=yes
cmp -s "$OUT.parallel/results.md" "$OUT.serial/results.md" || { same=no; echo "results.md differs between -j 1 and the default"; }
for f in "$OUT.serial"/runs/*/timeseries.csv "$OUT.serial"/runs/*/plots/data.csv; do
    g=$OUT.parallel/${f#"$OUT.serial/"}
    cmp -s "$f" "$g" || { same=no; echo "${f#"$OUT.serial/"} differs between -j 1 and the default"; }
done
echo
echo "outputs byte-identical with -j 1 and the default: $same"
awk -v s="$wall_serial" -v p="$wall_parallel" -v cs="$cpu_serial" -v cp="$cpu_parallel" -v b=$BUDGET 'BEGIN {
    printf "serial / parallel: wall %.2f (CPU %.1f s / %.1f s)\n", s / p, cs, cp
    printf "budget %d s wall on all cores: %s\n", b, (p <= b ? "met" : "EXCEEDED (see the load average: other jobs share the machine)") }'
# for scripts/update-docs.sh (the numbers README.md and docs/paper.md quote, when this output is
# committed as bench/results/paper.txt)
awk -v s="$wall_serial" -v p="$wall_parallel" -v cs="$cpu_serial" -v cp="$cpu_parallel" -v l0="$load_before" \
    -v l1="$load_after" -v n="$(nproc)" -v same=$same 'BEGIN {
    printf "bench-paper: cores %d\nbench-paper: load %.0f\n", n, (l0 + l1) / 2
    printf "bench-paper: wall_parallel %.1f\nbench-paper: cpu_parallel %.1f\n", p, cp
    printf "bench-paper: wall_serial %.1f\nbench-paper: cpu_serial %.1f\n", s, cs
    printf "bench-paper: ratio %.2f\nbench-paper: identical %s\n", s / p, same }'
