#!/bin/bash
# cli_plot_many.sh CDPR SRC — figures for robots of any size: 10 towers with 40 cables (beyond the
# 32 cables of the closed loop) and 8 towers with 32 cables (every paper figure, closed loop).
#  - `cdpr plot` draws every standard figure; no gnuplot `using` has more than 14 columns; the bands
#    hold exactly the cables of their role (from the scenario file) and name the cables and towers
#    that reach the extremes (found in the CSV by awk);
#  - `cdpr paper --no-run-plots` draws every figure that has data and writes no per-run plots;
#  - a figure that fails (an injected gnuplot failure) does not stop the others, and both the exit
#    status and the message say which failed;
#  - a start-up transient is split off and the settled part is drawn at its own scale; the panels of
#    a row of fig06 share one y range that holds every drawn value.
# gnuplot is required.
set -u
CDPR=$1
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
die() { echo "FAIL: $*"; exit 1; }
command -v gnuplot >/dev/null || die "gnuplot is not installed (apt-get install gnuplot-nox)"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

png_ok() {
    [ -f "$1" ] || { fail "$1 missing"; return; }
    [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "$1 is not a PNG"
    [ "$(wc -c <"$1")" -ge 10000 ] || fail "$1 is only $(wc -c <"$1") bytes"
}

# A robot of N towers on a 12 m circle, four cables per tower (two upper from the top to the
# platform's bottom rim, two lower at 4.25 m to its top rim), the paper's platform.
many_robot() {
    awk -v n="$1" 'BEGIN {
      pi = atan2(0, -1)
      print "robot:\n  towers:"
      for (i = 0; i < n; i++) { a = 2 * pi * i / n
        printf "    - {base: [%.6f, %.6f, 0], height: 15, E: 200e9, outer_diameter: 0.6, wall: 0.012}\n", 12 * cos(a), 12 * sin(a) }
      print "  platform: {mass: 350, shape: {type: cylinder, radius: 0.4, height: 0.5}}"
      print "  cable_defaults: {diameter: 0.012, force_max: 20000}"
      print "  cables:"
      for (i = 0; i < n; i++) for (k = 0; k < 4; k++) {
        a = 2 * pi * i / n + (k % 2 ? 1 : -1) * pi / (4 * n); up = k < 2
        printf "    - {name: %s%d%s, role: %s, tower: %d, height: %s, distal: [%.9f, %.9f, %s]}\n", up ? "up" : "lo", i + 1,
               k % 2 ? "b" : "a", up ? "upper" : "lower", i + 1, up ? "15" : "4.25", 0.4 * cos(a), 0.4 * sin(a), up ? "-0.25" : "0.25" }
      print "trajectory: {kind: lemniscate, center: [0, 0, 4], radius_x: 2, radius_y: 2, max_speed: 0.15, max_accel: 0.05, hold_start: 0.5}"
      print "simulation: {duration: 3, pretension: {upper: 800, lower: 400}}"
      print "output: {rate: 100}"
    }'
}
many_robot 10 >"$T/m40.yaml"
many_robot 8 >"$T/m32.yaml"
[ "$(grep -c 'role: upper' "$T/m40.yaml")" -eq 20 ] && [ "$(grep -c 'role: lower' "$T/m40.yaml")" -eq 20 ] ||
    die "the generated robot does not have 20 + 20 cables"

# Most top-level specs of any `using` in a gnuplot script (colons outside brackets and parentheses).
max_using() {
    awk '{ line = $0
           while ((i = index(line, " using ")) > 0) {
             s = substr(line, i + 7); depth = 0; n = 1
             for (k = 1; k <= length(s); k++) { ch = substr(s, k, 1)
               if (ch == "(" || ch == "[") depth++; else if (ch == ")" || ch == "]") depth--
               else if (depth == 0 && ch == ":") n++
               else if (depth == 0 && ch == " ") break }
             if (n > m) m = n; line = substr(s, k) } }
         END { print m + 0 }' "$@"
}
# The cables of a role in the scenario, as CSV column names in file order.
role_columns() { grep -o 'role: [a-z]*' "$1" | awk -v r="$2" '$2 == r { printf "cable%d_tension\n", NR }'; }
# Columns of a band array b<k> of a script (column numbers), by their names in the CSV's header, one a line.
band_columns() { # SCRIPT b<k> CSV
    sed -n "s/^array $2\[[0-9]*\] = \[\(.*\)\]$/\1/p" "$1" | tr -d ' ' | tr ',' '\n' |
        while read -r i; do head -1 "$3" | cut -d, -f"$i"; done
}
# Which of the given columns reaches the highest (max) or lowest (min) value in the CSV.
extreme_column() { # CSV max|min COLUMN...
    local csv=$1 which=$2; shift 2
    awk -F, -v w="$which" -v cols="$*" 'NR == 1 { n = split(cols, want, " "); for (i = 1; i <= NF; i++) for (j = 1; j <= n; j++) if ($i == want[j]) idx[j] = i; next }
        { for (j = 1; j <= n; j++) { v = $(idx[j]) + 0; if (!(j in best) || (w == "max" ? v > best[j] : v < best[j])) best[j] = v } }
        END { for (j = 1; j <= n; j++) if (!found || (w == "max" ? best[j] > b : best[j] < b)) { b = best[j]; arg = want[j]; found = 1 }; print arg }' "$csv"
}

