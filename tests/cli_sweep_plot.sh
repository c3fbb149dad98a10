#!/bin/bash
# cli_sweep_plot.sh CDPR SRC — `cdpr plot` on a study folder: box plots per case whose quartiles, medians and
# whiskers equal those numpy computes from runs.csv (linear interpolation, whiskers to 1.5 IQR), and a map over
# two varied keys that puts every run in one of its two sets (complete with taut cables, or not).
set -u
CDPR=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
command -v gnuplot >/dev/null || { echo "FAIL: gnuplot is missing"; exit 1; }
PY=/usr/bin/python3
cat >"$T/cases.yaml" <<'EOT'
set: {simulation.duration: 2, wind.enabled: true, sensors.ideal: true}
cases:
  - {name: open loop, set: {control.enabled: false}}
  - {name: closed loop, set: {control.enabled: true}}
replicates: {count: 5, seeds: [wind.seed]}
EOT
"$CDPR" sweep "$T/cases.yaml" -o "$T/cases" -j 2 --quiet >/dev/null || fail "the study with cases did not run"
"$CDPR" plot "$T/cases" >"$T/out" 2>"$T/err" || fail "cdpr plot on the study: exit $? ($(head -1 "$T/err"))"
[ -s "$T/cases/plots/errors_by_case.png" ] || fail "no errors_by_case.png"
"$PY" - "$T/cases" <<'EOT' || fail "box statistics differ from numpy's"
import csv, sys, numpy as np
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/runs.csv")))
blocks = open(d + "/plots/errors_by_case.dat").read().split("\n\n\n")
scale = {"ez_rms": 1e3, "eroll_rms": 180 / np.pi, "epitch_rms": 180 / np.pi, "eyaw_rms": 180 / np.pi}
bad = 0
for m, col in enumerate(["ez_rms", "eroll_rms", "epitch_rms", "eyaw_rms"]):
    lines = [l for l in blocks[2 * m].splitlines() if l and not l.startswith("#")]
    for l in lines:
        f = l.split(" ", 7)
        name = f[7].strip('"')
        x = np.array([float(r[col]) * scale[col] for r in rows if r["case"] == name and r["status"] == "complete"])
        q1, med, q3 = np.percentile(x, [25, 50, 75])
        lo = x[x >= q1 - 1.5 * (q3 - q1)].min(); hi = x[x <= q3 + 1.5 * (q3 - q1)].max()
        want = [min(lo, q1), q1, med, q3, max(hi, q3), len(x)]
        got = [float(v) for v in f[1:7]]
        if not np.allclose(got, want, rtol=1e-8, atol=0) or len(x) != 5:
            print(col, name, got, want); bad += 1
sys.exit(bad)
EOT
cat >"$T/grid.yaml" <<'EOT'
set: {simulation.duration: 1, wind.enabled: false, sensors.ideal: true, control.enabled: true}
vary:
  control.vertical_pid.kp: [0.01, 1.5]
  control.vertical_pid.ki: [0.5, 5]
EOT
"$CDPR" sweep "$T/grid.yaml" -o "$T/grid" -j 2 --quiet >/dev/null || fail "the grid study did not run"
"$CDPR" plot "$T/grid" --quiet 2>"$T/err" || fail "cdpr plot on the grid: exit $? ($(head -1 "$T/err"))"
[ -s "$T/grid/plots/map_ez_rms.png" ] || fail "no map_ez_rms.png"
"$PY" - "$T/grid" <<'EOT' || fail "the map's points are not the table's runs"
import csv, sys, math
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/runs.csv")))
blocks = open(d + "/plots/map_ez_rms.dat").read().split("\n\n\n")
good = [l.split() for l in blocks[0].splitlines() if l and not l.startswith("#") and not l.startswith("NaN")]
bad = [l.split() for l in blocks[1].splitlines() if l and not l.startswith("#") and not l.startswith("NaN")]
ok = [r for r in rows if r["status"] == "complete" and float(r["tension_min"]) > 0]
assert len(good) == len(ok) and len(good) + len(bad) == len(rows), (len(good), len(bad), len(rows))
for g, r in zip(good, ok):
    assert abs(float(g[2]) - math.log10(float(r["ez_rms"]) * 1e3)) < 1e-6, (g, r["ez_rms"])
EOT
# a folder that is neither a run nor a study is refused with status 2
mkdir -p "$T/empty"
"$CDPR" plot "$T/empty" >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || fail "cdpr plot on an empty folder: exit $rc, expected 2"
[ $fails -eq 0 ] && echo "cli_sweep_plot: box plots equal numpy's statistics; the map holds every run"
exit $((fails > 0))
