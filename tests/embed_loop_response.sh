#!/bin/bash
# embed_loop_response.sh CDPR LOOP_RESPONSE SRC — the loop transfer measured by sine injection
# (examples/embed/loop_response.c) against two values found another way, on the height loop (process (a))
# with the least-squares estimator (`cables`, linear about the target) and without the filter:
#  1. the low-frequency asymptote: |L(jw)| w / ki -> G0, the static gain from a common lift of the upper
#     cables to the estimated height, read here from an ordinary closed-loop run: the initial sag divided
#     by the correction that removed it (2 %);
#  2. the gain margin: both gains multiplied by 0.9 GM give an oscillation that decays, by 1.1 GM one that
#     grows (scripts/gain_margin.py's measure, by simulation, without any Fourier analysis).
set -u
cdpr=$1
lr=$2
src=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
est=control.estimator.kind=cables
"$lr" --process vertical --filter off --set "$est" --wmin 0.1 --wmax 40 --bode >"$tmp/lr.txt" ||
    fail "loop_response exited $?: $(tail -2 "$tmp/lr.txt")"
line=$(grep '^loop_response: vertical filter=off' "$tmp/lr.txt") || fail "no result line"
gm=$(sed -n 's/.*gain margin \([0-9.eE+-]*\) .*/\1/p' <<<"$line")
pm=$(sed -n 's/.*phase margin \([0-9.eE+-]*\) deg.*/\1/p' <<<"$line")
[ -n "$gm" ] && [ -n "$pm" ] || fail "no margins in: $line"
l01=$(awk '$1 == "bode" && $5 == 0.1 {print $7}' "$tmp/lr.txt")
[ -n "$l01" ] || fail "no |L| at 0.1 rad/s"

# 1. the static gain from an ordinary run of the same loop (held at (0, 0, 4) m, 40 s)
"$cdpr" run "$src/examples/paper.yaml" --quiet --force -o "$tmp/run" --set simulation.duration=40 \
    --set wind.enabled=false --set damper.enabled=false --set sensors.ideal=true --set filter.enabled=false \
    --set trajectory.kind=hold --set 'trajectory.center=[0, 0, 4]' --set "$est" \
    --set control.vertical_pid.out_min=-10 --set control.vertical_pid.out_max=10 \
    --set control.vertical_pid.rate_max=0 >/dev/null 2>&1 || fail "cdpr run of the held platform"
python3 - "$tmp/run/timeseries.csv" "$l01" "$gm" "$pm" "$src" "$cdpr" "$est" <<'EOF' || exit 1
import csv, os, sys, tempfile
path, l01, gm, pm, src, cdpr, est = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), sys.argv[5], sys.argv[6], sys.argv[7]
rows = list(csv.DictReader(open(path)))
ez0 = float(rows[0]["ez"])
ups = [k for k in rows[-1] if k.endswith("_correction")]
c = sum(float(rows[-1][k]) for k in ups) / len(ups)
g0 = ez0 / c          # a correction c < 0 (reel in) raised the platform by -ez0 > 0
ki = 0.5              # examples/paper.yaml: control.vertical_pid.ki
asym = l01 * 0.1 / ki
print("embed_loop_response: G0 from the run %.4f (sag %.3f mm, lift %.3f mm); |L(0.1)| 0.1 / ki = %.4f; PM %.1f deg, GM %.3f"
      % (g0, -1e3 * ez0, -1e3 * c, asym, pm, gm))
if not abs(asym / g0 - 1) < 0.02:
    sys.exit("FAIL: low-frequency asymptote %.4f vs static gain %.4f" % (asym, g0))
if not (0 < pm < 180):
    sys.exit("FAIL: phase margin %g deg out of (0, 180)" % pm)
sys.path.insert(0, os.path.join(src, "scripts"))
import gain_margin
with tempfile.TemporaryDirectory() as t:
    below, _ = gain_margin.growth(os.path.abspath(cdpr), src, t, "vertical_pid", "false", 0.9 * gm, [est])
    above, _ = gain_margin.growth(os.path.abspath(cdpr), src, t, "vertical_pid", "false", 1.1 * gm, [est])
print("embed_loop_response: oscillation growth over 20 s at 0.9 GM %.3f, at 1.1 GM %.3f" % (below, above))
if not (below < 1 < above):
    sys.exit("FAIL: the sine-injection gain margin %.3f does not separate decay (%.3f) from growth (%.3f)" % (gm, below, above))
EOF
echo "embed_loop_response: passed"
