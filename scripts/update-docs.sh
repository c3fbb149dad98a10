#!/usr/bin/env bash
# update-docs.sh [--check] [--cdpr BIN] DIR — the numbers and figures of the docs, from the tool.
#
# DIR is the output of `cdpr paper` (e.g. `build/cdpr paper --no-run-plots -o out/paper`). The script
# rewrites, in README.md and docs/*.md:
#   - the blocks between `<!-- begin generated: NAME ... -->` and `<!-- end generated: NAME -->`
#     (results tables and the runs' warnings from DIR/results.md, the tune-damper table from
#     `cdpr tune-damper --json`);
#   - the numbers written as `<!--gen:KEY-->VALUE<!--/gen-->` in the prose (keys below);
#   - the same numbers in the comments of examples/paper.yaml;
# and copies DIR/fig01.png ... fig11.png to docs/figures/. With --check it changes nothing, prints
# what differs and exits 1 if anything does (tests/cli_docs.sh runs it on a fresh `cdpr paper`).
#
# Keys (3 significant digits unless said): rms:RUN:COL and max:RUN:COL (COL ex ey ez eroll epitch
# eyaw est, and for max also tmin tmax defl: the RMS and largest-values tables of results.md),
# eff:N:COL (row N of its effects table), td:bare:omega_p|stiffness|damping (`cdpr tune-damper
# --set damper.enabled=false`: the robot before its damper is mounted) and td:default:... (`cdpr
# tune-damper`: the default scenario, which carries the damper's 50 kg), omega_p with 2 decimals,
# stiffness 1, damping 2; yaml:stiffness and yaml:damping (examples/paper.yaml's damper);
# traj:duration, traj:motion, traj:cruise (s, 1 decimal) and traj:ramp (2V/A, s) of its trajectory;
# bench:paper:KEY (cores, load, wall_parallel, cpu_parallel, wall_serial, cpu_serial, ratio,
# identical) from bench/results/paper.txt, the output of bench/bench_paper.sh;
# an:* the worked example of docs/analyses.md on the paper robot (the embedded scenario): an:st:KEY
# (`cdpr statics --pose 0,0,4,0,0,0`: upper, lower, cm, rank), an:ws:CLASS:points|surface (`cdpr
# workspace --step 1`), an:fk:* (the rigid FK of ik's lengths), an:td:yaw (the yaw mode, Hz) and the
# blocks analyses-methods (statics at 3,-2,4 by every method), analyses-modes, analyses-workspace;
# the figures docs/figures/workspace_slice_z4.png and workspace_cloud.png from that workspace.
# modes:LABEL:KEY: the linearised plant of examples/paper.yaml (`cdpr modes --json`; see below).
# sag:CASE:KEY and the block sag-paper: the paper's open_loop and compensated runs with sagging cables
# (scripts/sag-paper.sh, which also draws docs/figures/sag_paper.png).
# sagb:SPAN:KEY, sagb:dominant_from and the block sag-budget: the static error budget of examples/large-sag.yaml
# scaled with its span (scripts/sag-budget.py).
#
# Typical use after a change of the physics:
#   build/cdpr paper --no-run-plots -o out/paper && scripts/update-docs.sh out/paper
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
check=0
cdpr=$root/build/cdpr
dir=
while [ $# -gt 0 ]; do
    case "$1" in
    --check) check=1 ;;
    --cdpr) cdpr=$2; shift ;;
    -h | --help) sed -n '2,33p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "update-docs.sh: unknown option '$1'" >&2; exit 2 ;;
    *) [ -z "$dir" ] || { echo "update-docs.sh: one directory only" >&2; exit 2; }; dir=$1 ;;
    esac
    shift
