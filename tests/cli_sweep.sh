#!/bin/bash
# cli_sweep.sh CDPR SRC — `cdpr sweep`: the minimal study file of docs/sweep.md works as written; runs.csv's
# columns and run order (full factorial, the last key fastest); each run's figures equal those of
# `cdpr run` with the same overrides; the table is the same bytes for -j 1 and -j 2 and after resuming;
# resuming skips recorded runs and redoes missing ones; an interrupted study keeps its records; ranges,
# cases, replicate seeds and random draws (Latin hypercube strata, normal quantiles) as documented; failed
# and invalid runs are recorded without stopping the study; per-run outputs only where asked; bad study
# files are refused with file:line:col messages and exit 2; folders of another study are refused.
set -u
CDPR=$1
SRC=$2
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$SRC" || exit 1

# 1. the minimal study file, as written in docs/sweep.md (the scenario path is relative to the working directory)
cat >"$T/minimal.yaml" <<'EOF'
scenario: examples/paper.yaml     # optional: the embedded scenario when absent
set: {simulation.duration: 20}    # optional: fixed overrides, as --set
vary:                             # full factorial over the lists, the last key fastest
  wind.seed: [1, 2, 3]
  control.enabled: [false, true]
EOF
"$CDPR" sweep "$T/minimal.yaml" -o "$T/min2" -j 2 >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 0 ] || fail "minimal study: exit $rc: $(head -3 "$T/err")"
csv=$T/min2/runs.csv
want="run,wind.seed,control.enabled,status,ex_rms,ex_max,ey_rms,ey_max,ez_rms,ez_max,eroll_rms,eroll_max,epitch_rms,epitch_max,eyaw_rms,eyaw_max,ez_est_error_rms,ez_est_error_max,"
case "$(head -1 "$csv")" in "$want"*) ;; *) fail "minimal study: header is $(head -1 "$csv")" ;; esac
order=$(cut -d, -f1-4 "$csv" | tail -n +2 | tr '\n' ' ')
[ "$order" = "0,1,false,complete 1,1,true,complete 2,2,false,complete 3,2,true,complete 4,3,false,complete 5,3,true,complete " ] ||
    fail "minimal study: runs in order $order"
grep -q "wall\|time" <(head -1 "$csv") && fail "runs.csv holds a timing column: $(head -1 "$csv")"

# 2. a run's figures are those of `cdpr run` with the same overrides (computed apart, compared as numbers)
"$CDPR" run examples/paper.yaml -o "$T/single" --quiet --set simulation.duration=20 --set wind.seed=2 \
    --set control.enabled=true >/dev/null 2>"$T/err" || fail "cdpr run for the comparison: $(head -3 "$T/err")"
python3 - "$csv" "$T/single/summary.json" <<'EOF' || fail "run 3 of the study differs from cdpr run with its overrides"
import csv, json, sys
row = list(csv.DictReader(open(sys.argv[1])))[3]
s = json.load(open(sys.argv[2]))
bad = []
for k, v in s["errors"].items():
    for a, b in (("rms", "_rms"), ("max_abs", "_max")):
        if float(row[k + b]) != v[a]: bad.append((k + b, row[k + b], v[a]))
tmin = min(c["min"] for c in s["tensions"].values()); tmax = max(c["max"] for c in s["tensions"].values())
if float(row["tension_min"]) != tmin or float(row["tension_max"]) != tmax: bad.append(("tension", row["tension_min"], tmin))
if float(row["deflection_max"]) != max(s["tower_deflection_max"].values()): bad.append(("deflection_max",))
if int(row["rhs_evals"]) != s["solver"]["rhs_evals"]: bad.append(("rhs_evals",))
# the same warnings, the pre-flight's included (the paper robot's crossing cables: at least one)
if int(row["warnings"]) != len(s["warnings"]) or len(s["warnings"]) < 1: bad.append(("warnings", row["warnings"], len(s["warnings"])))
if bad: print(bad); sys.exit(1)
EOF

