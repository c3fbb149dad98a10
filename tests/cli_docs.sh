#!/bin/bash
# cli_docs.sh CDPR SRC — the docs say what the tool does:
#  - every number that scripts/update-docs.sh writes (README's and docs/paper.md's results tables,
#    the effect ratios and numbers in the prose, the tune-damper table, the paper trajectory's
#    times) is what a fresh `cdpr paper` and `cdpr tune-damper` give, and the check does fail on
#    a changed number;
#  - examples/robot-only.yaml is the robot of examples/paper.yaml with rigid towers (their
#    resolved robots compared key by key) and runs the paper's path as its header says;
#  - README.md shows every command of `cdpr --help`; docs/scenario.md's sections table lists every
#    section of `cdpr schema`; the closed-loop limit it states is the one the headers and the
#    loader enforce; the .clang-format that CONVENTIONS.md names exists and clang-format reads it.
set -u
CDPR=$1
SRC=$2
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
die() { echo "FAIL: $*"; exit 1; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

# ---- generated numbers ----
"$CDPR" paper --no-run-plots -o "$T/paper" --quiet >/dev/null 2>"$T/paper.err" || { cat "$T/paper.err"; die "cdpr paper exited $?"; }
bash "$SRC/scripts/update-docs.sh" --check --cdpr "$CDPR" "$T/paper" >"$T/check.out" 2>&1 ||
    { cat "$T/check.out"; fail "the docs are not what the tool gives: run build/cdpr paper --no-run-plots -o out/paper && scripts/update-docs.sh out/paper"; }
# the check can fail: a copy of the docs with one number changed
mkdir -p "$T/copy/docs/figures" "$T/copy/scripts" "$T/copy/examples"
cp "$SRC/README.md" "$T/copy/" && cp "$SRC"/docs/*.md "$T/copy/docs/" &&
    cp "$SRC/scripts/update-docs.sh" "$SRC/scripts/sag-paper.sh" "$SRC/scripts/sag-budget.py" "$T/copy/scripts/" &&
    cp "$SRC/examples/paper.yaml" "$SRC/examples/pulleys.yaml" "$T/copy/examples/"
sed -i 's/<!--gen:eff:1:ez-->[^<]*<!--\/gen-->/<!--gen:eff:1:ez-->99.9<!--\/gen-->/' "$T/copy/README.md"
grep -q '<!--gen:eff:1:ez-->99.9' "$T/copy/README.md" || fail "README.md has no generated eff:1:ez to change"
bash "$T/copy/scripts/update-docs.sh" --check --cdpr "$CDPR" "$T/paper" >"$T/check2.out" 2>&1
rc=$?
[ $rc -eq 1 ] && grep -q "README.md differs" "$T/check2.out" || fail "a changed README number was not caught (exit $rc)"
# and a results table row removed from the README is caught too
sed -i '/^| no compensation |/d' "$T/copy/README.md"
bash "$T/copy/scripts/update-docs.sh" "$T/paper" --cdpr "$CDPR" >/dev/null 2>&1 || true
grep -q '^| no compensation |' "$T/copy/README.md" || fail "update-docs.sh did not rewrite the README table"
grep -q '<!--gen:eff:1:ez-->99.9' "$T/copy/README.md" && fail "update-docs.sh did not rewrite a prose number"

# ---- examples/robot-only.yaml: the paper's robot with rigid towers, on the paper's path ----
robot_section() { sed -n '/^robot:/,/^[a-z]/p' "$1" | sed '$d'; }
"$CDPR" run --set simulation.duration=0.05 -o "$T/pr" --quiet >/dev/null 2>&1 || fail "cdpr run (paper robot)"
"$CDPR" run "$SRC/examples/robot-only.yaml" --set simulation.duration=0.05 -o "$T/ro" --quiet >/dev/null 2>&1 ||
    fail "cdpr run examples/robot-only.yaml"
# the towers' stiffness is the only difference: I in the paper, rigid here
diff <(robot_section "$T/pr/resolved.yaml" | grep -v '^      I: ') <(robot_section "$T/ro/resolved.yaml" | grep -v '^      rigid: true$') \
    >"$T/robot.diff" || { fail "robot-only.yaml is not the paper's robot apart from rigid towers:"; cat "$T/robot.diff"; }
[ "$(robot_section "$T/ro/resolved.yaml" | grep -c '^      rigid: true$')" -eq 4 ] || fail "robot-only.yaml: not four rigid towers"
# its header's command runs the paper's path: the same duration as the paper scenario, every cable taut
sets=$(sed -n '/^#   cdpr run examples\/robot-only.yaml/,/^# *$/p;/^#     --set/p' "$SRC/examples/robot-only.yaml" | grep -o -- '--set [^ ]*' |
    awk '{ print $2 }')
[ "$(echo "$sets" | wc -l)" -ge 5 ] || fail "robot-only.yaml's header gives no command for the paper's path"
args=()
for s in $sets; do args+=(--set "$s"); done
"$CDPR" run "$SRC/examples/robot-only.yaml" "${args[@]}" -o "$T/ro_path" --quiet >/dev/null 2>"$T/ro.err" ||
    { cat "$T/ro.err"; fail "robot-only.yaml on the paper's path exited $?"; }
want=$("$CDPR" check "$SRC/examples/paper.yaml" 2>&1 | grep -o -E '[0-9.]+ s (of trajectory|to simulate)' | awk '{ print $1 }')
got=$(tail -1 "$T/ro_path/timeseries.csv" | cut -d, -f1)
awk -v a="$got" -v b="$want" 'BEGIN { exit !(a - b < 0.05 && b - a < 0.05) }' || fail "robot-only path lasts $got s, the paper's $want s"
awk '/"tensions"/ { t = 1 } t && /"min":/ { v = $0; sub(/.*"min": */, "", v); sub(/,.*/, "", v); if (v + 0 <= 0) bad = 1 }
     t && /^  }/ { t = 0 } END { exit bad }' "$T/ro_path/summary.json" || fail "a cable of robot-only.yaml goes slack on the paper's path"

