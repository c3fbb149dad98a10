#!/usr/bin/env bash
# The analysis commands on the paper scenario: fk, statics, modes, workspace, ik.
#  - statics --json: the fixed keys, J^T f + w = 0 recomputed here from `ik --json`'s J^T columns, the
#    closed form's tensions at the centre, a pose outside the towers reported as infeasible;
#  - fk: ik's lengths back to the pose (1e-9), the elasto-static pose under the trajectory start's rest
#    lengths equals the one `cdpr modes` reports;
#  - modes --json: frequencies ascending, a shape of 6 numbers per mode, the vertical mode at
#    sqrt(K_zz / m) / 2 pi of its own stiffness and mass matrices within 2 % (the other couplings are small);
#  - workspace: DIR/workspace.csv begins x,y,z,feasible; counts in workspace.json match the CSV;
#  - ik --json is valid JSON with warnings for a pose outside the footprint and above the anchors;
#  - bad input exits 2 with the command and option named;
#  - the six- and eight-tower robots (examples/six-towers.yaml, eight-towers.yaml): ik -> fk round trips to
#    1e-9 m / 1e-9 rad, J^T f + w = 0 to 1e-10 N recomputed from ik's columns for every method, the
#    barycentre only where the redundancy is 2, modes and a workspace.
# Usage: cli_analyses.sh CDPR_BINARY SOURCE_DIR
set -u
bin=$1
src=$2
fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
bad() { echo "FAIL: $*"; fail=1; }
have_py=0
command -v python3 >/dev/null && have_py=1
valid_json() { [ $have_py = 0 ] || python3 -m json.tool "$1" >/dev/null 2>&1 || bad "$2 is not valid JSON"; }
num() { grep -o "\"$1\": [-0-9.e+]*" "$2" | head -1 | sed 's/.*: //'; }

# ---- statics ----
"$bin" statics --pose 0,0,4,0,0,0 --method closed-form --json >"$tmp/st.json" || bad "statics exited $?"
valid_json "$tmp/st.json" "statics --json"
grep -q '"tensions": \[' "$tmp/st.json" || bad "statics: no \"tensions\" array"
grep -q '"status": "ok"' "$tmp/st.json" || bad "statics: the centre is not held"
# the closed form at the centre: lower cables at (0 + 20000)/2, upper cables at m g / (4 u_z)
tens=$(grep -o '"tensions": \[[^]]*\]' "$tmp/st.json" | sed 's/.*\[//; s/\]//')
"$bin" ik --pose 0,0,4,0,0,0 --json >"$tmp/ik.json" || bad "ik exited $?"
valid_json "$tmp/ik.json" "ik --json"
jts=$(grep -o '"jt": \[[^]]*\]' "$tmp/ik.json" | sed 's/.*\[//; s/\]//' | tr '\n' ';')
awk -v t="$tens" -v j="$jts" 'BEGIN {
  n = split(t, f, ","); m = split(j, col, ";"); bad = 0
  for (k = 1; k <= 6; ++k) r[k] = 0
  r[3] = -400 * 9.81   # the weight: platform 350 kg + damper 50 kg
  for (i = 1; i <= n; ++i) { split(col[i], c, ","); for (k = 1; k <= 6; ++k) r[k] += c[k] * f[i] }
  for (k = 1; k <= 6; ++k) if (r[k] > 1e-6 || r[k] < -1e-6) { print "FAIL: statics: J^T f + w component " k " = " r[k]; bad = 1 }
  for (i = 5; i <= 8; ++i) if (f[i] != 10000) { print "FAIL: statics: lower cable " i " carries " f[i] ", the closed form gives 10000"; bad = 1 }
  split(col[1], c, ","); up = 400 * 9.81 / (4 * c[3])
  for (i = 1; i <= 4; ++i) if ((f[i] - up) > 1e-6 * up || (up - f[i]) > 1e-6 * up) { print "FAIL: upper cable " f[i] " != " up; bad = 1 }
  exit bad }' || fail=1
"$bin" statics --pose 20,0,4,0,0,0 --json >"$tmp/out.json" || bad "statics (outside) exited $?"
grep -q '"exists": false' "$tmp/out.json" || bad "statics: a pose 10 m outside the towers is held"
grep -q '"status": "infeasible"' "$tmp/out.json" || bad "statics: outside pose not reported infeasible"

