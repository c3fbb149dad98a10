#!/bin/bash
# cli_output.sh CDPR SRC — what `cdpr run` writes, by output.columns, output.format and output.every:
# the selected columns and rows are exactly those of the full CSV; timeseries.npy loads in NumPy with
# the column names and the exact values (compared with a 17-digit CSV); format none writes no time
# series; summary.json is the same whatever is written; the choices survive resolved.yaml; a stale
# time series of another format is removed; bad values are refused with file:line:col messages.
set -u
CDPR=$1
SRC=$2
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

S=$SRC/examples/paper.yaml
QUICK=(--quiet --set simulation.duration=3 --set control.enabled=true --set wind.enabled=true --set damper.enabled=true)
run() { # DIR ARGS...: sets RC
    local dir=$1
    shift
    "$CDPR" run "$S" -o "$dir" "${QUICK[@]}" "$@" >"$T/out" 2>"$T/err"
    RC=$?
}
# the summary without its timing block (the one part that differs run to run)
summary() { grep -v -e wall_time_s -e real_time_factor "$1/summary.json"; }

# 1. the default: every column, every row
run "$T/full"
[ $RC -eq 0 ] || fail "default run: exit $RC: $(head -3 "$T/err")"
rows=$(($(wc -l <"$T/full/timeseries.csv") - 1))
[ "$rows" -eq 301 ] || fail "default run: $rows rows, expected 301 (3 s at 100 Hz, t = 0 included)"
grep -q "results: $T/full/timeseries.csv, " "$T/out" || fail "default run: the results line does not name timeseries.csv"

# 2. groups and decimation: the header, and the columns of rows 0, 7, 14, ... cut from the full CSV
run "$T/sel" --set 'output.columns=[towers, errors]' --set output.every=7
[ $RC -eq 0 ] || fail "columns + every: exit $RC: $(head -3 "$T/err")"
[ "$(head -1 "$T/sel/timeseries.csv")" = "t,ex,ey,ez,eroll,epitch,eyaw,tower1_deflection,tower2_deflection,tower3_deflection,tower4_deflection" ] ||
    fail "columns: header is $(head -1 "$T/sel/timeseries.csv")"
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "t" || $i ~ /^e(x|y|z|roll|pitch|yaw)$/ || $i ~ /^tower/) keep[++n] = i }
         (NR - 2) % 7 == 0 || NR == 1 { s = ""; for (k = 1; k <= n; ++k) s = s (k > 1 ? "," : "") $keep[k]; print s }' \
    "$T/full/timeseries.csv" >"$T/cut.csv"
cmp -s "$T/cut.csv" "$T/sel/timeseries.csv" || fail "columns + every: rows differ from the full CSV's (diff: $(diff "$T/cut.csv" "$T/sel/timeseries.csv" | head -3))"
[ "$(summary "$T/sel")" = "$(summary "$T/full")" ] || fail "columns + every: summary.json differs from the full run's"

# 3. one group by name; all; pose
run "$T/pose" --set output.columns=pose
[ "$(head -1 "$T/pose/timeseries.csv")" = "t,x,y,z,roll,pitch,yaw,x_ref,y_ref,z_ref,roll_ref,pitch_ref,yaw_ref" ] ||
    fail "columns=pose: header is $(head -1 "$T/pose/timeseries.csv")"
run "$T/all" --set output.columns=all
cmp -s "$T/all/timeseries.csv" "$T/full/timeseries.csv" || fail "columns=all differs from the default"

# 4. npy: loads in NumPy with the names and exact values (against a 17-digit CSV of the same run)
run "$T/exact" --set output.precision=17
run "$T/npy" --set output.format=npy
[ $RC -eq 0 ] || fail "npy run: exit $RC: $(head -3 "$T/err")"
[ -f "$T/npy/timeseries.npy" ] && [ ! -e "$T/npy/timeseries.csv" ] || fail "npy run: timeseries.npy missing or a CSV written too"
grep -q "results: $T/npy/timeseries.npy, " "$T/out" || fail "npy run: the results line does not name timeseries.npy"
[ "$(summary "$T/npy")" = "$(summary "$T/full")" ] || fail "npy: summary.json differs from the CSV run's"
PY=python3
[ -x /usr/bin/python3 ] && PY=/usr/bin/python3
if ! "$PY" -c 'import numpy' 2>/dev/null; then
    fail "numpy is missing (python3-numpy, installed by scripts/bootstrap.sh): the .npy file cannot be checked"
else
    "$PY" - "$T/npy/timeseries.npy" "$T/exact/timeseries.csv" <<'EOF' || fail "npy: numpy check failed"
