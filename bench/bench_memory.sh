#!/bin/bash
# bench_memory.sh [CDPR] [DURATIONS...] — peak resident memory of `cdpr run` by simulated duration: the paper's
# final configuration in open loop (wind, damper, noisy sensors observed at each row; the controller's memory
# does not depend on the duration, and open loop keeps 26,500 s to a minute of CPU) with the figure-eight flown
# duration / 265 times (trajectory.laps) so that the rest-length table and the wind record both grow with the
# run, the rest-length table at 40 Hz (26,500 s at 50 Hz would pass its 10-million-entry set-up bound),
# no time series written (output.format none: memory, not disk). Prints duration, peak RSS (GNU time's
# maximum resident set size), CPU time and the run's status. bench/results/memory.txt keeps one table.
set -eu
CDPR=${1:-build/cdpr}
shift || true
DURATIONS=${*:-265 2650 26500}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
printf '%10s %6s %12s %10s %s\n' duration laps "peak RSS" "CPU s" status
for d in $DURATIONS; do
    laps=$(awk -v d="$d" 'BEGIN { l = int(d / 265 + 0.5); print l < 1 ? 1 : l }')
    rm -rf "$T/run"
    /usr/bin/time -f '%M %U %S' -o "$T/time" "$CDPR" run --quiet -o "$T/run" --set trajectory.laps="$laps" \
        --set simulation.duration="$d" --set simulation.rest_table_rate=40 --set control.enabled=false --set output.format=none >/dev/null 2>&1 || true
    read -r kb u s <"$T/time"
    st=$(sed -n 's/.*"status": "\([a-z]*\)".*/\1/p' "$T/run/summary.json" 2>/dev/null | head -1)
    awk -v d="$d" -v l="$laps" -v kb="$kb" -v u="$u" -v s="$s" -v st="${st:-none}" \
        'BEGIN { printf "%10d %6d %9.1f MB %10.1f %s\n", d, l, kb / 1024, u + s, st }'
done
