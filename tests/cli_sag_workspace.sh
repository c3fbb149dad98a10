#!/bin/bash
# cli_sag_workspace.sh CDPR SRC — the workspace's rigid class with sagging cables against a reference computed apart
# (tests/sag_hanging_ref.py: Irvine's textbook equations with numpy, nothing of cdpr). The symmetric hanging platform
# of tests/cli_sag_hanging.sh (four 12 mm steel ropes, 8.7 N/m, from (+-20, +-20, 30) m, a 500 kg platform) along its
# axis x = y = 0, z = 2 .. 26 m: by symmetry every rope carries the reference's tension there (rank 3 of 4, no
# redundancy), so the tension margin is min(T - 10, 3200 - T) with force_max 3200 N, and the pose is in the class just
# where T <= 3200 N. At z = 18 m the straight cables need 3113 N (in) but the catenaries 3398 N (out): sag decides
# it. Weightless ropes (density 1e-9) give the straight cables' workspace; a straight robot's CSV has no sag columns.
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
                 force_max: 3200, sag: irvine, density: 7850}
cables:
  - {point: [20, 20, 30], distal: [0.2, 0.2, 0]}
  - {point: [-20, 20, 30], distal: [-0.2, 0.2, 0]}
  - {point: [-20, -20, 30], distal: [-0.2, -0.2, 0]}
  - {point: [20, -20, 30], distal: [0.2, -0.2, 0]}
YAML
for z in 2 6 10 14 18 22 26; do
    "$PY" "$SRC/tests/sag_hanging_ref.py" 20 30 0.2 $z 500 130e9 0.012 7850 > "$T/ref-$z.json" || fail "reference at z = $z"
done
for m in improved-closed-form min-norm; do
    "$CDPR" workspace "$T/hang.yaml" --box 0,0,2,0,0,26 --step 4 --classes rigid --method $m --no-plot -o "$T/ws-$m" \
        > "$T/ws-$m.out" 2> "$T/ws-$m.err" || fail "workspace --method $m exited $?"
done
for s in irvine none; do
    "$CDPR" workspace "$T/hang.yaml" --box 0,0,2,0,0,26 --step 4 --classes rigid --no-plot -o "$T/lim-$s" \
        --set robot.cable_defaults.density=1e-9 --set robot.cable_defaults.sag=$s > /dev/null 2>&1 ||
        fail "workspace density 1e-9 sag $s exited $?"
done
# bad input: the robot file's own error, file:line:col: field: what, exit 2
sed 's/sag: irvine/sag: catenary/' "$T/hang.yaml" > "$T/bad.yaml"
"$CDPR" workspace "$T/bad.yaml" --grid 3 --classes rigid --no-plot -o "$T/bad" > /dev/null 2> "$T/bad.err"
rc=$?
[ $rc = 2 ] || fail "a bad sag model: exit $rc, not 2"
grep -Eq 'bad\.yaml:[0-9]+:[0-9]+: robot\.cable_defaults\.sag: ' "$T/bad.err" || fail "a bad sag model: $(cat "$T/bad.err")"
"$PY" - "$T" <<'PY' || fails=$((fails + 1))
import csv, json, sys
d = sys.argv[1]
bad = 0
zs = [2, 6, 10, 14, 18, 22, 26]
ref = {z: json.load(open(f"{d}/ref-{z}.json")) for z in zs}
worst = 0.0
for m in ("improved-closed-form", "min-norm"):
    rows = list(csv.DictReader(open(f"{d}/ws-{m}/workspace.csv")))
    if [float(r["z"]) for r in rows] != zs:
        print(f"FAIL: {m}: poses {[r['z'] for r in rows]}"); bad = 1; continue
    for r in rows:
        z = int(float(r["z"]))
        Tref = ref[z]["tension"]
        inside = Tref <= 3200.0
        if int(r["feasible"]) != inside:
            print(f"FAIL: {m}: z = {z}: feasible {r['feasible']}, the reference's tension {Tref:.3f} N"); bad = 1
        if inside:
            want = min(Tref - 10.0, 3200.0 - Tref)
            e = abs(float(r["tension_margin"]) - want) / Tref
            worst = max(worst, e)
            if r["sag_settled"] != "1" or not e < 1e-9:
                print(f"FAIL: {m}: z = {z}: tension margin {r['tension_margin']} N, reference {want:.9f} N, "
                      f"settled {r['sag_settled']}"); bad = 1
    j = json.load(open(f"{d}/ws-{m}/workspace.json"))
    n_in = sum(1 for z in zs if ref[z]["tension"] <= 3200.0)
    # the poses out (T above force_max) are out at the first solve or unsettled: neither is in the class
    if j["rigid"]["points"] != n_in or j["sag"]["settled"] < n_in:
        print(f"FAIL: {m}: workspace.json {j['rigid']} {j['sag']}"); bad = 1
print(f"hanging platform along its axis: the tension margins within {worst:.3g} of the reference's tensions; "
      f"z = 18 m: straight {ref[18]['straight_tension']:.1f} N, catenary {ref[18]['tension']:.1f} N (force_max 3200)")
a = list(csv.DictReader(open(f"{d}/lim-irvine/workspace.csv")))
b = list(csv.DictReader(open(f"{d}/lim-none/workspace.csv")))
if "sag_settled" in b[0] or "sag" in json.load(open(f"{d}/lim-none/workspace.json")):
    print("FAIL: a straight robot's workspace reports sag"); bad = 1
lim = 0.0
for x, y in zip(a, b):
    # (where no distribution exists the certificate's cable is one of four tied by symmetry: not compared)
    if x["feasible"] != y["feasible"] or (x["feasible"] == "1" and x["limiting_cable"] != y["limiting_cable"]):
        print(f"FAIL: density 1e-9 at z = {x['z']}: {x['feasible']} / {y['feasible']}"); bad = 1
    for k in ("capacity_margin", "tension_margin"):
        lim = max(lim, abs(float(x[k]) - float(y[k])) / 3200.0)
print(f"density 1e-9 against straight cables: margins agree to {lim:.3g} of force_max")
if not lim < 1e-7:
    print("FAIL: the weightless limit is not the straight cables' workspace"); bad = 1
sys.exit(bad)
PY
[ $fails = 0 ] && echo "cli_sag_workspace: ok"
exit $fails