# 3. the same bytes with one worker; resuming skips every recorded run and rewrites the same table
"$CDPR" sweep "$T/minimal.yaml" -o "$T/min1" -j 1 --quiet >/dev/null 2>"$T/err" || fail "-j 1: $(head -3 "$T/err")"
cmp -s "$csv" "$T/min1/runs.csv" || fail "runs.csv differs between -j 1 and -j 2"
stamp() { stat -c '%n %Y %i' "$1"/runs/*.json; }
before=$(stamp "$T/min2")
sleep 1
"$CDPR" sweep "$T/minimal.yaml" -o "$T/min2" --quiet >/dev/null 2>"$T/err" || fail "resume: $(head -3 "$T/err")"
[ "$before" = "$(stamp "$T/min2")" ] || fail "resume rewrote records of runs already complete"
cmp -s "$csv" "$T/min1/runs.csv" || fail "runs.csv changed on resume"
rm "$T/min2/runs/00004.json"
"$CDPR" sweep "$T/minimal.yaml" -o "$T/min2" -j 2 --quiet >/dev/null 2>"$T/err" || fail "resume of one run: $(head -3 "$T/err")"
[ "$(stamp "$T/min2" | grep -v 00004)" = "$(echo "$before" | grep -v 00004)" ] || fail "resume of one run redid others"
[ -f "$T/min2/runs/00004.json" ] || fail "resume did not redo the missing run"
cmp -s "$csv" "$T/min1/runs.csv" || fail "runs.csv differs after redoing one run"
python3 - "$T/min2/study.json" <<'EOF' || fail "study.json: statistics or timing block wrong"
import json, sys, csv, statistics
s = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[1].replace("study.json", "runs.csv"))))
assert s["runs"] == 6 and s["status"]["complete"] == 6, s["status"]
ez = sorted(float(r["ez_rms"]) for r in rows)
m = s["metrics"]["ez_rms"]
assert m["n"] == 6 and abs(m["mean"] - statistics.mean(ez)) <= 1e-15 * abs(m["mean"]), m
assert abs(m["std"] - statistics.stdev(ez)) <= 1e-12 * m["std"], (m["std"], statistics.stdev(ez))
assert m["min"] == ez[0] and m["max"] == ez[-1]
assert abs(m["median"] - (ez[2] + ez[3]) / 2) <= 1e-15 * m["median"]
assert abs(m["p25"] - (ez[1] + 0.25 * (ez[2] - ez[1]))) <= 1e-15 * m["p25"]  # (n-1) p = 1.25
t = s["timing"]
assert t["runs_computed"] == 1 and t["wall_time_s"] > 0 and t["real_time_factor"]["n"] == 6, t
EOF

# 4. interrupted: the records written so far stay, no table, no attempt marker; the same command finishes
cat >"$T/long.yaml" <<'EOF'
set: {simulation.duration: 100, wind.enabled: false, damper.enabled: false}
vary:
  trajectory.max_speed: {from: 0.1, to: 0.15, count: 6}
EOF
"$CDPR" sweep "$T/long.yaml" -o "$T/int" -j 1 --quiet >/dev/null 2>"$T/err" &
pid=$!
for _ in $(seq 600); do [ -f "$T/int/runs/00000.json" ] && break; sleep 0.1; done
kill -TERM $pid # (a shell's background job ignores SIGINT)
wait $pid
rc=$?
[ $rc -eq 143 ] || fail "interrupted study: exit $rc, expected 143"
grep -q "run the same command again to resume" "$T/err" || fail "interrupted study: no resume hint: $(cat "$T/err")"
[ -f "$T/int/runs.csv" ] && fail "interrupted study left a runs.csv"
n=$(ls "$T/int/runs/" | grep -c '\.json$')
[ "$n" -ge 1 ] && [ "$n" -lt 6 ] || fail "interrupted study: $n records"
ls "$T/int/runs/" | grep -q '\.start$' && fail "interrupted study left attempt markers: $(ls "$T/int/runs")"
"$CDPR" sweep "$T/long.yaml" -o "$T/int" -j 2 --quiet >/dev/null 2>"$T/err" || fail "resumed study: $(head -3 "$T/err")"
[ "$(($(wc -l <"$T/int/runs.csv") - 1))" -eq 6 ] || fail "resumed study: runs.csv has not 6 rows"
cut -d, -f2 "$T/int/runs.csv" | tr '\n' ' ' | grep -q '^trajectory.max_speed 0.1 0.11 0.12 0.13 0.14 0.15 $' ||
    fail "range with count: values $(cut -d, -f2 "$T/int/runs.csv" | tr '\n' ' ')"

# 5. cases, a stepped range and paired replicate seeds: the order and the values (dry run)
cat >"$T/grid.yaml" <<'EOF'
set: {simulation.duration: 1}
seed: 7
cases:
  - {name: open loop, set: {control.enabled: false}}
  - {name: "closed, loop", set: {control.enabled: true}}
vary:
  trajectory.max_speed: {from: 0.1, to: 0.3, step: 0.1}
replicates: {count: 2, seeds: [wind.seed, sensors.seed]}
EOF
"$CDPR" sweep "$T/grid.yaml" --dry-run -o "$T/none" >"$T/dry" 2>"$T/err" || fail "dry run: $(head -3 "$T/err")"
[ "$(head -1 "$T/dry")" = "run,case,trajectory.max_speed,wind.seed,sensors.seed,recorded" ] || fail "dry run header: $(head -1 "$T/dry")"
[ "$(($(wc -l <"$T/dry") - 1))" -eq 12 ] || fail "dry run: $(($(wc -l <"$T/dry") - 1)) runs, expected 2 x 3 x 2"
python3 - "$T/dry" <<'EOF' || fail "dry run: order, values or seeds wrong"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
want = [(c, v) for c in ("open loop", "closed, loop") for v in ("0.1", "0.2", "0.3") for r in (0, 1)]
assert [(r["case"], r["trajectory.max_speed"]) for r in rows] == want, [(r["case"], r["trajectory.max_speed"]) for r in rows]
# paired: replicate r has the same seeds in every cell; the two replicates and the two keys differ
for r in rows: assert r["recorded"] == "no"
s0 = {(r["wind.seed"], r["sensors.seed"]) for i, r in enumerate(rows) if i % 2 == 0}
s1 = {(r["wind.seed"], r["sensors.seed"]) for i, r in enumerate(rows) if i % 2 == 1}
assert len(s0) == 1 and len(s1) == 1 and s0 != s1, (s0, s1)
(w, s), = s0
assert w != s and 0 <= int(w) < 2**48
EOF
grep -q "12 runs (6 cells x 2)" "$T/err" || fail "dry run summary: $(cat "$T/err")"

# 6. random draws: Latin hypercube puts one draw in each of the N strata; normal draws follow the quantiles
cat >"$T/lhs.yaml" <<'EOF'
seed: 3
vary:
  trajectory.max_speed: {uniform: [0.1, 0.2]}
  robot.damping.linear: {normal: [10, 2]}
  robot.damping.angular: {log_uniform: [1, 100]}
samples: 40
sampling: latin
EOF
"$CDPR" sweep "$T/lhs.yaml" --dry-run >"$T/lhs" 2>"$T/err" || fail "lhs dry run: $(head -3 "$T/err")"
python3 - "$T/lhs" <<'EOF' || fail "Latin hypercube draws wrong"
import csv, sys, math
from statistics import NormalDist
rows = list(csv.DictReader(open(sys.argv[1])))
n = len(rows); assert n == 40
u = sorted(int((float(r["trajectory.max_speed"]) - 0.1) / 0.1 * n) for r in rows)
assert u == list(range(n)), u
z = sorted(NormalDist().cdf((float(r["robot.damping.linear"]) - 10) / 2) for r in rows)
assert [int(v * n) for v in z] == list(range(n)), z
g = sorted(int(math.log(float(r["robot.damping.angular"])) / math.log(100) * n) for r in rows)
assert g == list(range(n)), g
EOF
"$CDPR" sweep "$T/lhs.yaml" --dry-run >"$T/lhs2" 2>/dev/null
cmp -s "$T/lhs" "$T/lhs2" || fail "the same study drew different values"
sed 's/seed: 3/seed: 4/' "$T/lhs.yaml" >"$T/lhs4.yaml"
"$CDPR" sweep "$T/lhs4.yaml" --dry-run >"$T/lhs4" 2>/dev/null
cmp -s "$T/lhs" "$T/lhs4" && fail "another study seed drew the same values"

# 7. failed and invalid runs are recorded, the study goes on; per-run outputs only for the first K. The
#    unstable case is cli_errors.sh's numerical failure (a vertical gain of 1000, nothing limiting it); the
#    scenario path is relative to the study file's folder
mkdir -p "$T/a/b" "$T/examples" && cp examples/paper.yaml "$T/examples/"
cat >"$T/a/b/mixed.yaml" <<'EOF'
scenario: ../../examples/paper.yaml
set: {simulation.duration: 3, wind.duration: 1}
cases:
  - {name: fine, set: {}}
  - name: unstable
    set:
      control.vertical_pid: {kp: 1000, out_min: 0, out_max: 0, rate_max: 0}
      control.winch: {tau: 0, speed_max: 0}
  - {name: too fast, set: {simulation.initial_state: {pose: [0, 0, 4, 0, 0, 0], twist: [1e300, 0, 0, 0, 0, 0]}}}
per_run: full
per_run_first: 2
EOF
"$CDPR" sweep "$T/a/b/mixed.yaml" -o "$T/mixed" --quiet >/dev/null 2>"$T/err" || fail "mixed study: exit $?: $(head -3 "$T/err")"
python3 - "$T/mixed/runs.csv" <<'EOF' || fail "mixed study: $(cat "$T/mixed/runs.csv")"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["status"] for r in rows] == ["complete", "failed", "invalid"], [r["status"] for r in rows]
assert [r["case"] for r in rows] == ["fine", "unstable", "too fast"]
assert rows[1]["message"].startswith("t = ") and "integrator failed" in rows[1]["message"], rows[1]["message"]
assert rows[2]["message"].startswith("simulation.initial_state.twist"), rows[2]["message"]
assert rows[0]["ez_rms"] != "" and rows[1]["ez_rms"] == "" and rows[2]["ez_rms"] == ""
EOF
[ -f "$T/mixed/runs/00000/timeseries.csv" ] && [ -f "$T/mixed/runs/00000/summary.json" ] || fail "per_run full: run 0 has no outputs"
[ -f "$T/mixed/runs/00001/error.txt" ] && [ ! -e "$T/mixed/runs/00001/summary.json" ] || fail "per_run full: the failed run's folder"
[ -e "$T/mixed/runs/00002" ] && fail "per_run_first 2: run 2 kept outputs"

# 8. a folder of another study is refused (and --restart takes it); a foreign non-empty folder is refused
"$CDPR" sweep "$T/grid.yaml" -o "$T/min2" --quiet >/dev/null 2>"$T/err"
[ $? -eq 2 ] && grep -q "another study" "$T/err" || fail "another study's folder accepted: $(cat "$T/err")"
mkdir "$T/foreign" && echo x >"$T/foreign/notes.txt"
"$CDPR" sweep "$T/grid.yaml" -o "$T/foreign" --quiet >/dev/null 2>"$T/err"
[ $? -eq 2 ] || fail "a foreign non-empty folder accepted"
[ -f "$T/foreign/notes.txt" ] || fail "a foreign folder lost a file"

# 9. bad study files: every problem at its place, exit 2, nothing run
cat >"$T/bad.yaml" <<'EOF'
set: {simulation.duration: -20, wind.bogus: 3}
vary:
  wind.seed: [1, -2, 3]
  control.enabled: [false, maybe]
  x: {from: 1, to: 0, step: 1}
samples: 0
colour: red
EOF
"$CDPR" sweep "$T/bad.yaml" -o "$T/bad" >/dev/null 2>"$T/err"
[ $? -eq 2 ] || fail "bad study: exit status not 2"
for w in "bad.yaml:7:1: unknown key 'colour'" "bad.yaml:5:29: vary.x: step 1 never goes from 1 to 0" \
    "bad.yaml:6:10: samples: expected a whole number"; do
    grep -qF "$w" "$T/err" || fail "bad study: no '$w' in: $(cat "$T/err")"
done
sed -i '5,7d' "$T/bad.yaml"
"$CDPR" sweep "$T/bad.yaml" -o "$T/bad" >/dev/null 2>"$T/err"
[ $? -eq 2 ] || fail "bad values: exit status not 2"
for w in "bad.yaml:1:28: simulation.duration: must be" "bad.yaml:1:33: wind.bogus: unknown key 'bogus'" \
    "bad.yaml:4:28: control.enabled: expected true or false, got 'maybe' (run 1)" \
    "bad.yaml:3:18: wind.seed: expected an unsigned integer below 2^64, got '-2' (run 2)"; do
    grep -qF "$w" "$T/err" || fail "bad values: no '$w' in: $(cat "$T/err")"
done
[ -e "$T/bad" ] && fail "a bad study created its folder"
printf 'vary:\n  wind.seed: [1]\nvary: {}\n' >"$T/dup.yaml"
"$CDPR" sweep "$T/dup.yaml" >/dev/null 2>"$T/err"
grep -qF "dup.yaml:3:1: duplicate key 'vary'" "$T/err" || fail "duplicate key: $(cat "$T/err")"
printf 'vary: {wind.seed: [1, &a 2, *a]}\n' >"$T/alias.yaml"
"$CDPR" sweep "$T/alias.yaml" >/dev/null 2>"$T/err"
[ $? -eq 2 ] || fail "an alias in a study accepted"
"$CDPR" sweep "$T/nothing.yaml" >/dev/null 2>"$T/err"
[ $? -eq 2 ] && grep -q "nothing.yaml: cannot read" "$T/err" || fail "missing study file: $(cat "$T/err")"
"$CDPR" sweep "$T/grid.yaml" -j 0 >/dev/null 2>"$T/err"
[ $? -eq 2 ] && grep -q "cdpr sweep: -j: expected" "$T/err" || fail "-j 0 accepted: $(cat "$T/err")"

[ $fails -eq 0 ] && echo "cli_sweep: all passed"
exit $((fails > 0))