# ---- the command list, the sections table, the closed-loop limit, .clang-format ----
for c in $("$CDPR" --help | awk '/^commands:/ { on = 1; next } on && /^  [a-z]/ { print $1 } on && /^$/ { on = 0 }'); do
    grep -q "build/cdpr $c" "$SRC/README.md" || fail "README.md does not show the command '$c'"
done
grep -q 'build/cdpr --version' "$SRC/README.md" || fail "README.md does not show --version"
grep -q 'build/cdpr ik .*--json' "$SRC/README.md" || fail "README.md does not show ik --json"
for sct in $("$CDPR" schema | sed -n 's/^### `\([a-z_]*\)`.*/\1/p'); do
    grep -q "^| \`$sct\` | " "$SRC/docs/scenario.md" || fail "docs/scenario.md's sections table lacks '$sct'"
done
est=$(sed -n 's/^#define CDPR_EST_MAX_CABLES \([0-9]*\).*/\1/p' "$SRC/include/cdpr/estimator.h")
low=$(sed -n 's/^#define CDPR_EST_MAX_LOWER \([0-9]*\).*/\1/p' "$SRC/include/cdpr/estimator.h")
up=$(sed -n 's/^#define CDPR_EST_MAX_UPPER \([0-9]*\).*/\1/p' "$SRC/include/cdpr/estimator.h")
grep -q "takes robots of at most $est cables, of which 3 to $low lower$" "$SRC/docs/scenario.md" &&
    grep -q "^and at most $up upper" "$SRC/docs/scenario.md" ||
    fail "docs/scenario.md does not state the closed-loop limit of the headers ($est cables, $low lower, $up upper)"
grep -q "up to $est cables ($up upper, 3 to $low lower)" "$SRC/README.md" || fail "README.md does not state the closed-loop limit"
# a robot one cable beyond the limit is refused in closed loop and accepted in open loop
awk -v n=$((est + 1)) 'BEGIN {
    print "robot:\n  towers:\n    - {base: [-10, -10, 0], height: 15, rigid: true}\n    - {base: [10, -10, 0], height: 15, rigid: true}"
    print "    - {base: [10, 10, 0], height: 15, rigid: true}\n    - {base: [-10, 10, 0], height: 15, rigid: true}"
    print "  platform: {mass: 350, shape: {type: cylinder, radius: 0.4, height: 0.5}}\n  cables:"
    for (i = 0; i < n; i++) { a = 6.283185307179586 * i / n; low = i % 2
        printf "    - {role: %s, tower: %d, height: %s, distal: [%.6f, %.6f, %s]}\n", low ? "lower" : "upper", i % 4 + 1,
               low ? "4.25" : "15", 0.4 * cos(a), 0.4 * sin(a), low ? "0.25" : "-0.25" } }' >"$T/big.yaml"
"$CDPR" check "$T/big.yaml" >/dev/null 2>&1 || fail "a $((est + 1))-cable robot is refused in open loop"
"$CDPR" check "$T/big.yaml" --set control.enabled=true >/dev/null 2>"$T/big.err"; rc=$?
[ $rc -eq 2 ] && grep -q "at most $est cables" "$T/big.err" || fail "a $((est + 1))-cable closed loop: exit $rc, $(cat "$T/big.err")"
[ -f "$SRC/.clang-format" ] || fail "CONVENTIONS.md names a .clang-format that does not exist"
if command -v clang-format >/dev/null; then
    (cd "$SRC" && clang-format --style=file --dump-config >/dev/null 2>"$T/cf.err") || fail "clang-format cannot read .clang-format: $(cat "$T/cf.err")"
fi

if [ $fails -ne 0 ]; then echo "cli_docs: $fails failure(s)"; exit 1; fi
echo "cli_docs: all checks passed"