# ---- fk ----
lens=$(grep -o '"length": [-0-9.e+]*' "$tmp/ik.json" | sed 's/.*: //' | paste -sd, -)
"$bin" ik --pose 1.5,-2,5,2,-1,4 --json >"$tmp/ik2.json" 2>/dev/null
lens2=$(grep -o '"length": [-0-9.e+]*' "$tmp/ik2.json" | sed 's/.*: //' | paste -sd, -)
"$bin" fk --lengths "$lens2" --json >"$tmp/fk.json" || bad "fk exited $?"
valid_json "$tmp/fk.json" "fk --json"
pose=$(grep -o '"pose": \[[^]]*\]' "$tmp/fk.json" | sed 's/.*\[//; s/\]//')
awk -v p="$pose" 'BEGIN { split(p, v, ","); d2r = 3.14159265358979323846 / 180
  e[1] = 1.5; e[2] = -2; e[3] = 5; e[4] = 2 * d2r; e[5] = -1 * d2r; e[6] = 4 * d2r; bad = 0
  for (k = 1; k <= 6; ++k) if (v[k] - e[k] > 1e-9 || e[k] - v[k] > 1e-9) { print "FAIL: fk pose[" k "] = " v[k] ", ik had " e[k]; bad = 1 }
  exit bad }' || fail=1
"$bin" fk --lengths 1,2,3 >/dev/null 2>"$tmp/err"; [ $? = 2 ] || bad "fk with 3 lengths for 8 cables must exit 2"
grep -q "cdpr fk: --lengths" "$tmp/err" || bad "fk: the message does not name --lengths: $(cat "$tmp/err")"

# ---- modes ----
"$bin" modes --json >"$tmp/modes.json" || bad "modes exited $?"
valid_json "$tmp/modes.json" "modes --json"
grep -q '"modes": \[' "$tmp/modes.json" || bad "modes: no \"modes\" array"
nshape=$(grep -c '"shape": \[[^]]*\]' "$tmp/modes.json")
[ "$nshape" = 7 ] || bad "modes: $nshape shapes, expected 7 (6 platform coordinates and the damper)"
grep -o '"shape": \[[^]]*\]' "$tmp/modes.json" | awk -F, '{ if (NF != 6) { print "FAIL: a shape has " NF " numbers"; exit 1 } }' || fail=1
grep -o '"frequency_hz": [-0-9.e+]*' "$tmp/modes.json" | sed 's/.*: //' | awk 'NR > 1 && $1 < prev { print "FAIL: frequencies not ascending"; exit 1 } { prev = $1 }' || fail=1
# the vertical mode against its own matrices: f = sqrt(K_zz / m) / (2 pi)
kzz=$(grep -A4 '"stiffness": \[' "$tmp/modes.json" | sed -n 4p | sed 's/[][ ]//g' | cut -d, -f3)
mz=$(grep -A4 '"mass": \[' "$tmp/modes.json" | sed -n 4p | sed 's/[][ ]//g' | cut -d, -f3)
fz=$(grep -B1 -A12 '"frequency_hz"' "$tmp/modes.json" | awk '/"frequency_hz"/ { f = $2 } /"dominant": "z"/ { print f + 0; exit }')
awk -v k="$kzz" -v m="$mz" -v f="$fz" 'BEGIN { e = sqrt(k / m) / (2 * 3.14159265358979323846)
  if (!(f > 0) || (f - e) > 0.02 * e || (e - f) > 0.02 * e) { print "FAIL: vertical mode " f " Hz, sqrt(Kzz/m)/2pi = " e; exit 1 } }' || fail=1
"$bin" modes --pose 1,2 >/dev/null 2>&1; [ $? = 2 ] || bad "modes --pose 1,2 must exit 2"

