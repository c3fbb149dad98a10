#!/bin/bash
# cli_signals.sh CDPR SRC — SIGINT and SIGTERM stop `cdpr run` and `cdpr paper` within 1 s with exit
# status 130 / 143. Stopped while simulating, what was computed is written and valid: timeseries.csv
# with the header and N complete rows at consecutive sample times, summary.json saying "interrupted"
# and counting the same N rows, a resolved.yaml that checks; no .partial or .tmp file is left. Stopped
# during the set-up (before the first row), the process ends at once and leaves no result file.
# Commands are started as a terminal's foreground job would be, with SIGINT and SIGTERM at their
# default action (a non-interactive shell starts background jobs with SIGINT ignored: `fg` below);
# a job started with SIGINT ignored keeps ignoring it.
set -u
CDPR=$1
SRC=$2
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
T=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done; rm -rf "$T"' EXIT

now_ms() { echo $(($(date +%s%N) / 1000000)); }
size_of() { stat -c %s "$1" 2>/dev/null || echo 0; }

# wait_size FILE BYTES: waits (at most 120 s) until FILE holds more than BYTES bytes; 0 if it did
wait_size() {
    for _ in $(seq 1 2400); do
        [ "$(size_of "$1")" -gt "$2" ] && return 0
        sleep 0.05
    done
    return 1
}

# stop PID SIGNAL: sends the signal, waits for the process to end; sets STOP_MS and STOP_RC
stop() {
    local pid=$1 sig=$2 t0
    t0=$(now_ms)
    kill -"$sig" "$pid"
    for _ in $(seq 1 500); do
        kill -0 "$pid" 2>/dev/null || break
        sleep 0.01
    done
    STOP_MS=$(($(now_ms) - t0))
    wait "$pid"
    STOP_RC=$?
}

fg() { exec env --default-signal=INT,TERM "$@"; } # exec: $! is then the command itself

expected_rc() { [ "$1" = INT ] && echo 130 || echo 143; }

# no_leftovers DIR WHAT: no temporary or partial file under DIR
no_leftovers() {
    local left
    left=$(find "$1" -name '*.partial' -o -name '*.tmp' | head -3)
    [ -z "$left" ] || fail "$2: left behind: $left"
}

