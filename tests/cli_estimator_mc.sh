#!/bin/bash
# cli_estimator_mc.sh CDPR SRC — docs/estimation.md's Monte Carlo of model errors is what the tool gives:
# the table between its markers is the one scripts/estimator-mc.py makes of bench/results/estimator_mc.csv,
# the figure is there, and the first draw's four runs (both estimators, open and closed loop), run again with
# this binary, give the CSV's rows to the digits it holds.
set -u
CDPR=$1
SRC=$2
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
csv="$SRC/bench/results/estimator_mc.csv"
[ -s "$csv" ] || { echo "FAIL: no $csv"; exit 1; }
[ -s "$SRC/docs/figures/estimator_mc.png" ] || fail "docs/figures/estimator_mc.png is missing"
python3 "$SRC/scripts/estimator-mc.py" --table > "$T/table.md" || fail "estimator-mc.py --table failed"
awk '/<!-- estimator-mc table: begin/ { on = 1; next } /<!-- estimator-mc table: end/ { on = 0 } on' \
    "$SRC/docs/estimation.md" | sed '1{/^$/d}' > "$T/doc.md"
diff "$T/table.md" "$T/doc.md" > "$T/diff" || { cat "$T/diff"; fail "docs/estimation.md's table is not the CSV's: run scripts/estimator-mc.py build/cdpr"; }
dur=$(awk -F, 'NR == 2 { print $4 }' "$csv")
python3 "$SRC/scripts/estimator-mc.py" "$CDPR" --draw 1 --duration "$dur" > "$T/draw1.csv" || fail "draw 1 could not be run"
grep '^1,' "$csv" | sort > "$T/want.csv"
sort "$T/draw1.csv" > "$T/got.csv"
diff "$T/want.csv" "$T/got.csv" > "$T/diff1" || { cat "$T/diff1"; fail "draw 1 no longer gives the CSV's rows: rerun scripts/estimator-mc.py build/cdpr"; }
[ $fails = 0 ] && echo "cli_estimator_mc: the table is the CSV's and draw 1 reproduces it"
exit $fails
