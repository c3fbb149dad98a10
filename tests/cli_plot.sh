#!/bin/bash
# cli_plot.sh CDPR SRC — `cdpr plot` on a short run of the paper scenario: the figures exist and are
# valid images, the gnuplot scripts read the columns by name with the right unit scale, they re-run
# with gnuplot from any directory, optional figures follow the data, and errors are reported.
# gnuplot is required: without it this test fails (CI installs gnuplot-nox).
set -u
CDPR=$1
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
die() { echo "FAIL: $*"; exit 1; }

command -v gnuplot >/dev/null || die "gnuplot is not installed: the plot tests need it (apt-get install gnuplot-nox)"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

png_ok() { # FILE MIN_BYTES: PNG signature and a plausible size
    [ -f "$1" ] || { fail "$1 missing"; return; }
    sig=$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')
    [ "$sig" = "89504e470d0a1a0a" ] || fail "$1 is not a PNG (starts with $sig)"
    size=$(wc -c <"$1")
    [ "$size" -ge "$2" ] || fail "$1 is only $size bytes"
}
svg_ok() {
    [ -f "$1" ] || { fail "$1 missing"; return; }
    grep -q "<svg" "$1" && grep -q "</svg>" "$1" || fail "$1 is not a complete SVG"
    grep -q "<path" "$1" || fail "$1 draws no path"
}

"$CDPR" run --quiet --set simulation.duration=5 -o "$T/run" >/dev/null || die "cdpr run failed"
P=$T/run/plots
mkdir -p "$P"
echo stale >"$P/ez_estimate.png" # a figure left by an older run must not survive a run without the data
echo stale >"$P/yaw_damper.png"

"$CDPR" plot "$T/run" --format both >"$T/out.txt" 2>"$T/err.txt" || { cat "$T/err.txt"; die "cdpr plot exited $?"; }
for f in position_errors orientation_errors tensions deflections; do
    png_ok "$P/$f.png" 10000
    svg_ok "$P/$f.svg"
    [ -f "$P/$f.gp" ] || fail "$P/$f.gp missing"
done
[ -s "$T/err.txt" ] && { fail "gnuplot or cdpr printed warnings:"; cat "$T/err.txt"; }

# the scripts read the CSV's columns by number (found from the header here, independently) and
# convert to the units on their axes
colnum() { head -1 "$T/run/timeseries.csv" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1; }
grep -q "column($(colnum ez))\*1000)" "$P/position_errors.gp" || fail "position_errors.gp: ez (column $(colnum ez)) not in mm"
grep -q "^#   [0-9]*: ez (column $(colnum ez)), times 1000$" "$P/position_errors.gp" || fail "position_errors.gp: ez not named"
grep -q "set ylabel 'e_z (mm)'" "$P/position_errors.gp" || fail "position_errors.gp: no mm label on e_z"
grep -q "column($(colnum eroll))\*57.29577951308232" "$P/orientation_errors.gp" || fail "orientation_errors.gp: roll not in degrees"
grep -q "set ylabel 'e_{roll} (°)'" "$P/orientation_errors.gp" || fail "orientation_errors.gp: no degree label on roll"
grep -q "set ylabel 'tension (N)'" "$P/tensions.gp" || fail "tensions.gp: no N label"
grep -q "set xlabel 'time t (s)'" "$P/tensions.gp" || fail "tensions.gp: no time label"
# one curve per cable and per tower, counted from the CSV header independently
header=$(head -1 "$T/run/timeseries.csv")
nc=$(echo "$header" | tr ',' '\n' | grep -c '^cable[0-9]*_tension$')
nt=$(echo "$header" | tr ',' '\n' | grep -c '^tower[0-9]*_deflection$')
[ "$(grep -o ': cable[0-9]*_tension (column [0-9]*)' "$P/tensions.gp" | sort -u | wc -l)" -eq "$nc" ] || fail "tensions.gp: not $nc cables"
[ "$(grep -o ': tower[0-9]*_deflection (column [0-9]*), times 1000$' "$P/deflections.gp" | sort -u | wc -l)" -eq "$nt" ] || fail "deflections.gp: not $nt towers in mm"
for c in $(echo "$header" | tr ',' '\n' | grep '^cable[0-9]*_tension$'); do # each named by its own column
    grep -q ": $c (column $(colnum "$c"))" "$P/tensions.gp" || fail "tensions.gp: $c is not column $(colnum "$c")"
