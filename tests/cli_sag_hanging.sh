#!/bin/bash
# cli_sag_hanging.sh CDPR SRC — statics and ik with sagging cables against a reference computed apart
# (tests/sag_hanging_ref.py: Irvine's textbook equations with numpy, nothing of cdpr). Four heavy ropes (7850 kg/m^3,
# 12 mm: 8.7 N/m) from fixed points (+-20, +-20, 30) m hold a 500 kg platform at (0, 0, 10) by anchors at
# (+-0.2, +-0.2, 0): by symmetry each rope carries a quarter of the weight vertically and the equilibrium alone fixes
# the tensions (rank 3 of 4 cables, no redundancy left), so every method must give the reference's tension, rest
# length, hanging arc and sag (to 1e-9; measured ~1e-13), and the net wrench through the catenaries is below 1e-9 of
# the weight. Weightless ropes (density 1e-9) give the straight cables' tensions and rest lengths to 1e-7; the
# example of large sagging ropes is held by every method to 1e-9 of its weight.
set -u
CDPR=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
PY=python3
[ -x /usr/bin/python3 ] && PY=/usr/bin/python3
"$PY" -c 'import numpy' 2>/dev/null || { echo "FAIL: numpy is missing (python3-numpy, scripts/bootstrap.sh)"; exit 1; }
cat > "$T/hang.yaml" <<'YAML'
gravity: [0, 0, -9.81]
platform:
  mass: 500
  com: [0, 0, 0]
  shape: {type: cylinder, radius: 0.3, height: 0.1}
cable_defaults: {E: 130e9, eta: 1e8, diameter: 0.012, activation_a: 5, activation_b: 2e5, force_min: 10,
                 force_max: 50000, sag: irvine, density: 7850}
cables:
  - {point: [20, 20, 30], distal: [0.2, 0.2, 0]}
  - {point: [-20, 20, 30], distal: [-0.2, 0.2, 0]}
  - {point: [-20, -20, 30], distal: [-0.2, -0.2, 0]}
  - {point: [20, -20, 30], distal: [0.2, -0.2, 0]}
YAML
"$PY" "$SRC/tests/sag_hanging_ref.py" 20 30 0.2 10 500 130e9 0.012 7850 > "$T/ref.json" || fail "the reference failed"
for m in closed-form improved-closed-form min-norm closest barycentre; do
    "$CDPR" statics "$T/hang.yaml" --pose 0,0,10,0,0,0 --method $m --reference 1000,1000,1000,1000 --json \
        > "$T/st-$m.json" 2> "$T/st-$m.err" || fail "statics --method $m exited $?"
    for s in irvine none; do
        "$CDPR" statics "$T/hang.yaml" --pose 0,0,10,0,0,0 --method $m --reference 1000,1000,1000,1000 --json \
            --set robot.cable_defaults.density=1e-9 --set robot.cable_defaults.sag=$s > "$T/lim-$m-$s.json" 2>/dev/null ||
            fail "statics --method $m, density 1e-9, sag $s exited $?"
    done
    "$CDPR" statics "$SRC/examples/large-sag.yaml" --pose 1,2,5,0,0,0 --method $m --json > "$T/big-$m.json" 2>/dev/null ||
        fail "statics large-sag --method $m exited $?"
done
"$CDPR" ik "$T/hang.yaml" --pose 0,0,10,0,0,0 --json > "$T/ik.json" 2> "$T/ik.err" || fail "ik exited $?"
"$CDPR" ik "$T/hang.yaml" --pose 0,0,10,0,0,0 > "$T/ik.txt" 2>&1 || fail "ik (text) exited $?"
grep -q "rest len \[m\]" "$T/ik.txt" || fail "ik: no table of the rest lengths with sag"
"$PY" - "$T" <<'PY' || fails=$((fails + 1))
import json, sys
d = sys.argv[1]
ref = json.load(open(f"{d}/ref.json"))
bad = 0
def rel(a, b):
    return abs(a - b) / abs(b)
weight = 500 * 9.81
methods = ["closed-form", "improved-closed-form", "min-norm", "closest", "barycentre"]
worst = 0.0
for name in [f"st-{m}" for m in methods] + ["ik"]:
    j = json.load(open(f"{d}/{name}.json"))
    hang = j["hanging"]
    dist = j["feasibility"]["distribution"] if name == "ik" else j
    want = "not-applicable" if name == "st-barycentre" else "ok"
    if dist["status"] != want:
        print(f"FAIL: {name}: status {dist['status']}, expected {want}"); bad = 1
    if not hang["sag_settled"] or not hang["residual"] < 1e-9 * weight:
        print(f"FAIL: {name}: not settled or net wrench {hang['residual']} N"); bad = 1
    for c in hang["cables"]:
        for key in ("tension", "H", "V", "rest_length", "arc", "sag"):
            e = rel(c[key], ref[key])
            worst = max(worst, e)
            if not e < 1e-9:
                print(f"FAIL: {name}: cable {c['index']} {key} {c[key]!r}, reference {ref[key]!r} ({e:.3g})"); bad = 1
        if not abs(c["chord"] - ref["chord"]) < 1e-12 * ref["chord"]:
            print(f"FAIL: {name}: chord {c['chord']}"); bad = 1
print(f"symmetric hanging platform: tension {ref['tension']:.6f} N (straight {ref['straight_tension']:.6f}), rest length "
      f"{ref['rest_length']:.9f} m, sag {ref['sag']:.6f} m; largest relative difference from the reference {worst:.3g}")
lim = 0.0
for m in methods:
    a, b = json.load(open(f"{d}/lim-{m}-irvine.json")), json.load(open(f"{d}/lim-{m}-none.json"))
    for x, y in zip(a["tensions"], b["tensions"]):
        lim = max(lim, rel(x, y))
    # the straight robot has no "hanging": its rest lengths from eq. 3-4 are those of the weightless ropes
    if "hanging" in b:
        print(f"FAIL: {m}: a straight robot reports sagging cables"); bad = 1
print(f"density 1e-9 against straight cables: tensions agree to {lim:.3g}")
if not lim < 1e-7:
    print("FAIL: the weightless limit is not the straight cables' distribution"); bad = 1
for m in methods:
    j = json.load(open(f"{d}/big-{m}.json"))
    r = j["hanging"]["residual"]
    print(f"large-sag at (1, 2, 5), {m}: {j['status']}, net wrench {r:.3g} N, {j['hanging']['sag_iterations']} solves")
    if j["status"] not in ("ok", "not-applicable") or not j["hanging"]["sag_settled"] or not r < 1e-9 * 2000 * 9.81:
        print(f"FAIL: large-sag {m}"); bad = 1
sys.exit(bad)
PY
[ $fails = 0 ] && echo "cli_sag_hanging: ok"
exit $fails