import sys, numpy as np
a = np.load(sys.argv[1])
with open(sys.argv[2]) as f:
    names = f.readline().strip().split(",")
b = np.loadtxt(sys.argv[2], delimiter=",", skiprows=1)
assert a.dtype.names == tuple(names), (a.dtype.names[:5], names[:5])
assert a.shape == (b.shape[0],), (a.shape, b.shape)
for k, n in enumerate(names):
    # the CSV maps -0 to 0; otherwise the values are identical to the last bit
    assert np.array_equal(a[n], b[:, k]), n
print("npy ok:", a.shape[0], "rows,", len(names), "columns")
EOF
fi
run "$T/npysel" --set output.format=npy --set 'output.columns=[wind]' --set output.every=50
"$PY" -c "
import sys, numpy as np
a = np.load('$T/npysel/timeseries.npy')
assert a.dtype.names == ('t', 'wind_fx', 'wind_fy', 'wind_fz', 'wind_mz'), a.dtype.names
assert list(a['t']) == [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0], list(a['t'])
" 2>"$T/pyerr" || fail "npy with columns and every: $(tail -1 "$T/pyerr")"

# 5. none: the summary only
run "$T/none" --set output.format=none
[ $RC -eq 0 ] || fail "format none: exit $RC"
ls "$T/none" | grep -q timeseries && fail "format none: a time series was written"
[ "$(summary "$T/none")" = "$(summary "$T/full")" ] || fail "format none: summary.json differs"
grep -q "results: $T/none/summary.json, " "$T/out" || fail "format none: results line: $(cat "$T/out")"

# 6. the choices are in resolved.yaml and reproduce the files byte for byte
grep -q "^  columns: \[errors, towers\]$" "$T/sel/resolved.yaml" || fail "resolved.yaml: columns not written as [errors, towers]"
grep -q "^  every: 7$" "$T/sel/resolved.yaml" || fail "resolved.yaml: every not written"
grep -q "^  format: npy$" "$T/npy/resolved.yaml" || fail "resolved.yaml: format not written"
"$CDPR" run "$T/sel/resolved.yaml" -o "$T/again" --quiet >/dev/null 2>&1 || fail "rerun of resolved.yaml failed"
cmp -s "$T/again/timeseries.csv" "$T/sel/timeseries.csv" || fail "rerun of resolved.yaml: another time series"
"$CDPR" run "$T/npy/resolved.yaml" -o "$T/again2" --quiet >/dev/null 2>&1
cmp -s "$T/again2/timeseries.npy" "$T/npy/timeseries.npy" || fail "rerun of an npy run: another timeseries.npy"

# 7. a previous run's time series of another format does not stay behind
run "$T/npy" --set output.format=csv
[ -e "$T/npy/timeseries.npy" ] && fail "a csv run into an npy run's directory left timeseries.npy"
[ -f "$T/npy/timeseries.csv" ] || fail "a csv run into an npy run's directory wrote no CSV"

# 8. bad values: exit 2, file:line:col: path: message, nothing written
bad() { # EXPECTED-MESSAGE ARGS...
    local want=$1
    shift
    "$CDPR" run "$S" -o "$T/bad" --quiet "$@" >"$T/out" 2>"$T/err"
    local rc=$?
    [ $rc -eq 2 ] || fail "$*: exit $rc, expected 2"
    grep -qF -- "$want" "$T/err" || fail "$*: message is '$(head -1 "$T/err")', expected '$want'"
    [ -e "$T/bad/summary.json" ] && fail "$*: a summary was written"
}
bad "--set:1:23: output.columns[2]: unknown column group 'bogus' (allowed: all, pose, errors, cables, towers, estimator, wind, damper, measurements)" \
    --set 'output.columns=[pose, bogus]'
bad "--set:1:16: output.columns: an empty list writes no column" --set 'output.columns=[]'
bad "output.columns: 'all' already holds every group: give it alone" --set 'output.columns=[all, pose]'
bad "output.columns[2]: column group 'pose' is listed twice" --set 'output.columns=[pose, pose]'
bad "output.columns: expected a column group or a list of them" --set 'output.columns={pose: 1}'
bad "output.format: unknown value 'hdf5' (allowed: csv, npy, none)" --set output.format=hdf5
bad "output.every: must be a whole number of rows between 1 and 1e9" --set output.every=0
bad "output.every: " --set output.every=2.5

if [ $fails -ne 0 ]; then
    echo "cli_output: $fails failure(s)"
    exit 1
fi
echo "cli_output: all checks passed"