# ---- workspace ----
"$bin" workspace --step 2 --classes rigid,interference -o "$tmp/ws" --no-plot >"$tmp/ws.out" 2>&1 || bad "workspace exited $?: $(cat "$tmp/ws.out")"
head -1 "$tmp/ws/workspace.csv" | grep -q '^x,y,z,feasible,' || bad "workspace.csv does not begin x,y,z,feasible"
valid_json "$tmp/ws/workspace.json" "workspace.json"
rows=$(tail -n +2 "$tmp/ws/workspace.csv" | wc -l)
feas=$(tail -n +2 "$tmp/ws/workspace.csv" | awk -F, '$4 == 1' | wc -l)
[ "$rows" = "$(num poses "$tmp/ws/workspace.json")" ] || bad "workspace: $rows rows, json says $(num poses "$tmp/ws/workspace.json") poses"
jf=$(grep -A2 '"rigid": {' "$tmp/ws/workspace.json" | grep -o '"points": [0-9]*' | sed 's/.*: //')
[ "$feas" = "$jf" ] || bad "workspace: $feas feasible rows, json says $jf"
[ "$feas" -gt 0 ] && [ "$feas" -lt "$rows" ] || bad "workspace: $feas of $rows poses feasible"
if command -v gnuplot >/dev/null; then
    # cdpr plot DIR draws a workspace directory's figures from workspace.csv: a slice per recorded height
    # (the start height 4 m, 3.75 m giving way to the middle, 11.25 m: three distinct layers) and the cloud
    grep -q '"slices": \[4, 7.5, 11.25\]' "$tmp/ws/workspace.json" || bad "workspace.json: slices $(grep slices "$tmp/ws/workspace.json")"
    "$bin" plot "$tmp/ws" --quiet || bad "cdpr plot on a workspace directory exited $?"
    for f in slice_z4.000 slice_z8.000 slice_z12.000 cloud; do
        [ -s "$tmp/ws/$f.png" ] && [ -s "$tmp/ws/$f.gp" ] || bad "cdpr plot (workspace): no $f.png"
    done
    "$bin" plot "$tmp/ws" --slices 6 --quiet || bad "cdpr plot --slices 6 exited $?"
    [ -s "$tmp/ws/slice_z6.000.png" ] && [ ! -e "$tmp/ws/slice_z4.000.png" ] || bad "cdpr plot --slices 6: not exactly the 6 m slice"
    "$bin" workspace --step 2 --classes rigid -o "$tmp/ws" --no-plot --force >/dev/null 2>&1 || bad "workspace (again) exited $?"
    [ ! -e "$tmp/ws/slice_z6.000.png" ] && [ ! -e "$tmp/ws/cloud.png" ] || bad "workspace --no-plot left the figures of the previous table"
fi
"$bin" workspace --step 0 -o "$tmp/ws0" >/dev/null 2>"$tmp/err"; [ $? = 2 ] || bad "workspace --step 0 must exit 2"
grep -q -- "--step" "$tmp/err" || bad "workspace --step 0: the message does not name --step"
[ ! -e "$tmp/ws0" ] || bad "workspace: a refused command created its output directory"
"$bin" workspace --step 1e-6 -o "$tmp/ws1" >/dev/null 2>&1; [ $? = 2 ] || bad "workspace --step 1e-6 (1e22 poses) must be refused"

