#!/bin/bash
# cli_sag_statics.sh CDPR SRC — a run started from the sag-aware rest lengths holds its target (issue 14, item
# 2): examples/large-sag.yaml with rigid towers (70-80 m ropes that sag by up to 1.3 m), pre-tensioned rest
# lengths, 5 s held at (0, 0, 4) at rtol = atol = 1e-10: the platform stays within 1e-8 m of the target
# (measured 5.5e-10 m), the tensions stay within 1e-6 of
# their start, and the upper ropes carry more than they would straight (they hold the lower ropes' weight too).
set -u
CDPR=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
sed -E 's/\{base: \[([^]]*)\], height: 40, E: 200e9, outer_diameter: 1.5, wall: 0.025\}/{base: [\1], height: 40, rigid: true}/' \
    "$SRC/examples/large-sag.yaml" > "$T/rigid.yaml"
[ "$(grep -c 'rigid: true' "$T/rigid.yaml")" = 4 ] || { echo "FAIL: the towers of examples/large-sag.yaml changed"; exit 1; }
for sag in irvine none; do
    "$CDPR" run "$T/rigid.yaml" --set simulation.duration=5 --set simulation.rtol=1e-10 --set simulation.atol=1e-10 \
        --set robot.cable_defaults.sag=$sag -o "$T/$sag" > "$T/$sag.log" 2>&1 || { fail "$sag: run failed"; cat "$T/$sag.log"; }
done
python3 - "$T" <<'PY' || fails=$((fails + 1))
import csv, json, sys
d = sys.argv[1]
bad = 0
def rows(name):
    return list(csv.DictReader(open(f"{d}/{name}/timeseries.csv")))
sag, straight = rows("irvine"), rows("none")
err = max(abs(float(r[k])) for r in sag for k in ("ex", "ey", "ez"))
print(f"sag, sag-aware rest lengths: largest pose error over 5 s {err:.3g} m")
if not err < 1e-8:
    print("FAIL: the platform left its target"); bad = 1
for i in range(1, 9):
    col = [float(r[f"cable{i}_tension"]) for r in sag]
    spread = (max(col) - min(col)) / col[0]
    if not spread < 1e-6:
        print(f"FAIL: cable {i}'s tension moved by {spread:.3g} of it"); bad = 1
up_sag, up_straight = float(sag[0]["cable1_tension"]), float(straight[0]["cable1_tension"])
print(f"upper rope tension: {up_sag:.6g} N with sag, {up_straight:.6g} N straight")
if not up_sag > up_straight:
    print("FAIL: the upper ropes do not carry the lower ropes' weight"); bad = 1
sys.exit(bad)
PY
[ $fails = 0 ] && echo "cli_sag_statics: ok"
exit $fails
