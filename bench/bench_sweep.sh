#!/bin/bash
# bench_sweep.sh [CDPR] [RUNS] [DURATION] — study throughput of `cdpr sweep`: runs per minute with 1 and 2
# worker threads, and with 1 and 2 MPI ranks (one thread each) when the build has MPI; the scaling
# efficiency from 1 to 2 workers, on wall time (T1 / 2 T2) and on the study's CPU time (C1 / C2: the CPU a
# run costs when two run at once, against alone; 1 = no cost from running in parallel). The study is the
# paper's final configuration (closed loop, wind, filters, damper, noisy sensors) with RUNS wind seeds of
# DURATION s each. Each configuration runs twice (best of 2). Prints a table; bench/results/sweep.txt keeps
# one.
set -eu
CDPR=${1:-build/cdpr}
RUNS=${2:-16}
DURATION=${3:-20}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

cat >"$T/study.yaml" <<EOF
set: {simulation.duration: $DURATION}
vary:
  wind.seed: {from: 1, to: $RUNS, step: 1}
EOF

# timing KEY FILE: a number of study.json's timing block
timing() { sed -n "s/.*\"$1\": \([0-9.e+-]*\).*/\1/p" "$2" | head -1; }

# measure NAME COMMAND...: best wall time of two executions (fresh folders), and the CPU time of that one
measure() {
    local name=$1 best_w= best_c=
    shift
    for k in 1 2; do
        rm -rf "$T/out"
        "$@" "$T/study.yaml" -o "$T/out" --quiet >/dev/null
        local w c
        w=$(timing wall_time_s "$T/out/study.json")
        c=$(timing cpu_time_s "$T/out/study.json")
        if [ -z "$best_w" ] || awk -v a="$w" -v b="$best_w" 'BEGIN { exit !(a < b) }'; then best_w=$w best_c=$c; fi
        cp "$T/out/runs.csv" "$T/$name.csv"
    done
    eval "W_$name=$best_w C_$name=$best_c"
    awk -v n="$name" -v r="$RUNS" -v w="$best_w" -v c="$best_c" \
        'BEGIN { printf "%-10s %8.2f s wall %8.2f s CPU %8.1f runs/min %8.3f s CPU per run\n", n, w, c, 60 * r / w, c / r }'
}

echo "cdpr sweep: $RUNS runs of the final configuration, $DURATION s each ($(nproc) CPUs, load $(cut -d' ' -f1 /proc/loadavg))"
measure j1 "$CDPR" sweep -j 1
measure j2 "$CDPR" sweep -j 2
cmp -s "$T/j1.csv" "$T/j2.csv" || echo "WARNING: runs.csv differs between -j 1 and -j 2"
awk -v w1="$W_j1" -v w2="$W_j2" -v c1="$C_j1" -v c2="$C_j2" 'BEGIN {
    printf "1 -> 2 workers: speed-up %.2f, efficiency on wall time %.0f %%, on CPU time %.0f %%\n", w1 / w2, 100 * w1 / (2 * w2), 100 * c1 / c2 }'
if command -v mpirun >/dev/null && ldd "$CDPR" | grep -q libmpi; then
    measure mpi1 mpirun --oversubscribe -n 1 "$CDPR" sweep -j 1
    measure mpi2 mpirun --oversubscribe -n 2 "$CDPR" sweep -j 1
    cmp -s "$T/j1.csv" "$T/mpi2.csv" || echo "WARNING: runs.csv differs between -j 1 and 2 MPI ranks"
    awk -v w1="$W_mpi1" -v w2="$W_mpi2" -v c1="$C_mpi1" -v c2="$C_mpi2" 'BEGIN {
        printf "1 -> 2 MPI ranks: speed-up %.2f, efficiency on wall time %.0f %%, on CPU time %.0f %%\n", w1 / w2, 100 * w1 / (2 * w2), 100 * c1 / c2 }'
else
    echo "MPI: this build has none"
fi
