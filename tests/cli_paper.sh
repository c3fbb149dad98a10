#!/bin/bash
# cli_paper.sh CDPR SRC — `cdpr paper --only open_loop` on a shortened run: the run's files and
# figures exist and are valid, results.md quotes the run's own summary.json (values compared in the
# units of the table), a bad --only is refused, and an interrupted `cdpr paper` says so and exits 143.
# gnuplot is required (CI installs gnuplot-nox).
set -u
CDPR=$1
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
die() { echo "FAIL: $*"; exit 1; }

command -v gnuplot >/dev/null || die "gnuplot is not installed: the paper figures need it (apt-get install gnuplot-nox)"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

png_ok() {
    [ -f "$1" ] || { fail "$1 missing"; return; }
    sig=$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')
    [ "$sig" = "89504e470d0a1a0a" ] || fail "$1 is not a PNG"
    [ "$(wc -c <"$1")" -ge "$2" ] || fail "$1 is only $(wc -c <"$1") bytes"
}

D=$T/paper
"$CDPR" paper --only open_loop --set simulation.duration=20 -o "$D" --quiet >"$T/out.txt" 2>"$T/err.txt"
rc=$?
[ $rc -eq 0 ] || { cat "$T/err.txt"; [ -f "$D/results.md" ] && grep "open_loop" "$D/results.md" | tail -2; die "cdpr paper exited $rc"; }
grep -q "$D/results.md" "$T/out.txt" || fail "does not print where results.md is"

R=$D/runs/open_loop
for f in timeseries.csv summary.json resolved.yaml plots/position_errors.png plots/tensions.png; do
    [ -s "$R/$f" ] || fail "$R/$f missing"
done
for f in fig01 fig02 fig03 fig04 fig05; do # the model figures, and those drawn from open_loop
    png_ok "$D/$f.png" 15000
    grep -q "</svg>" "$D/$f.svg" 2>/dev/null || fail "$D/$f.svg missing or incomplete"
    [ -s "$D/$f.gp" ] || fail "$D/$f.gp missing"
done
for f in fig06 fig07 fig08 fig09 fig10 fig11; do # their runs were not made
    [ -e "$D/$f.png" ] && fail "$f.png drawn without its runs"
done
[ "$(tail -1 "$R/timeseries.csv" | cut -d, -f1)" = "20" ] || fail "the --set duration did not reach the run"

# results.md: the open_loop row quotes summary.json (m -> mm, rad -> deg), 4 significant digits
json() { # NAME FIELD: a statistic of summary.json
    sed -n "s/.*\"$1\": {\"rms\": \([^,]*\), \"max_abs\": \([^}]*\)}.*/\1 \2/p" "$R/summary.json" |
        awk -v f="$2" '{ print (f == "rms" ? $1 : $2) }'
}
row() { # TABLE COLUMN [RUN]: a cell of a run's row in the n-th table of results.md (columns from 1 = run)
    awk -F'|' -v t="$1" -v c="$2" -v r=" ${3:-open_loop} " '/^\| run \|/ { n++ } n == t && $2 == r { gsub(/ /, "", $(c + 1)); print $(c + 1); exit }' "$D/results.md"
}
close() { # A B: |A - B| <= 1e-3 |B| (4 significant digits printed)
    awk -v a="$1" -v b="$2" 'BEGIN { d = a - b; if (d < 0) d = -d; m = b < 0 ? -b : b; exit !(a != "" && d <= 1e-3 * m + 1e-12) }'
}
for spec in "ex 2 1000 rms 1" "ez 4 1000 rms 1" "epitch 6 57.29577951308232 rms 1" "ez 4 1000 max 2" "eyaw 7 57.29577951308232 max 2"; do
    set -- $spec
    want=$(awk -v v="$(json "$1" "$4")" -v s="$3" 'BEGIN { printf "%.10g", v * s }')
    got=$(row "$5" "$2")
    close "$got" "$want" || fail "results.md $4 $1 of open_loop is '$got', summary.json gives $want"
done
grep -q "^| open_loop |.*| complete |$" "$D/results.md" || fail "results.md: open_loop not marked complete"
[ -z "$(row 1 1 compensated)" ] || fail "the error table lists a run that was not selected"
grep -q "fig04.png.*drawn without compensated" "$D/results.md" || fail "results.md does not say fig04 lacks a run"

# a second run into the same directory is allowed (it is a cdpr output) and removes figures it does not redraw
echo stale >"$D/fig11.png"
"$CDPR" paper --only open_loop --set simulation.duration=2 -o "$D" --quiet >/dev/null 2>&1 || fail "re-running into the same directory"
[ -e "$D/fig11.png" ] && fail "a stale fig11.png survived"

# on one thread or on two (runs and gnuplot jobs at once), the same bytes: results.md, the time
# series, the rows the figures draw, the scripts; only timing.md tells them apart
for j in 1 2; do
    "$CDPR" paper -j $j --only open_loop,compensated,wind_unfiltered --set simulation.duration=30 -o "$T/j$j" --quiet \
        >/dev/null 2>"$T/j$j.err" || { cat "$T/j$j.err"; fail "cdpr paper -j $j exited $?"; }
    grep -q "^$j thread(s) (-j) on " "$T/j$j/timing.md" || fail "timing.md of -j $j does not say so"
    grep -qi "wall\|real-time" "$T/j$j/results.md" && fail "results.md of -j $j holds timings"
done
n=0
for f in $(cd "$T/j1" && find . -name '*.csv' -o -name '*.gp' -o -name '*.dat' -o -name results.md -o -name resolved.yaml); do
    cmp -s "$T/j1/$f" "$T/j2/$f" || fail "$f differs between -j 1 and -j 2"
    n=$((n + 1))
done
[ $n -ge 30 ] || fail "only $n files compared between -j 1 and -j 2"
[ "$(find "$T/j2" -name '*.png' | wc -l)" -eq "$(find "$T/j1" -name '*.png' | wc -l)" ] || fail "-j 1 and -j 2 drew different figures"
"$CDPR" paper -j 0 -o "$T/j0" 2>/dev/null && fail "-j 0 accepted"

# bad input
"$CDPR" paper --only nosuchrun -o "$T/bad" 2>"$T/e1"; rc=$?
[ $rc -eq 2 ] && grep -q "nosuchrun" "$T/e1" || fail "--only nosuchrun: exit $rc"
"$CDPR" paper --set simulation.durationx=1 -o "$T/bad2" 2>"$T/e2"; rc=$?
[ $rc -eq 2 ] || fail "a bad --set: exit $rc"

# interrupted inside a run: results.md marked, exit 143
Q=$T/int
"$CDPR" paper --only open_loop -o "$Q" --quiet >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 400); do [ -e "$Q/runs/open_loop/timeseries.csv.partial" ] && break; sleep 0.05; done
kill -TERM $pid
wait $pid; rc=$?
[ $rc -eq 143 ] || fail "interrupted: exit $rc, not 143"
grep -q "INTERRUPTED" "$Q/results.md" 2>/dev/null || fail "interrupted: results.md missing or not marked"

if [ $fails -ne 0 ]; then echo "cli_paper: $fails failure(s)"; exit 1; fi
echo "cli_paper: all checks passed"