done
[ -n "$dir" ] || { echo "usage: update-docs.sh [--check] [--cdpr BIN] DIR (the output of cdpr paper)" >&2; exit 2; }
[ -f "$dir/results.md" ] || { echo "update-docs.sh: $dir/results.md: not found (run cdpr paper -o $dir)" >&2; exit 2; }
[ -x "$cdpr" ] || { echo "update-docs.sh: $cdpr: not an executable (give --cdpr BIN)" >&2; exit 2; }
grep -q '^## Errors of each run' "$dir/results.md" || { echo "update-docs.sh: $dir/results.md: no error table" >&2; exit 2; }
if grep -q 'INTERRUPTED' "$dir/results.md" || grep -q '^| [a-z_]* | .* | \(failed\|skipped\|interrupted\|not made\) |$' "$dir/results.md"; then
    echo "update-docs.sh: $dir/results.md is not a complete reproduction (a run failed or was interrupted)" >&2
    exit 2
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# ---- values: KEY<TAB>VALUE lines ----
awk -F'|' '
function trim(s) { gsub(/^[ \t]+|[ \t]+$/, "", s); return s }
function colkey(h) {
    if (h ~ /(^| )e_x( |$)/) return "ex"; if (h ~ /(^| )e_y( |$)/) return "ey"; if (h ~ /(^| )e_z( |$)/) return "ez"
    if (h ~ /(^| )e_roll( |$)/) return "eroll"; if (h ~ /(^| )e_pitch( |$)/) return "epitch"; if (h ~ /(^| )e_yaw( |$)/) return "eyaw"
    if (h ~ /estimator/) return "est"; if (h ~ /tension/) return "tension"; if (h ~ /deflection/) return "defl"
    return ""
}
# 3 significant digits, trailing zeros kept (0.160), never fewer than the integer digits (1666)
function g3(v,    a, s) {
    if (v !~ /^-?[0-9.]+(e[-+]?[0-9]+)?$/) return v
    a = v < 0 ? -v : v
    if (a >= 99.95) s = sprintf("%.0f", v); else if (a >= 9.995) s = sprintf("%.1f", v); else s = sprintf("%#.3g", v)
    sub(/\.$/, "", s)
    return s
}
/^## Errors of each run/ { table = "rms"; eff = 0; next }
/^## Largest values/ { table = "max"; eff = 0; next }
/^## Effects/ { table = "eff"; eff = 0; next }
/^## / { table = ""; next }
table != "" && /^\| / {
    if ($2 ~ /^ *(run|effect) *$/) { for (i = 3; i < NF; i++) key[i] = colkey(trim($i)); next }
    if ($2 ~ /^-+$/) next
    name = trim($2)
    if (table == "eff") { name = ++eff; first = 4 } else first = 3
    for (i = first; i < NF; i++) {
        k = key[i]; v = trim($i)
        if (k == "") continue
        if (k == "tension") { split(v, a, / … /); print "max:" name ":tmin\t" g3(a[1]); print "max:" name ":tmax\t" g3(a[2]); continue }
        print table ":" name ":" k "\t" g3(v)
    }
}' "$dir/results.md" >"$tmp/values"