# check_results DIR WHAT RATE: the interrupted run's files are complete and consistent
check_results() {
    local d=$1 what=$2 rate=$3 csv=$1/timeseries.csv
    [ -f "$csv" ] || { fail "$what: no timeseries.csv"; return; }
    [ "$(tail -c 1 "$csv" | od -An -c | tr -d ' ')" = '\n' ] || fail "$what: timeseries.csv ends inside a line"
    local rows bad last
    rows=$(($(wc -l <"$csv") - 1))
    [ "$rows" -ge 1 ] || fail "$what: no rows were kept"
    # every line has the header's number of fields, and row k is at t = k / rate (none lost or doubled)
    bad=$(awk -F, -v r="$rate" 'NR == 1 { n = NF; next }
        NF != n { print "line " NR ": " NF " fields, header " n; exit }
        { t = (NR - 2) / r; d = $1 - t; if (d < 0) d = -d; if (d > 1e-6) { print "line " NR ": t = " $1 ", expected " t; exit } }' "$csv")
    [ -z "$bad" ] || fail "$what: timeseries.csv: $bad"
    last=$(tail -1 "$csv" | cut -d, -f1)
    awk -v t="$last" 'BEGIN { exit !(t < 2000) }' || fail "$what: the run was not stopped early (last t = $last)"
    local s=$d/summary.json
    [ -f "$s" ] || { fail "$what: no summary.json"; return; }
    grep -q '"status": "interrupted"' "$s" || fail "$what: summary.json does not say interrupted"
    grep -q '"message": "stopped by signal' "$s" || fail "$what: summary.json does not name the signal"
    grep -q "\"rows\": $rows," "$s" || fail "$what: summary.json counts $(grep -o '"rows": [0-9]*' "$s"), timeseries.csv holds $rows rows"
    [ "$(tail -1 "$s")" = "}" ] || fail "$what: summary.json is not closed"
    if command -v python3 >/dev/null; then
        python3 -m json.tool "$s" >/dev/null 2>&1 || fail "$what: summary.json is not valid JSON"
    fi
    "$CDPR" check "$d/resolved.yaml" >/dev/null 2>&1 || fail "$what: resolved.yaml does not check"
    [ -e "$d/error.txt" ] && fail "$what: error.txt written for an interruption"
    no_leftovers "$d" "$what"
}

# ---- cdpr run, stopped while simulating ----
# A coarse rest-length table (5 Hz) keeps the set-up of the 2000 s run short; 50 rows per second.
for sig in INT TERM; do
    D=$T/run_$sig
    fg "$CDPR" run "$SRC/examples/small.yaml" -o "$D" --quiet --set simulation.duration=2000 \
        --set simulation.rest_table_rate=5 >"$T/out_$sig" 2>"$T/err_$sig" &
    pid=$!
    pids+=("$pid")
    # rows are buffered: wait until some 8 kB of them have reached the file
    if ! wait_size "$D/timeseries.csv.partial" 8192; then
        fail "run $sig: the simulation did not start writing rows"
        kill -KILL "$pid" 2>/dev/null
        continue
    fi
    stop "$pid" "$sig"
    [ "$STOP_RC" -eq "$(expected_rc $sig)" ] || fail "run SIG$sig: exit status $STOP_RC, expected $(expected_rc $sig)"
    [ "$STOP_MS" -le 1000 ] || fail "run SIG$sig: took $STOP_MS ms to stop"
    grep -q "^interrupted; partial results: $D/timeseries.csv" "$T/out_$sig" || fail "run SIG$sig: does not say it was interrupted"
    check_results "$D" "run SIG$sig" 50
done

# ---- cdpr run, stopped during the set-up (a fine 200 Hz table of a 2000 s trajectory: seconds) ----
# The set-up comes before the output directory is prepared (a scenario that fails there leaves no trace), so
# a run stopped during it has written nothing at all.
for sig in INT TERM; do
    D=$T/setup_$sig
    fg "$CDPR" run "$SRC/examples/small.yaml" -o "$D" --quiet --set simulation.duration=2000 \
        --set trajectory.hold_end=2000 --set simulation.rest_table_rate=200 >/dev/null 2>&1 &
    pid=$!
    pids+=("$pid")
    sleep 0.3
    if [ -e "$D" ] || ! kill -0 "$pid" 2>/dev/null; then
        fail "setup SIG$sig: the set-up was over before the signal (the test does not test it)"
    fi
    stop "$pid" "$sig"
    [ "$STOP_RC" -eq "$(expected_rc $sig)" ] || fail "setup SIG$sig: exit status $STOP_RC, expected $(expected_rc $sig)"
    [ "$STOP_MS" -le 1000 ] || fail "setup SIG$sig: took $STOP_MS ms to stop"
    [ -e "$D" ] && fail "setup SIG$sig: the output directory exists although the run never started"
done

# ---- cdpr paper, stopped inside its first run ----
for sig in INT TERM; do
    P=$T/paper_$sig
    fg "$CDPR" paper --only open_loop -o "$P" --quiet --set simulation.duration=2000 \
        --set simulation.rest_table_rate=5 >/dev/null 2>"$T/perr_$sig" &
    pid=$!
    pids+=("$pid")
    R=$P/runs/open_loop
    if ! wait_size "$R/timeseries.csv.partial" 8192; then
        fail "paper SIG$sig: the run did not start writing rows"
        kill -KILL "$pid" 2>/dev/null
        continue
    fi
    stop "$pid" "$sig"
    [ "$STOP_RC" -eq "$(expected_rc $sig)" ] || fail "paper SIG$sig: exit status $STOP_RC, expected $(expected_rc $sig)"
    [ "$STOP_MS" -le 1000 ] || fail "paper SIG$sig: took $STOP_MS ms to stop"
    grep -q "INTERRUPTED" "$P/results.md" 2>/dev/null || fail "paper SIG$sig: results.md missing or not marked INTERRUPTED"
    grep -q "^| open_loop |.*interrupted" "$P/results.md" 2>/dev/null || fail "paper SIG$sig: results.md does not mark open_loop interrupted"
    check_results "$R" "paper SIG$sig" 100
    no_leftovers "$P" "paper SIG$sig"
done

# ---- a background job started with SIGINT ignored (as `cmd &` in a script) keeps ignoring it ----
D=$T/ignored
env --ignore-signal=INT "$CDPR" run "$SRC/examples/small.yaml" -o "$D" --quiet --set simulation.duration=2000 \
    --set simulation.rest_table_rate=5 >/dev/null 2>&1 &
pid=$!
pids+=("$pid")
if wait_size "$D/timeseries.csv.partial" 8192; then
    kill -INT "$pid"
    sleep 0.5
    kill -0 "$pid" 2>/dev/null || fail "ignored SIGINT: the run stopped although SIGINT was ignored when it started"
    stop "$pid" TERM # SIGTERM still stops it, the usual way
    [ "$STOP_RC" -eq 143 ] || fail "ignored SIGINT, then SIGTERM: exit status $STOP_RC, expected 143"
    check_results "$D" "ignored SIGINT, then SIGTERM" 50
else
    fail "ignored SIGINT: the simulation did not start writing rows"
fi

if [ $fails -ne 0 ]; then echo "cli_signals: $fails failure(s)"; exit 1; fi
echo "cli_signals: all checks passed"
