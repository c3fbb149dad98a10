#!/bin/bash
# cli_outdir.sh CDPR SRC — the output directory of `cdpr run -o DIR`: created when missing (with its
# parents); a non-empty directory that is not a previous cdpr output is refused (exit 2, a clear
# message, nothing written) unless --force; a previous output is reused, its old results removed so
# that none passes for the new run's; files cdpr did not write are never deleted, with or without
# --force; a rejected scenario leaves the directory as it was.
set -u
CDPR=$1
SRC=$2
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

S=$SRC/examples/small.yaml
QUICK=(--quiet --set simulation.duration=1)
# run DIR ARGS...: sets RC, output in $T/out and $T/err
run() {
    local dir=$1
    shift
    "$CDPR" run "$S" -o "$dir" "${QUICK[@]}" "$@" >"$T/out" 2>"$T/err"
    RC=$?
}
results_ok() { # DIR WHAT: a complete run's files (header + 51 rows at 50 Hz over 1 s)
    [ "$(wc -l <"$1/timeseries.csv" 2>/dev/null)" = 52 ] || fail "$2: timeseries.csv missing or not 52 lines"
    grep -q '"status": "complete' "$1/summary.json" 2>/dev/null || fail "$2: summary.json missing or not complete"
    [ -s "$1/resolved.yaml" ] || fail "$2: resolved.yaml missing"
    [ -f "$1/.cdpr-output" ] || fail "$2: the .cdpr-output marker is missing"
}
user_file() { printf 'my notes %s\n' "$2" >"$1"; }
user_file_ok() { [ "$(cat "$1" 2>/dev/null)" = "my notes $2" ] || fail "$3: the user's file $1 was deleted or changed"; }

# 1. a missing directory is created, with its parents
run "$T/new/a/b"
[ $RC -eq 0 ] || fail "a new nested directory: exit $RC: $(head -2 "$T/err")"
results_ok "$T/new/a/b" "new directory"

# 2. an empty directory is taken as it is
mkdir "$T/empty"
run "$T/empty"
[ $RC -eq 0 ] || fail "an empty directory: exit $RC"
results_ok "$T/empty" "empty directory"

# 3. a non-empty directory that is not a cdpr output is refused, and left untouched
F=$T/foreign
mkdir -p "$F/sub"
user_file "$F/notes.txt" 1
user_file "$F/sub/data.csv" 2
run "$F"
[ $RC -eq 2 ] || fail "a foreign non-empty directory: exit $RC, expected 2"
grep -qF "$F: the directory is not empty and holds no previous cdpr output; choose another with -o, or pass --force" "$T/err" ||
    fail "a foreign non-empty directory: unclear message: $(head -2 "$T/err")"
[ "$(ls -A "$F" | sort | tr '\n' ' ')" = "notes.txt sub " ] || fail "the refused directory was changed: $(ls -A "$F" | tr '\n' ' ')"
# a hidden file alone makes a directory non-empty too
mkdir "$T/hidden"
user_file "$T/hidden/.keep" 3
run "$T/hidden"
[ $RC -eq 2 ] || fail "a directory holding only a hidden file: exit $RC, expected 2"
user_file_ok "$T/hidden/.keep" 3 "refused hidden"

# 4. --force writes there and deletes nothing it did not write (not even a file named like its own
#    error.txt, which a successful run does not write)
user_file "$F/error.txt" 4
run "$F" --force
[ $RC -eq 0 ] || fail "--force: exit $RC: $(head -2 "$T/err")"
results_ok "$F" "--force"
user_file_ok "$F/notes.txt" 1 "--force"
user_file_ok "$F/sub/data.csv" 2 "--force"
user_file_ok "$F/error.txt" 4 "--force"

# 5. a previous output is reused without --force; the user's files in it stay
P=$T/prev
run "$P"
[ $RC -eq 0 ] || fail "first run into $P: exit $RC"
user_file "$P/notes.txt" 5
mkdir "$P/plots-by-hand"
user_file "$P/plots-by-hand/fig.txt" 6
run "$P" --set simulation.duration=2
[ $RC -eq 0 ] || fail "reusing a previous output: exit $RC: $(head -2 "$T/err")"
[ "$(wc -l <"$P/timeseries.csv")" = 102 ] || fail "reusing a previous output: timeseries.csv is not the new 2 s run"
user_file_ok "$P/notes.txt" 5 "reuse"
user_file_ok "$P/plots-by-hand/fig.txt" 6 "reuse"

# 6. a failed run in a previous output leaves no old result that could pass for its own
# (the paper's robot with an unstable vertical loop: gain 1000, nothing limiting it; the integrator stops at 0.8 s)
"$CDPR" run "$SRC/examples/paper.yaml" -o "$P" --quiet --set 'control.vertical_pid={kp: 1000, out_min: 0, out_max: 0, rate_max: 0}' \
    --set 'control.winch={tau: 0, speed_max: 0}' --set simulation.duration=3 --set wind.duration=1 >"$T/out" 2>"$T/err"
RC=$?
[ $RC -eq 1 ] || fail "the numerically failing run: exit $RC, expected 1"
for f in timeseries.csv summary.json resolved.yaml; do
    [ -e "$P/$f" ] && fail "after a failed run, the previous run's $f is still there"
done
[ -s "$P/error.txt" ] || fail "the failed run wrote no error.txt"
user_file_ok "$P/notes.txt" 5 "failed run"
# ... and the next good run clears the failure's files
run "$P"
[ $RC -eq 0 ] || fail "a good run after a failed one: exit $RC"
results_ok "$P" "good run after a failed one"
[ -e "$P/error.txt" ] && fail "error.txt of the failed run survived a good run"
[ -e "$P/timeseries.csv.partial" ] && fail "timeseries.csv.partial of the failed run survived a good run"
user_file_ok "$P/notes.txt" 5 "good run after a failed one"

# 7. a rejected scenario does not touch the directory
before=$(cd "$P" && ls -A | sort | tr '\n' ' ')
sum_before=$(sha256sum "$P/timeseries.csv" | cut -d' ' -f1)
run "$P" --set robot.platform.mass=-1
[ $RC -eq 2 ] || fail "a rejected scenario: exit $RC, expected 2"
[ "$(cd "$P" && ls -A | sort | tr '\n' ' ')" = "$before" ] || fail "a rejected scenario changed the directory"
[ "$(sha256sum "$P/timeseries.csv" | cut -d' ' -f1)" = "$sum_before" ] || fail "a rejected scenario changed the previous results"

# 8. paths that cannot be a directory
user_file "$T/plain" 7
run "$T/plain"
[ $RC -eq 2 ] || fail "-o a regular file: exit $RC, expected 2"
grep -qF "$T/plain: exists and is not a directory" "$T/err" || fail "-o a regular file: unclear message: $(head -1 "$T/err")"
user_file_ok "$T/plain" 7 "-o a regular file"
run "$T/plain/sub"
[ $RC -eq 2 ] || fail "-o below a regular file: exit $RC, expected 2"
grep -qF "$T/plain/sub: cannot create the directory: Not a directory" "$T/err" || fail "-o below a regular file: unclear message: $(head -1 "$T/err")"

if [ $fails -ne 0 ]; then echo "cli_outdir: $fails failure(s)"; exit 1; fi
echo "cli_outdir: all checks passed"