tune() { # LABEL ARGS...: the tune-damper keys
    local label=$1
    shift
    "$cdpr" tune-damper --json "$@" >"$tmp/td.json" || { echo "update-docs.sh: cdpr tune-damper $* failed" >&2; exit 1; }
    awk -v l="$label" '/^  "(omega_p|stiffness|damping)":/ {
        k = $1; gsub(/[":]/, "", k); v = $2; sub(/,$/, "", v)
        printf "td:%s:%s\t%s\n", l, k, sprintf(k == "stiffness" ? "%.1f" : "%.2f", v) }' "$tmp/td.json" >>"$tmp/values"
}
tune bare --set damper.enabled=false
tune default
for k in stiffness damping; do
    v=$(sed -n "/^damper:/,/^[a-z]/s/^  $k: *\([-0-9.e+]*\).*/\1/p" "$root/examples/paper.yaml")
    printf 'yaml:%s\t%s\n' "$k" "$v" >>"$tmp/values"
done
# the linearised plant (`cdpr modes --json` on examples/paper.yaml): modes:LABEL:KEY for
#   paper       the robot of the compensated runs (damper.enabled=false), the paper's coupling
#   damper      examples/paper.yaml as it is (the damper and its 50 kg mounted), the paper's coupling
#   reciprocal  as paper, with robot.tower_coupling=reciprocal (the default of robot files)
# KEY: sag (mm below the target at the start), kzz (vertical stiffness, kN/m), asym (max |K_ij - K_ji| /
# max |K_ij|, %), f_DOF and zeta_DOF (natural frequency in Hz and damping ratio of the mode dominated by
# DOF: x y z roll pitch yaw damper; for the repeated x/y and roll/pitch pairs the first), wz (the
# vertical mode in rad/s), Q_z = 1 / (2 zeta_z), loss_z (the cables' loss factor eta omega / E at the
# vertical mode), wmax and zeta_wmax (the fastest mode: natural frequency in rad/s, damping ratio);
# 3 significant digits.
modes() { # LABEL ARGS...
    local label=$1
    shift
    "$cdpr" modes "$root/examples/paper.yaml" --json "$@" >"$tmp/modes.json" ||
        { echo "update-docs.sh: cdpr modes examples/paper.yaml $* failed" >&2; exit 1; }
    python3 - "$label" "$tmp/modes.json" "$root/examples/paper.yaml" >>"$tmp/values" <<'PY' || { echo "update-docs.sh: cdpr modes $*: unreadable JSON" >&2; exit 1; }
import json, math, sys
label, path = sys.argv[1], sys.argv[2]
d = json.load(open(path))
def g3(v):
    a = abs(v)
    s = "%.0f" % v if a >= 99.95 else ("%.1f" % v if a >= 9.995 else "%#.3g" % v)
    return s.rstrip(".")
out = {"sag": g3(1e3 * (d["target"][2] - d["pose"][2])), "kzz": g3(d["stiffness"][2][2] / 1e3),
       "asym": g3(100.0 * d["stiffness_asymmetry"])}
seen = set()
for m in d["modes"]:
    k = m["dominant"]
    if k in seen or m["rigid_body"]:
        continue
    seen.add(k)
    out["f_" + k] = g3(m["frequency_hz"])
    out["zeta_" + k] = g3(m["damping_ratio"])
# the cables' loss factor eta omega / E at the vertical mode (examples/paper.yaml's cable_defaults)
import re
txt = open(sys.argv[3]).read()
cd = txt[txt.index("\n  cable_defaults:"):]
E = float(re.search(r"\n    E: *([-0-9.e+]+)", cd).group(1))
eta = float(re.search(r"\n    eta: *([-0-9.e+]+)", cd).group(1))
zm = next(m for m in d["modes"] if m["dominant"] == "z")
out["wz"] = g3(2 * math.pi * zm["frequency_hz"])
out["Q_z"] = g3(1.0 / (2.0 * zm["damping_ratio"]))
out["loss_z"] = g3(eta * 2 * math.pi * zm["frequency_hz"] / E)
fast = max((m for m in d["modes"] if not m["rigid_body"]), key=lambda m: m["frequency_hz"])
out["wmax"] = g3(2 * math.pi * fast["frequency_hz"])
out["zeta_wmax"] = g3(fast["damping_ratio"])
for k, v in out.items():
    print("modes:%s:%s\t%s" % (label, k, v))
PY
}
modes paper --set damper.enabled=false
modes damper
modes reciprocal --set damper.enabled=false --set robot.tower_coupling=reciprocal
# the paper's trajectory: duration from `cdpr check`, cruise time from the profile's ramps 2V/A
ychk=$("$cdpr" check "$root/examples/paper.yaml" 2>&1) || { echo "update-docs.sh: cdpr check examples/paper.yaml: $ychk" >&2; exit 1; }
tkey() { sed -n "/^trajectory:/,/^[a-z]/s/^  $1: *\([-0-9.e+]*\).*/\1/p" "$root/examples/paper.yaml"; }
echo "$ychk" | awk -v V="$(tkey max_speed)" -v A="$(tkey max_accel)" -v h0="$(tkey hold_start)" -v h1="$(tkey hold_end)" '
    match($0, /[0-9.]+ s (of trajectory|to simulate)/) { d = substr($0, RSTART, RLENGTH) + 0
        printf "traj:duration\t%.1f\ntraj:motion\t%.1f\ntraj:ramp\t%g\ntraj:cruise\t%.1f\n", d, d - h0 - h1, 2 * V / A, d - h0 - h1 - 4 * V / A }' \
    >>"$tmp/values"
# the measured time of the whole command: bench/results/paper.txt (bench/bench_paper.sh's output)
[ -f "$root/bench/results/paper.txt" ] &&
    sed -n 's/^bench-paper: \([a-z_]*\) \(.*\)$/bench:paper:\1\t\2/p' "$root/bench/results/paper.txt" >>"$tmp/values"
val() { awk -F'\t' -v k="$1" '$1 == k { print $2; f = 1 } END { if (!f) print "–" }' "$tmp/values"; }

# ---- blocks ----
{
    echo "| run | e_x (mm) | e_y (mm) | e_z (mm) | e_roll (°) | e_pitch (°) | e_yaw (°) | estimator error (mm) |"
    echo "|---|---:|---:|---:|---:|---:|---:|---:|"
    while IFS='|' read -r run label; do
        printf '| %s |' "$label"
        for c in ex ey ez eroll epitch eyaw est; do printf ' %s |' "$(val "rms:$run:$c")"; done
        echo
    done <<'EOF'
open_loop|no compensation
compensated|compensated (III.D)
wind_open_loop|wind, no compensation
wind_unfiltered|wind, compensation on raw signals
wind_filtered|wind, filtered compensation (III.E)
damper|+ torsional damper (III.F)
final|final: + realistic sensor noise (IV)
EOF
} >"$tmp/block.readme-results"
{
    echo "| run | e_x (mm) | e_y (mm) | e_z (mm) | e_roll (°) | e_pitch (°) | e_yaw (°) | Δh − e_z (mm) | max \|e_z\| (mm) | tensions (N) |"
    echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    for run in open_loop compensated wind_open_loop wind_unfiltered wind_filtered damper final; do
        printf '| %s |' "$run"
        for c in ex ey ez eroll epitch eyaw est; do printf ' %s |' "$(val "rms:$run:$c")"; done
        printf ' %s | %s … %s |\n' "$(val "max:$run:ez")" "$(val "max:$run:tmin")" "$(val "max:$run:tmax")"
    done
} >"$tmp/block.paper-results"
{
    echo "| effect (RMS ratio, > 1: the second run is better) | e_x | e_y | e_z | e_roll | e_pitch | e_yaw |"
    echo "|---|---:|---:|---:|---:|---:|---:|"
    n=0
    while IFS='|' read -r what; do
        n=$((n + 1))
        printf '| %s |' "$what"
        for c in ex ey ez eroll epitch eyaw; do printf ' %s |' "$(val "eff:$n:$c")"; done
        echo
    done <<'EOF'
compensation: open_loop / compensated
compensation under wind: wind_open_loop / wind_filtered
filter under wind: wind_unfiltered / wind_filtered
damper: wind_filtered / damper
EOF
} >"$tmp/block.paper-effects"
# the runs' warnings: the table of results.md's "Warnings" section as it is
awk '/^## Warnings/ { on = 1; next } /^## / { on = 0 } on && /^\|/' "$dir/results.md" >"$tmp/block.paper-warnings"
[ -s "$tmp/block.paper-warnings" ] || echo "No run has a warning." >"$tmp/block.paper-warnings"
{
    echo "| configuration | command | yaw mode ω_p (rad/s) | c_d (N·m/rad) | b_d (N·m·s/rad) |"
    echo "|---|---|---:|---:|---:|"
    printf '| the robot before its damper is mounted (examples/paper.yaml uses these: %s, %s) | `cdpr tune-damper --set damper.enabled=false` | %s | %s | %s |\n' \
        "$(val yaml:stiffness)" "$(val yaml:damping)" "$(val td:bare:omega_p)" "$(val td:bare:stiffness)" "$(val td:bare:damping)"
    printf '| the default scenario: the platform carries the damper'"'"'s 50 kg | `cdpr tune-damper` | %s | %s | %s |\n' \
        "$(val td:default:omega_p)" "$(val td:default:stiffness)" "$(val td:default:damping)"
} >"$tmp/block.tune-damper"

# ---- the analyses' worked example on the paper robot (docs/analyses.md) ----
an=$tmp/an
mkdir -p "$an"
jnum() { grep -o "\"$1\": [-0-9.e+]*" "$2" | head -1 | sed 's/.*: //'; }
jarr() { grep -o "\"$1\": \[[^]]*\]" "$2" | head -1 | sed 's/.*\[//; s/\]//'; }
"$cdpr" statics --pose 0,0,4,0,0,0 --json >"$an/st0.json" || { echo "update-docs.sh: cdpr statics failed" >&2; exit 1; }
jarr tensions "$an/st0.json" | awk -F, -v cm="$(jnum capacity_margin "$an/st0.json")" -v r="$(jnum rank "$an/st0.json")" \
    '{ printf "an:st:upper\t%.2f\nan:st:lower\t%.0f\nan:st:cm\t%.1f\nan:st:rank\t%d\n", $1, $5, cm, r }' >>"$tmp/values"
{
    echo "| method | status | T1 | T2 | T3 | T4 | T5 | T6 | T7 | T8 | smallest margin (N) | \|Jᵀf + w\| (N) |"
    echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    for m in closed-form improved-closed-form min-norm closest barycentre; do
        "$cdpr" statics --pose 3,-2,4,0,0,0 --method $m --json >"$an/st.json" || { echo "update-docs.sh: cdpr statics --method $m failed" >&2; exit 1; }
        st=$(grep -o '"status": "[a-z-]*"' "$an/st.json" | sed 's/.*: "//; s/"//')
        if [ "$st" = ok ]; then
            jarr tensions "$an/st.json" | awk -F, -v m="$m" -v s="$st" -v mm="$(jnum min_margin "$an/st.json")" -v r="$(jnum residual "$an/st.json")" \
                '{ printf "| %s | %s |", m, s; for (i = 1; i <= NF; ++i) printf " %.1f |", $i; printf " %.1f | %.0e |\n", mm, r }'
        else
            printf '| %s | %s |%s – | – |\n' "$m" "$st" "$(printf ' – |%.0s' 1 2 3 4 5 6 7 8)"
        fi
    done
} >"$tmp/block.analyses-methods"
"$cdpr" modes --json >"$an/modes.json" || { echo "update-docs.sh: cdpr modes failed" >&2; exit 1; }
{
    echo "| mode | f_n (Hz) | damping ratio ζ | dominant coordinate |"
    echo "|---:|---:|---:|---|"
    awk '/"frequency_hz":/ { f = $2 + 0 } /"damping_ratio":/ { z = $2 + 0 }
         /"dominant":/ { d = $2; gsub(/[",]/, "", d); printf "| %d | %.3f | %.4f | %s |\n", ++n, f, z, d }' "$an/modes.json"
} >"$tmp/block.analyses-modes"
awk '/"frequency_hz":/ { f = $2 + 0 } /"dominant": "yaw"/ { printf "an:td:yaw\t%.3f\n", f; exit }' "$an/modes.json" >>"$tmp/values"
"$cdpr" ik --pose 1.5,-2,5,2,-1,4 --json >"$an/ik.json" 2>/dev/null || { echo "update-docs.sh: cdpr ik failed" >&2; exit 1; }
"$cdpr" fk --lengths "$(grep -o '"length": [-0-9.e+]*' "$an/ik.json" | sed 's/.*: //' | paste -sd, -)" --json >"$an/fk.json" ||
    { echo "update-docs.sh: cdpr fk failed" >&2; exit 1; }
awk -v p="$(jarr pose "$an/fk.json")" -v it="$(jnum iterations "$an/fk.json")" -v s="$(jnum sigma_min "$an/fk.json")" 'BEGIN {
    split(p, v, ","); d2r = 3.14159265358979323846 / 180; e[1] = 1.5; e[2] = -2; e[3] = 5; e[4] = 2 * d2r; e[5] = -d2r; e[6] = 4 * d2r
    for (k = 1; k <= 6; ++k) { d = v[k] - e[k]; if (d < 0) d = -d; if (d > m) m = d }
    printf "an:fk:iterations\t%d\nan:fk:sigma\t%.3f\nan:fk:error\t%s\n", it, s, m < 1e-12 ? "below 1e-12" : sprintf("%.1e", m) }' >>"$tmp/values"
"$cdpr" workspace --step 1 -o "$an/ws" >"$an/ws.out" 2>&1 || { cat "$an/ws.out" >&2; echo "update-docs.sh: cdpr workspace failed" >&2; exit 1; }
awk '/^  "(rigid|compliant|estimator|interference_free)": \{/ { c = $1; gsub(/[":]/, "", c) }
     c != "" && /"points":/ { v = $2; sub(/,$/, "", v); printf "an:ws:%s:points\t%d\n", c, v }
     c != "" && /"surface":/ { v = $2; sub(/,$/, "", v); printf "an:ws:%s:surface\t%.0f\n", c, v; c = "" }
     /"poses":/ { v = $2; sub(/,$/, "", v); printf "an:ws:poses\t%d\n", v }
     /"max_reached_z_error":/ { v = $2; sub(/,$/, "", v); printf "an:ws:zerr\t%.0f\n", v * 1e3 }' "$an/ws/workspace.json" >>"$tmp/values"
{
    echo "| workspace (1 m grid, $(val an:ws:poses) poses, zero rotation) | poses = m³ | surface (m²) |"
    echo "|---|---:|---:|"
    for c in rigid:"rigid towers (wrench-feasible)" compliant:"compliant towers (reached pose's tensions within bounds)" \
             estimator:"the estimator's (lower cables taut, ≤ 1 mm/N)" interference_free:"no cable contact"; do
        printf '| %s | %s | %s |\n' "${c#*:}" "$(val "an:ws:${c%%:*}:points")" "$(val "an:ws:${c%%:*}:surface")"
    done
} >"$tmp/block.analyses-workspace"

# ---- what sag does to the paper robot (docs/model.md): DIR's open_loop and compensated against the same runs
# with sagging cables, with and without the sag-aware estimator (scripts/sag-paper.sh) ----
bash "$root/scripts/sag-paper.sh" "$cdpr" "$dir" "$tmp/sag" || { echo "update-docs.sh: scripts/sag-paper.sh failed" >&2; exit 1; }
cp "$tmp/sag/block.sag-paper" "$tmp/block.sag-paper"
cat "$tmp/sag/values" >>"$tmp/values"
# ---- where sag enters a large robot's static error budget (docs/model.md): scripts/sag-budget.py ----
python3 "$root/scripts/sag-budget.py" "$cdpr" "$tmp/sagb" || { echo "update-docs.sh: scripts/sag-budget.py failed" >&2; exit 1; }
cp "$tmp/sagb/block.sag-budget" "$tmp/block.sag-budget"
cat "$tmp/sagb/values" >>"$tmp/values"

# ---- the paper robot with pulleys (docs/model.md, "Pulleys"): examples/pulleys.yaml against examples/paper.yaml in
# the same configuration (open loop, no damper, no wind): the block `pulleys` and pul:KEY (kzz_drop, fz_drop: %
# softer; lower_min_point, lower_min_pulley: the lowest lower tension, N; asym_rec: the stiffness's asymmetry under
# reciprocal with pulleys) ----
pul=$tmp/pul
mkdir -p "$pul"
open_paper=(--set control.enabled=false --set wind.enabled=false --set damper.enabled=false --set filter.enabled=false)
"$cdpr" run "$root/examples/paper.yaml" --quiet -o "$pul/point" "${open_paper[@]}" >/dev/null 2>&1 ||
    { echo "update-docs.sh: cdpr run examples/paper.yaml (open loop) failed" >&2; exit 1; }
"$cdpr" run "$root/examples/pulleys.yaml" --quiet -o "$pul/pulley" >/dev/null 2>&1 ||
    { echo "update-docs.sh: cdpr run examples/pulleys.yaml failed" >&2; exit 1; }
for c in paper reciprocal; do
    "$cdpr" modes "$root/examples/paper.yaml" --json --set damper.enabled=false --set robot.tower_coupling=$c \
        >"$pul/point-$c.json" || { echo "update-docs.sh: cdpr modes examples/paper.yaml failed" >&2; exit 1; }
    "$cdpr" modes "$root/examples/pulleys.yaml" --json --set robot.tower_coupling=$c >"$pul/pulley-$c.json" ||
        { echo "update-docs.sh: cdpr modes examples/pulleys.yaml failed" >&2; exit 1; }
done
python3 - "$pul" "$tmp/block.pulleys" >>"$tmp/values" <<'PY' || { echo "update-docs.sh: the pulley table failed" >&2; exit 1; }
import json, sys
d, block = sys.argv[1], sys.argv[2]
def g3(v):
    a = abs(v)
    s = "%.0f" % v if a >= 99.95 else ("%.1f" % v if a >= 9.995 else "%#.3g" % v)
    return s.rstrip(".")
def n0(v): return "{:,.0f}".format(v)
col = {}
for k in ("point", "pulley"):
    m = {c: json.load(open("%s/%s-%s.json" % (d, k, c))) for c in ("paper", "reciprocal")}
    s = json.load(open("%s/%s/summary.json" % (d, k)))
    t = s["tensions"]
    up = [t["cable%d" % i] for i in range(1, 5)]
    lo = [t["cable%d" % i] for i in range(5, 9)]
    fz = next(x["frequency_hz"] for x in m["paper"]["modes"] if x["dominant"] == "z")
    col[k] = {
        "rest": "%.2f / %.2f" % (m["paper"]["rest_lengths"][0], m["paper"]["rest_lengths"][4]),
        "sag_paper": 1e3 * (m["paper"]["target"][2] - m["paper"]["pose"][2]),
        "sag_rec": 1e3 * (m["reciprocal"]["target"][2] - m["reciprocal"]["pose"][2]),
        "kzz": m["paper"]["stiffness"][2][2] / 1e3, "fz": fz,
        "ez": "%s / %s" % (g3(1e3 * s["errors"]["ez"]["rms"]), g3(1e3 * s["errors"]["ez"]["max_abs"])),
        "up": "%s–%s" % (n0(min(x["min"] for x in up)), n0(max(x["max"] for x in up))),
        "lo": "%s–%s" % (n0(min(x["min"] for x in lo)), n0(max(x["max"] for x in lo))),
        "lomin": min(x["min"] for x in lo),
        "defl": 1e3 * max(s["tower_deflection_max"].values()),
        "asym_rec": m["reciprocal"]["stiffness_asymmetry"],
    }
rows = [("rest length at the start, upper / lower (m)", lambda c: c["rest"]),
        ("sag at the start, `paper` coupling (mm)", lambda c: g3(c["sag_paper"])),
        ("sag at the start, `reciprocal` (mm)", lambda c: g3(c["sag_rec"])),
        ("vertical stiffness K_zz, `paper` (kN/m)", lambda c: g3(c["kzz"])),
        ("vertical mode, `paper` (Hz)", lambda c: g3(c["fz"])),
        ("e_z on the lemniscate, RMS / peak (mm)", lambda c: c["ez"]),
        ("upper tensions on the lemniscate (N)", lambda c: c["up"]),
        ("lower tensions on the lemniscate (N)", lambda c: c["lo"]),
        ("largest tower deflection (mm)", lambda c: g3(c["defl"]))]
with open(block, "w") as f:
    f.write("| | point anchors | pulleys |\n|---|---:|---:|\n")
    for name, fn in rows:
        f.write("| %s | %s | %s |\n" % (name, fn(col["point"]), fn(col["pulley"])))
p, q = col["point"], col["pulley"]
print("pul:kzz_drop\t%.0f" % (100 * (1 - q["kzz"] / p["kzz"])))
print("pul:fz_drop\t%.0f" % (100 * (1 - q["fz"] / p["fz"])))
print("pul:lower_min_point\t%.0f" % p["lomin"])
print("pul:lower_min_pulley\t%.0f" % q["lomin"])
print("pul:asym_rec\t%.2g" % q["asym_rec"])
PY

# ---- rewrite the docs (into $tmp/new/, then compare or copy) ----
status=0
docs=("$root/README.md" "$root"/docs/*.md "$root/examples/paper.yaml") # the scenario: numbers in its comments
for doc in "${docs[@]}"; do
    rel=${doc#"$root"/}
    mkdir -p "$tmp/new/$(dirname "$rel")"
    awk -v tmp="$tmp" -v rel="$rel" '
    BEGIN { while ((getline line < (tmp "/values")) > 0) { split(line, a, "\t"); v[a[1]] = a[2] } }
    function inline(s,    out, i, j, k, rest) {
        out = ""
        while ((i = index(s, "<!--gen:")) > 0) {
            rest = substr(s, i + 8); j = index(rest, "-->"); k = index(rest, "<!--/gen-->")
            if (j == 0 || k == 0 || k < j) break
            key = substr(rest, 1, j - 1)
            if (!(key in v)) { printf "update-docs.sh: %s: unknown key %s\n", rel, key > "/dev/stderr"; bad = 1 }
            out = out substr(s, 1, i - 1) "<!--gen:" key "-->" (key in v ? v[key] : substr(rest, j + 3, k - j - 3)) "<!--/gen-->"
            s = substr(rest, k + 11)
        }
        return out s
    }
    skipping { if ($0 ~ "^<!-- end generated: " name " -->") { print; skipping = 0 }; next }
    /^<!-- begin generated: [a-z-]+ / {
        print; name = $4; f = tmp "/block." name
        if ((getline line < f) <= 0) { printf "update-docs.sh: %s: unknown block %s\n", rel, name > "/dev/stderr"; bad = 1 }
        else { print line; while ((getline line < f) > 0) print line }
        close(f); skipping = 1; next
    }
    { print inline($0) }
    END { if (skipping) { printf "update-docs.sh: %s: block %s not closed\n", rel, name > "/dev/stderr"; bad = 1 } exit bad }
    ' "$doc" >"$tmp/new/$rel" || status=1
    if ! cmp -s "$doc" "$tmp/new/$rel"; then
        if [ $check -eq 1 ]; then
            echo "update-docs.sh: $rel differs from what the tool gives:"
            diff -u "$doc" "$tmp/new/$rel" | sed -n '3,$p' | grep '^[-+]' | head -40 || true
            status=1
        else
            cp "$tmp/new/$rel" "$doc"
            echo "updated $rel"
        fi
    fi
done

# examples/paper.yaml's damper must be the Den Hartog optimum it claims to be (the first row above)
if [ "$(val yaml:stiffness | awk '{ printf "%.1f", $1 }')" != "$(val td:bare:stiffness)" ] ||
   [ "$(val yaml:damping | awk '{ printf "%.2f", $1 }')" != "$(val td:bare:damping)" ]; then
    echo "update-docs.sh: examples/paper.yaml's damper ($(val yaml:stiffness), $(val yaml:damping)) is not the Den Hartog" \
         "optimum $(val td:bare:stiffness), $(val td:bare:damping) of \`cdpr tune-damper --set damper.enabled=false\`:" \
         "re-tune it (this script does not change the scenario)"
    status=1
fi

# ---- figures ----
for k in 01 02 03 04 05 06 07 08 09 10 11; do
    src=$dir/fig$k.png
    [ -s "$src" ] || { echo "update-docs.sh: $src missing (was the paper run complete?)"; status=1; continue; }
    [ $check -eq 1 ] && continue
    cmp -s "$src" "$root/docs/figures/fig$k.png" || { cp "$src" "$root/docs/figures/fig$k.png"; echo "updated docs/figures/fig$k.png"; }
done
for f in "$an/ws/slice_z4.000:workspace_slice_z4" "$an/ws/cloud:workspace_cloud" "$tmp/sag/sag_paper:sag_paper"; do
    src=${f%%:*}.png
    [ -s "$src" ] || { echo "update-docs.sh: $src missing (no gnuplot?)"; status=1; continue; }
    [ $check -eq 1 ] && continue
    cmp -s "$src" "$root/docs/figures/${f#*:}.png" || { cp "$src" "$root/docs/figures/${f#*:}.png"; echo "updated docs/figures/${f#*:}.png"; }
done
exit $status
