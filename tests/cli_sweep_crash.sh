#!/bin/bash
# cli_sweep_crash.sh CDPR SRC — a study whose process dies (kill -9) loses only the runs in flight: their
# attempt markers name them (rank, host, pid), the next start says so and runs them again; a run in flight
# at two deaths is run alone, and a run that dies alone is recorded as crashed, never retried forever, while
# the study completes. Under MPI (when the build has it): killing rank 1 ends the job, the marker names
# rank 1 and its pid, and resuming (here without MPI) completes the study with the same table as -j 1.
set -u
CDPR=$1
SRC=$2
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
T=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done; rm -rf "$T"' EXIT
cd "$SRC" || exit 1

# wait_for FILE PATTERN: until FILE exists and holds PATTERN (60 s at most)
wait_for() {
    for _ in $(seq 600); do
        grep -q "$2" "$1" 2>/dev/null && return 0
        sleep 0.1
    done
    return 1
}

# run 1 is long (265 s closed loop, seconds of CPU), runs 0 and 2 short: kill -9 while run 1 is in flight
cat >"$T/study.yaml" <<'EOF'
set: {wind.enabled: false}
vary:
  simulation.duration: [2, 265, 2]
EOF
M=$T/s/runs/00001.start
for attempt in 1 2 3; do
    "$CDPR" sweep "$T/study.yaml" -o "$T/s" -j 1 --quiet >/dev/null 2>"$T/err$attempt" &
    pid=$!
    pids+=($pid)
    want="attempts $attempt alone $((attempt >= 3 ? 1 : 0)) rank 0 pid $pid "
    wait_for "$M" "$want" || fail "attempt $attempt: marker $(cat "$M" 2>/dev/null), expected '$want'"
    kill -KILL $pid
    wait $pid 2>/dev/null
    [ -f "$T/s/runs/00000.json" ] || fail "attempt $attempt: run 0 not recorded before run 1 started"
    [ -e "$T/s/runs/00001.json" ] && fail "attempt $attempt: run 1 has a record"
    [ -e "$T/s/runs.csv" ] && fail "attempt $attempt: a killed study left runs.csv"
done
grep -q "run 1 was in flight when the study stopped (rank 0 on .*, pid [0-9]*, attempt 1): running it again$" "$T/err2" ||
    fail "second start does not name the run in flight: $(cat "$T/err2")"
grep -q "attempt 2): running it again, alone" "$T/err3" || fail "third start does not run it alone: $(cat "$T/err3")"
"$CDPR" sweep "$T/study.yaml" -o "$T/s" -j 2 --quiet >/dev/null 2>"$T/err4" || fail "fourth start: exit $?: $(cat "$T/err4")"
grep -q "run 1 crashed its process again, alone: recorded as crashed" "$T/err4" || fail "fourth start: $(cat "$T/err4")"
python3 - "$T/s/runs.csv" <<'EOF' || fail "crashed run not in the table: $(cat "$T/s/runs.csv")"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["status"] for r in rows] == ["complete", "crashed", "complete"], [r["status"] for r in rows]
assert "the process died during this run (3 attempts, the last alone, on rank 0" in rows[1]["message"], rows[1]["message"]
assert rows[1]["ez_rms"] == "" and rows[2]["ez_rms"] != ""
EOF
ls "$T/s/runs" | grep -q '\.start$' && fail "markers left after the study completed: $(ls "$T/s/runs")"

# MPI: kill rank 1 while it runs; mpirun ends the job; the marker names rank 1 and its pid
if command -v mpirun >/dev/null; then
    export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
    cat >"$T/mpi.yaml" <<'EOF'
set: {wind.enabled: false, simulation.duration: 60}
vary:
  trajectory.max_speed: [0.1, 0.11, 0.12, 0.13, 0.14, 0.15]
EOF
    mpirun -n 2 "$CDPR" sweep "$T/mpi.yaml" -o "$T/m" -j 1 --quiet >/dev/null 2>"$T/merr" &
    mp=$!
    pids+=($mp)
    found=
    for _ in $(seq 600); do
        found=$(grep -l "rank 1 " "$T"/m/runs/*.start 2>/dev/null | head -1)
        [ -n "$found" ] && break
        sleep 0.1
    done
    if [ -z "$found" ]; then
        if grep -q "built without MPI" "$T/merr"; then
            echo "cli_sweep_crash: this build has no MPI: the MPI part is skipped"
            kill -KILL $mp 2>/dev/null
        else
            fail "MPI: no run dispatched to rank 1: $(head -5 "$T/merr")"
        fi
    else
        victim=$(sed 's/.* pid \([0-9]*\) .*/\1/' "$found")
        kill -KILL "$victim"
        for _ in $(seq 300); do kill -0 $mp 2>/dev/null || break; sleep 0.1; done
        kill -KILL $mp 2>/dev/null
        wait $mp 2>/dev/null
        [ -e "$T/m/runs.csv" ] && fail "MPI: a job that lost a rank left runs.csv"
        run=$(basename "$found" .start)
        [ -e "$T/m/runs/$run.json" ] && fail "MPI: the run of the killed rank has a record"
        "$CDPR" sweep "$T/mpi.yaml" -o "$T/m" -j 2 --quiet >/dev/null 2>"$T/merr2" || fail "MPI resume: $(cat "$T/merr2")"
        grep -q "run $((10#$run)) was in flight when the study stopped (rank 1 on .*, pid $victim, attempt 1)" "$T/merr2" ||
            fail "MPI resume does not name the lost run: $(cat "$T/merr2")"
        "$CDPR" sweep "$T/mpi.yaml" -o "$T/m1" -j 1 --quiet >/dev/null 2>&1
        cmp -s "$T/m/runs.csv" "$T/m1/runs.csv" || fail "MPI: the resumed table differs from -j 1"
    fi
fi

[ $fails -eq 0 ] && echo "cli_sweep_crash: all passed"
exit $((fails > 0))