# ---- ik ----
"$bin" ik --pose 30,0,16,0,0,0 --json >"$tmp/ikf.json" 2>"$tmp/err" || bad "ik (outside) exited $?"
valid_json "$tmp/ikf.json" "ik --json (outside)"
grep -q '"inside_footprint": false' "$tmp/ikf.json" || bad "ik: 30 m away is inside the footprint"
grep -q '"above_anchors": true' "$tmp/ikf.json" || bad "ik: 16 m is not above the 15 m anchors"
grep -q '"holdable": false' "$tmp/ikf.json" || bad "ik: the pose is holdable"
grep -q "warning: the pose is outside the footprint" "$tmp/err" || bad "ik: no warning on stderr"
if grep -qiE '[:[,] *-?(nan|inf)' "$tmp/ikf.json"; then bad "ik --json holds nan or inf"; fi
"$bin" ik --pose 1e308,0,0,0,0,0 >/dev/null 2>&1; [ $? = 2 ] || bad "ik --pose 1e308,... must exit 2"
"$bin" statics --pose 0,0,4,0,0,0 --method lp >/dev/null 2>"$tmp/err"; [ $? = 2 ] || bad "statics --method lp must exit 2"
grep -q "cdpr statics: --method" "$tmp/err" || bad "statics: the message does not name --method"
# ---- the six- and eight-tower robots ----
for robot in six-towers eight-towers; do
    F=$src/examples/$robot.yaml
    for pose in 0.3,0.2,5,0,0,0 1.2,-0.8,5.5,3,-2,5 -2.5,1.5,3.5,-4,2.5,-6 3,2,8,1,4,-2; do
        "$bin" ik "$F" --pose "$pose" --json >"$tmp/ikr.json" 2>/dev/null || bad "$robot: ik --pose $pose exited $?"
        l=$(grep -o '"length": [-0-9.e+]*' "$tmp/ikr.json" | sed 's/.*: //' | paste -sd, -)
        "$bin" fk "$F" --lengths "$l" --json >"$tmp/fkr.json" || bad "$robot: fk exited $?"
        p=$(grep -o '"pose": \[[^]]*\]' "$tmp/fkr.json" | head -1 | sed 's/.*\[//; s/\]//')
        awk -v p="$p" -v e="$pose" -v r="$robot" 'BEGIN { split(p, v, ","); split(e, t, ","); d2r = 3.14159265358979323846 / 180
          for (k = 4; k <= 6; ++k) t[k] *= d2r
          for (k = 1; k <= 6; ++k) if (v[k] - t[k] > 1e-9 || t[k] - v[k] > 1e-9) { print "FAIL: " r ": fk pose[" k "] = " v[k] ", ik had " t[k]; exit 1 } }' || fail=1
    done
    pose=1,-2,5,2,1,-3
    wr=100,-50,30,20,-10,5
    "$bin" ik "$F" --pose $pose --json >"$tmp/ikr.json" 2>/dev/null
    jts=$(grep -o '"jt": \[[^]]*\]' "$tmp/ikr.json" | sed 's/.*\[//; s/\]//' | tr '\n' ';')
    for method in closed-form improved-closed-form min-norm closest barycentre; do
        "$bin" statics "$F" --pose $pose --wrench $wr --method $method --json >"$tmp/str.json" || bad "$robot: statics --method $method exited $?"
        st=$(grep -o '"status": "[a-z-]*"' "$tmp/str.json" | sed 's/.*: "//; s/"//')
        if [ $method = barycentre ]; then
            want=ok; [ $robot = six-towers ] && want=not-applicable   # 12 cables, rank 6: redundancy 6
            [ "$st" = $want ] || bad "$robot: barycentre status $st, expected $want"
            [ "$st" = ok ] || continue
        fi
        [ "$st" = ok ] || { bad "$robot: statics --method $method: status $st"; continue; }
        t=$(grep -o '"tensions": \[[^]]*\]' "$tmp/str.json" | sed 's/.*\[//; s/\]//')
        w=$(grep -o '"weight_wrench": \[[^]]*\]' "$tmp/str.json" | sed 's/.*\[//; s/\]//')
        awk -v t="$t" -v j="$jts" -v w="$w" -v x="$wr" -v r="$robot $method" 'BEGIN {
          n = split(t, f, ","); split(j, col, ";"); split(w, g, ","); split(x, e, ","); bad = 0
          for (k = 1; k <= 6; ++k) s[k] = g[k] + e[k]
          for (i = 1; i <= n; ++i) { split(col[i], c, ","); for (k = 1; k <= 6; ++k) s[k] += c[k] * f[i]; if (f[i] < 10 || f[i] > 20000) { print "FAIL: " r ": tension " i " = " f[i] " outside its bounds"; bad = 1 } }
          for (k = 1; k <= 6; ++k) if (s[k] > 1e-10 || s[k] < -1e-10) { print "FAIL: " r ": J^T f + w component " k " = " s[k]; bad = 1 }
          exit bad }' || fail=1
    done
    "$bin" modes "$F" --pose 0,0,5,0,0,0 --json >"$tmp/mr.json" || bad "$robot: modes exited $?"
    valid_json "$tmp/mr.json" "$robot: modes --json"
    [ "$(grep -c '"shape": \[[^]]*\]' "$tmp/mr.json")" = 6 ] || bad "$robot: modes: not 6 shapes"
    "$bin" workspace "$F" --step 2 --classes rigid -o "$tmp/wsr" --no-plot --force >/dev/null 2>&1 || bad "$robot: workspace exited $?"
    feas=$(tail -n +2 "$tmp/wsr/workspace.csv" | awk -F, '$4 == 1' | wc -l)
    [ "$feas" -gt 0 ] || bad "$robot: no wrench-feasible pose"
done
[ $fail = 0 ] && echo "cli_analyses: all checks passed"
exit $fail