# ---- cdpr plot on 40 cables and 10 towers ----
R=$T/run40
"$CDPR" run "$T/m40.yaml" --set control.enabled=false -o "$R" --quiet >/dev/null 2>"$T/run.err" || { cat "$T/run.err"; die "cdpr run on 40 cables"; }
"$CDPR" plot "$R" >"$T/plot.out" 2>"$T/plot.err" || { cat "$T/plot.err"; fail "cdpr plot on 40 cables exited $?"; }
for f in position_errors orientation_errors tensions deflections yaw_damper; do png_ok "$R/plots/$f.png"; done
[ -s "$T/plot.err" ] && { fail "cdpr plot wrote on stderr:"; cat "$T/plot.err"; }
m=$(max_using "$R"/plots/*.gp)
[ "$m" -le 14 ] || fail "a script of the 40-cable run has a using of $m columns (gnuplot takes 14)"
for role in upper lower; do
    want=$(role_columns "$T/m40.yaml" $role | sort)
    got=""
    for b in 1 2; do
        cols=$(band_columns "$R/plots/tensions.gp" b$b "$R/timeseries.csv" | sort)
        [ "$cols" = "$want" ] && got=b$b
    done
    [ -n "$got" ] || fail "tensions.gp: no band holds exactly the 20 $role cables"
    hi=$(extreme_column "$R/timeseries.csv" max $want)
    lo=$(extreme_column "$R/timeseries.csv" min $want)
    grep -q "title 'max [a-z0-9]* (${hi%_tension})'" "$R/plots/tensions.gp" || fail "tensions.gp: the $role maximum is not $hi"
    grep -q "title 'min [a-z0-9]* (${lo%_tension})'" "$R/plots/tensions.gp" || fail "tensions.gp: the $role minimum is not $lo"
done
towers=$(seq 1 10 | sed 's/.*/tower&_deflection/' | sort)
[ "$(band_columns "$R/plots/deflections.gp" b1 "$R/timeseries.csv" | sort)" = "$towers" ] || fail "deflections.gp: the band is not the 10 towers"
hi=$(extreme_column "$R/timeseries.csv" max $towers)
grep -q "title 'max ${hi%_deflection}'" "$R/plots/deflections.gp" || fail "deflections.gp: the highest is not ${hi%_deflection}"
# the scripts re-run by themselves
rm -f "$R/plots/tensions.png"
(cd / && gnuplot "$R/plots/tensions.gp") || fail "tensions.gp does not re-run"
png_ok "$R/plots/tensions.png"

# one failure does not stop the others; the exit status and the message say which
cat >"$T/gp" <<'EOF'
#!/bin/sh
case "$1" in *tensions.gp|*fig04.gp) echo "injected failure" >&2; exit 3 ;; esac
# a gnuplot drawing several scripts (cdpr paper): fails when one of them is to fail
case "$1" in *.group.gp) grep -q "/tensions.gp'\|/fig04.gp'" "$1" && { echo "injected failure" >&2; exit 3; } ;; esac
exec gnuplot "$@"
EOF
chmod +x "$T/gp"
rm -f "$R"/plots/*.png
CDPR_GNUPLOT=$T/gp "$CDPR" plot "$R" --quiet 2>"$T/fail.err"; rc=$?
[ $rc -eq 1 ] || fail "a failed figure: exit $rc, not 1"
grep -q "failed: tensions" "$T/fail.err" && grep -q "1 of 5 figures failed (tensions)" "$T/fail.err" ||
    { fail "the failed figure is not named:"; cat "$T/fail.err"; }
for f in position_errors orientation_errors deflections yaw_damper; do png_ok "$R/plots/$f.png"; done

# ---- cdpr paper on 40 cables: every figure with data, no per-run plots ----
P=$T/paper40
"$CDPR" paper "$T/m40.yaml" --set control.enabled=false --no-run-plots -o "$P" --quiet >/dev/null 2>"$T/p40.err"; rc=$?
# no estimator runs beyond 32 cables, so fig03 (the estimate) has no data: said, and exit 1
[ $rc -eq 1 ] || fail "paper on 40 cables: exit $rc, not 1 (fig03 has no estimate)"
grep -q "fig03 not drawn: its runs have no estimate" "$T/p40.err" || { fail "fig03's absence is not explained:"; cat "$T/p40.err"; }
for f in fig01 fig02 fig04 fig05 fig06 fig07 fig08 fig09 fig10 fig11; do png_ok "$P/$f.png"; done
ls -d "$P"/runs/*/plots >/dev/null 2>&1 && fail "--no-run-plots wrote per-run plots"
grep -q "20 lower cables" "$P/fig02.gp" || fail "fig02.gp does not draw the 20 lower cables"
grep -q "^array b1\[20\]" "$P/fig11.gp" || fail "fig11.gp: no band of 20 cables"
m=$(max_using "$P"/*.gp)
[ "$m" -le 14 ] || fail "a paper script has a using of $m columns"

# ---- cdpr paper on 32 cables and 8 towers: the closed loop, every figure ----
P=$T/paper32
"$CDPR" paper "$T/m32.yaml" --no-run-plots -o "$P" --quiet >/dev/null 2>"$T/p32.err" || { cat "$T/p32.err"; fail "paper on 32 cables exited $?"; }
for f in fig01 fig02 fig03 fig04 fig05 fig06 fig07 fig08 fig09 fig10 fig11; do png_ok "$P/$f.png"; done
grep -q "^| \[fig11.png\].* | drawn |$" "$P/results.md" || fail "results.md: fig11 not drawn"
# fig06: the three panels of each row share one y range, and it holds every drawn value of the row
mapfile -t yr < <(sed -n 's/^  set yrange \[\(.*\):\(.*\)\]$/\1 \2/p' "$P/fig06.gp")
[ "${#yr[@]}" -eq 9 ] || fail "fig06.gp: ${#yr[@]} y ranges, not 9"
for row in 0 1 2; do
    a=${yr[$((3 * row))]}
    [ "${yr[$((3 * row + 1))]}" = "$a" ] && [ "${yr[$((3 * row + 2))]}" = "$a" ] || fail "fig06 row $((row + 1)): y ranges differ"
    col=$(echo ex ey ez | cut -d' ' -f$((row + 1)))
    every=$(sed -n 's/.* every \([0-9]*\) using.*/\1/p' "$P/fig06.gp" | head -1)
    for run in wind_open_loop wind_unfiltered wind_filtered; do
        awk -F, -v c="$col" -v e="$every" -v lo="${a% *}" -v hi="${a#* }" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i; next }
            (NR - 2) % e == 0 { v = 1000 * $k; if (v < lo || v > hi) { bad = 1; exit } } END { exit bad }' \
            "$P/runs/$run/timeseries.csv" || fail "fig06: a drawn $col of $run is outside the row's y range [$a]"
    done