done
# a short run draws every row, from the time series itself; a longer one 1 row in n (at most 3000),
# from plots/data.csv: the header and every n-th row of the time series, byte for byte
grep -q "^plot '../timeseries.csv' every 1 using" "$P/position_errors.gp" || fail "position_errors.gp does not read every row"
[ -e "$P/data.csv" ] && fail "data.csv written for a run drawn whole"
"$CDPR" run --quiet --set simulation.duration=70 --set control.enabled=false -o "$T/long" >/dev/null || die "cdpr run (70 s) failed"
"$CDPR" plot "$T/long" --quiet || fail "cdpr plot (70 s) failed"
rows=$(($(wc -l <"$T/long/timeseries.csv") - 1))
every=$(((rows + 2999) / 3000))
[ "$every" -eq 3 ] || fail "$rows rows: expected 1 row in 3 to be drawn, not 1 in $every"
awk -v e="$every" 'NR == 1 || (NR - 2) % e == 0' "$T/long/timeseries.csv" | cmp -s - "$T/long/plots/data.csv" ||
    fail "plots/data.csv is not 1 row in $every of timeseries.csv"
grep -q "^plot 'data.csv' using" "$T/long/plots/position_errors.gp" || fail "position_errors.gp does not read data.csv"
png_ok "$T/long/plots/position_errors.png" 10000
grep -q "upper1 (cable1)" "$P/tensions.gp" || fail "tensions.gp: cable names from resolved.yaml not used"

# optional figures: drawn exactly when their columns exist and are not all zero
has_data() { # COLUMN: exit 0 when the column exists and holds a non-zero value
    awk -F, -v c="$1" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i; if (!k) exit 1; next }
                       $k + 0 != 0 { found = 1; exit } END { exit !found }' "$T/run/timeseries.csv"
}
if has_data ez_est; then png_ok "$P/ez_estimate.png" 10000; else
    [ -e "$P/ez_estimate.png" ] && fail "ez_estimate.png drawn (or left stale) without estimator data"
    grep -q "not drawn: ez_estimate" "$T/out.txt" || fail "the missing ez_estimate figure is not explained"
fi
if has_data damper_angle || has_data yaw_torque || has_data damper_torque; then png_ok "$P/yaw_damper.png" 10000; else
    [ -e "$P/yaw_damper.png" ] && fail "yaw_damper.png drawn (or left stale) without damper data"
fi

# the scripts re-run by themselves, from another directory, and write the images beside themselves
rm -f "$P/position_errors.png" "$P/position_errors.svg" "$P/tensions.png"
(cd / && gnuplot "$P/position_errors.gp" && gnuplot "$P/tensions.gp") || fail "the scripts do not re-run with gnuplot"
png_ok "$P/position_errors.png" 10000
svg_ok "$P/position_errors.svg"
png_ok "$P/tensions.png" 10000
(cd "$P" && gnuplot deflections.gp) || fail "deflections.gp does not run from its own directory"

# --format svg writes SVG only
rm -f "$P"/*.png "$P"/*.svg
"$CDPR" plot "$T/run" --format svg --quiet || fail "cdpr plot --format svg"
svg_ok "$P/tensions.svg"
[ -e "$P/tensions.png" ] && fail "--format svg wrote a PNG"

# errors: a directory without a run, a bad format, gnuplot missing or failing
"$CDPR" plot "$T/nothing" 2>"$T/e1"; rc=$?
[ $rc -eq 2 ] && grep -q "timeseries.csv" "$T/e1" || fail "a directory without a run: exit $rc, $(cat "$T/e1")"
"$CDPR" plot "$T/run" --format jpeg 2>/dev/null; rc=$?
[ $rc -eq 2 ] || fail "--format jpeg: exit $rc"
CDPR_GNUPLOT=/nonexistent/gnuplot "$CDPR" plot "$T/run" 2>"$T/e2"; rc=$?
[ $rc -eq 1 ] && grep -q "gnuplot is not installed" "$T/e2" || fail "gnuplot missing: exit $rc, $(cat "$T/e2")"
CDPR_GNUPLOT=false "$CDPR" plot "$T/run" 2>"$T/e3"; rc=$?
[ $rc -eq 1 ] && grep -q "failed (exit status 1)" "$T/e3" || fail "gnuplot failing: exit $rc, $(cat "$T/e3")"

# a failed run keeps timeseries.csv.partial: drawn, and said so
mkdir -p "$T/failed" && cp "$T/run/timeseries.csv" "$T/failed/timeseries.csv.partial"
"$CDPR" plot "$T/failed" --quiet 2>"$T/e4" || fail "a partial time series: exit $?"
grep -q "partial time series of a failed run" "$T/e4" || fail "a partial time series is not reported as such"
png_ok "$T/failed/plots/position_errors.png" 10000
grep -q "'../timeseries.csv.partial'" "$T/failed/plots/position_errors.gp" || fail "the script does not read the partial file"
# a CSV that is not a cdpr time series
mkdir -p "$T/alien" && printf 'a,b\n1,2\n' >"$T/alien/timeseries.csv"
"$CDPR" plot "$T/alien" 2>/dev/null; rc=$?
[ $rc -eq 2 ] || fail "a CSV without a t column: exit $rc"

if [ $fails -ne 0 ]; then echo "cli_plot: $fails failure(s)"; exit 1; fi
echo "cli_plot: all checks passed"