done

# ---- paper: one failed figure among the others ----
CDPR_GNUPLOT=$T/gp "$CDPR" paper "$T/m32.yaml" --only open_loop --no-run-plots -o "$T/pf" --quiet >/dev/null 2>"$T/pf.err"; rc=$?
[ $rc -eq 1 ] || fail "paper with a failing figure: exit $rc, not 1"
grep -q "fig04 failed" "$T/pf.err" && grep -q "1 figure(s) failed: fig04" "$T/pf.err" || { fail "fig04's failure not named:"; cat "$T/pf.err"; }
grep -q "^| \[fig04.png\].* | failed: " "$T/pf/results.md" || fail "results.md does not mark fig04 failed"
for f in fig01 fig02 fig03 fig05; do png_ok "$T/pf/$f.png"; done

# ---- a start-up transient is drawn apart from the settled part (the paper robot, compensated) ----
S=$T/settle
"$CDPR" run --set simulation.duration=60 --set wind.enabled=false -o "$S" --quiet >/dev/null 2>&1 || fail "cdpr run (transient)"
"$CDPR" plot "$S" --quiet 2>/dev/null || fail "cdpr plot (transient)"
ts=$(sed -n "s/^  set title 'the first \([0-9.]*\) s'.*/\1/p" "$S/plots/position_errors.gp" | head -1)
case "$ts" in 1 | 2 | 5 | 10 | 20) ;; *) fail "position_errors.gp: no split of the transient at a 1-2-5 time (got '$ts')" ;; esac
if [ -n "$ts" ]; then
    grep -q "set xrange \[0:$ts\]" "$S/plots/position_errors.gp" && grep -q "set xrange \[$ts:\*\]" "$S/plots/position_errors.gp" ||
        fail "position_errors.gp: the two parts do not meet at $ts s"
    # the split is worth it: after ts the errors span less than a third of their whole range
    awk -F, -v ts="$ts" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "ex" || $i == "ey" || $i == "ez") c[i]; next }
        { for (i in c) { v = $i; if (NR == 2 || v < lo) lo = v; if (NR == 2 || v > hi) hi = v
                         if ($1 >= ts) { if (!s || v < slo) slo = v; if (!s || v > shi) shi = v; s = 1 } } }
        END { exit !(3 * (shi - slo) < hi - lo) }' "$S/timeseries.csv" || fail "the split at $ts s does not separate a transient"
fi

if [ $fails -ne 0 ]; then echo "cli_plot_many: $fails failure(s)"; exit 1; fi
echo "cli_plot_many: all checks passed"
