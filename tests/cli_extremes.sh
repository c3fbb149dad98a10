#!/bin/bash
# cli_extremes.sh CDPR SRC — the inputs that once hung, misled or blamed the wrong key get a clear answer in
# bounded time, at the key the user gave, with no NaN or infinity in the message; `cdpr check` takes --set and
# defaults to the embedded scenario; every problem of a scenario comes at once; a refused scenario leaves no
# output directory. tests/test_extremes.c tries every key; this script pins the exact messages.
set -u
CDPR=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$2" && pwd)
fails=0
checks=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T" || exit 1
cp "$SRC/examples/paper.yaml" paper.yaml

# A sanitizer build runs several times slower: its limits are five times longer.
SLOW=1
grep -q __asan_init "$CDPR" && SLOW=5

# expect RC LIMIT_S NAME REGEX CMD...: exit status RC within LIMIT_S seconds of processor time (not wall time:
# the machine may be shared; a command still running after 60 s of wall time is stopped), a line of stderr (or
# of stdout for RC 0) matching REGEX, and no "nan"/"inf" word anywhere in the output.
expect() {
    local want=$1 limit=$(($2 * SLOW)) name=$3 re=$4
    shift 4
    checks=$((checks + 1))
    local rc ms cpu
    TIMEFORMAT='%U %S'
    { time timeout $((60 * SLOW)) "$@" >"$T/out" 2>"$T/err"; } 2>"$T/time"
    rc=$?
    cpu=$(tail -1 "$T/time")
    ms=$(awk -v u="${cpu% *}" -v s="${cpu#* }" 'BEGIN { printf "%d", 1000 * (u + s) }')
    [ $rc -eq "$want" ] || { fail "$name: exit status $rc, expected $want"; head -3 "$T/err" | cut -c1-300 | sed 's/^/    /'; }
    if ! grep -qE -- "$re" "$T/out" "$T/err"; then
        fail "$name: no line matching: $re"
        head -3 "$T/err" "$T/out" | cut -c1-300 | sed 's/^/    /'
    fi
    grep -qiwE -- "-?nan|inf|infinity" "$T/out" "$T/err" && fail "$name: a NaN or infinity in: $(grep -iwE -- '-?nan|inf|infinity' "$T/out" "$T/err" | head -1)"
    [ $ms -le $((limit * 1000)) ] || fail "$name: took $ms ms of processor time (limit $limit s)"
}

# ---- the trajectory ----
expect 2 2 "radius 1e300 (once endless)" "^--set:1:21: trajectory\.radius_x: 1e\+300 m is out of range: lengths and coordinates are at most 100000 m" \
    "$CDPR" check paper.yaml --set trajectory.radius_x=1e300
expect 2 2 "radius 1e200" "^--set:1:21: trajectory\.radius_x: 1e\+200 m is out of range" "$CDPR" check paper.yaml --set trajectory.radius_x=1e200
# 1e6 to 1e15 once blamed simulation.rest_table_rate, a key never set; 1e20 printed a time of 2.7e21 s
for v in 1e+06 1e+15 1e+20; do
    expect 2 2 "radius $v" "^--set:1:21: trajectory\.radius_x: ${v/+/\\+} m is out of range" "$CDPR" check paper.yaml --set trajectory.radius_x=$v
done
grep -q "rest_table_rate" "$T/err" && fail "radius 1e20: blames the rest-length table"
# in range, but the path so long that the run's tables cannot hold it: blamed on the key given, which says why
expect 2 2 "radius 1000" "^--set:1:21: trajectory\.radius_x: with this value, simulation\.rest_table_rate: the rest-length table over the 2\.668e\+04 s of the trajectory at 50 Hz would need 1\.334e\+06 nodes for 8 cables" \
    "$CDPR" check paper.yaml --set trajectory.radius_x=1000
expect 2 2 "radius 10 km" "^--set:1:21: trajectory\.radius_x: with this value, simulation\.rest_table_rate: the rest-length table over the 2\.667e\+05 s" \
    "$CDPR" check paper.yaml --set trajectory.radius_x=1e4
# a phase of 1.8e308 once emptied the path's table (and printed a target at (-nan, -nan)): it is an angle
expect 0 2 "phase 1.8e308" "^paper\.yaml: valid: 4 towers, 8 cables, 265\.3 s to simulate" \
    "$CDPR" check paper.yaml --set trajectory.phase=1.7976931348623157e308
expect 2 2 "a thin ellipse" "^--set:1:21: trajectory\.radius_y: 1e-300 m is less than 1e-06 of radius_x \(4 m\): the closed path degenerates into a line" \
    "$CDPR" check paper.yaml --set trajectory.radius_y=1e-300

# ---- durations: the documented limit is the one enforced, at once, at the key given ----
# with wind a run once lasted at most 52,427 s (the wind record was one table): now the record is streamed
expect 0 2 "duration 1e5 with wind (once refused: the wind record's length)" "^paper\.yaml: valid: 4 towers, 8 cables, 100000\.0 s to simulate" \
    "$CDPR" check paper.yaml --set simulation.duration=100000
expect 0 2 "duration 1e7 with wind" "^paper\.yaml: valid: 4 towers, 8 cables, 10000000\.0 s to simulate" \
    "$CDPR" check paper.yaml --set simulation.duration=1e7
expect 0 2 "duration 1e7 without wind" "valid: 4 towers, 8 cables, 10000000\.0 s to simulate" \
    "$CDPR" check paper.yaml --set simulation.duration=1e7 --set wind.enabled=false
expect 2 2 "hold_end 1e7 on a duration of 0" "^--set:1:21: trajectory\.hold_end: the run would last 1\.000026e\+07 s \(the trajectory along 37\.85 m of path" \
    "$CDPR" check paper.yaml --set trajectory.hold_end=9999999 --set wind.enabled=false --set simulation.rest_table_rate=0.001
expect 2 2 "wind.cutoff_hz that makes the record too long" "^--set:1:16: wind\.cutoff_hz: a record of 600 s at cutoff_hz 1e\+06 Hz needs more than 2097152 table points" \
    "$CDPR" check paper.yaml --set wind.cutoff_hz=1e6

# ---- the robot ----
expect 2 2 "a tower 1e308 m tall (once ran 'complete' with inf)" "^--set:1:24: robot\.towers\[1\]\.height: 1e\+308 m is out of range" \
    "$CDPR" run paper.yaml -o "$T/never" --quiet --set robot.towers[1].height=1e308
[ -e "$T/never" ] && fail "tower 1e308: the refused run created its output directory"
expect 2 2 "a tower of no stiffness" "^--set:1:19: robot\.towers\[1\]\.E: the bending stiffness E I of eq\. 7 is 0 in double precision" \
    "$CDPR" check paper.yaml --set robot.towers[1].E=4.9e-324
expect 2 2 "a cable viscosity no integrator can follow" "^--set:1:21: robot\.cables\[1\]\.eta: the cables' viscous damping .* has a time constant of [0-9.e+-]+ s, faster than 1e-06 s" \
    "$CDPR" check paper.yaml --set robot.cables[1].eta=9223372036854775807
expect 2 2 "a damper spring no integrator can follow" "^--set:1:18: damper\.stiffness: the damper's vibration .* has a period / 2 pi of [0-9.e+-]+ s, faster than 1e-06 s" \
    "$CDPR" check paper.yaml --set damper.stiffness=9223372036854775807
expect 2 2 "a heavy platform (the weight overflows the cables)" "^--set:1:21: robot\.platform\.mass: with this value, robot\.cable_defaults\.force_max: the cables cannot hold the platform at the target \(0\.000, 0\.000, 4\.000\) m at t = 0\.000 s: cable 1 would carry [0-9.e+]+ N, above its force_max 2e\+04 N" \
    "$CDPR" check paper.yaml --set robot.platform.mass=1e9
expect 2 2 "a cable that is taut only at 4.6e13 m of stretch" "^--set:1:30: robot\.cables\[1\]\.activation_a: the cable would become taut at a stretch of activation_a / activation_b = 4\.61e\+13 m" \
    "$CDPR" check paper.yaml --set robot.cables[1].activation_a=9223372036854775807
expect 2 2 "inertia given over a shape" "^--set:1:24: robot\.platform\.inertia: give either inertia or shape, not both" \
    "$CDPR" check paper.yaml --set 'robot.platform.inertia=[30, 30, 28]'

# towers all at one point, a cable of zero length: said geometrically, at the key
cat >onepoint.yaml <<'EOF'
robot:
  towers:
    - {base: [0, 0, 0], height: 8, rigid: true}
    - {base: [0, 0, 0], height: 8, rigid: true}
    - {base: [0, 0, 0], height: 8, rigid: true}
  platform: {mass: 20, shape: {type: box, size: [0.6, 0.6, 0.3]}}
  cables:
    - {role: upper, tower: 1, height: 8, distal: [0, -0.3, 0.15]}
    - {role: upper, tower: 2, height: 8, distal: [0.3, 0.3, 0.15]}
    - {role: upper, tower: 3, height: 8, distal: [-0.3, 0.3, 0.15]}
trajectory: {kind: hold, center: [0, 0, 4]}
simulation: {duration: 1, pretension: {upper: 100}}
EOF
expect 2 2 "towers on one spot" "^onepoint\.yaml:4:14: robot\.towers\[2\]\.base: stands where tower 1 stands \(0\.000, 0\.000\): two towers cannot share a base" \
    "$CDPR" check onepoint.yaml
grep -q "^onepoint\.yaml:5:14: robot\.towers\[3\]\.base: stands where tower 1 stands" "$T/err" || fail "towers on one spot: tower 3 not reported"
sed 's/base: \[0, 0, 0\], height: 8, rigid: true}$/&/; 4s/\[0, 0, 0\]/[5, 0, 0]/; 5s/\[0, 0, 0\]/[10, 0, 0]/' onepoint.yaml >line.yaml
expect 2 2 "towers on one line" "^line\.yaml:5:14: robot\.towers\[3\]\.base: the 3 tower bases lie on one line: the towers' footprint, which every target must lie in, has no area" \
    "$CDPR" check line.yaml
sed '4s/\[0, 0, 0\]/[5, -3, 0]/; 5s/\[0, 0, 0\]/[0, 6, 0]/; 3s/\[0, 0, 0\]/[-5, -3, 0]/; s/center: \[0, 0, 4\]/center: [-5, -2.7, 7.85]/' onepoint.yaml >zero.yaml
expect 2 2 "a cable of zero length" "^zero\.yaml:8:39: robot\.cables\[1\]\.height: cable 1 has no length at the start: its proximal anchor \(-5\.000, -3\.000, 8\.000\) m is where its distal anchor is" \
    "$CDPR" check zero.yaml

# ---- a closed loop the robot cannot run: every problem at once ----
sed 's/role: upper/role: other/; s/simulation: {duration: 1, pretension: {upper: 100}}/simulation: {duration: 1, pretension: {other: 100}}\ncontrol: {enabled: true}/; 3s/\[0, 0, 0\]/[-5, -3, 0]/; 4s/\[0, 0, 0\]/[5, -3, 0]/; 5s/\[0, 0, 0\]/[0, 6, 0]/' onepoint.yaml >loop.yaml
expect 2 2 "closed loop on three other cables" "^loop\.yaml:13:20: control\.enabled: closed loop estimates the error from the lower cables \(III\.C\): it needs at least 3 cables with role lower; the robot has 0" \
    "$CDPR" check loop.yaml
grep -q "^loop\.yaml:13:20: control\.enabled: closed loop lifts the upper cables (III\.D): it needs at least 1 cable with role upper; the robot has none" "$T/err" ||
    fail "closed loop: the second problem is not reported with the first"

# ---- names and positions in messages ----
expect 2 2 "filter at its key, by its name" "^--set:1:33: filter\.vertical\.channel1\.cutoff: 600 Hz is not below the Nyquist frequency 500 Hz of the 1000 Hz samples" \
    "$CDPR" check paper.yaml --set filter.vertical.channel1.cutoff=600
grep -q "ch\[" "$T/err" && fail "filter: an internal name in the message"
expect 2 2 "filter: every problem of a block" "^--set:2:32: filter\.attitude\.channel2\.order: must be 1 to 8 \(got 9\)" \
    "$CDPR" check paper.yaml --set filter.attitude.channel1.cutoff=-1 --set filter.attitude.channel2.order=9
grep -q "^--set:1:33: filter\.attitude\.channel1\.cutoff: must be a positive frequency in Hz (got -1)" "$T/err" || fail "filter: the first problem is missing"
expect 2 2 "sensors at their key" "^--set:1:19: sensors\.imu\.sigma: must be zero \(no noise\) or a positive standard deviation, in rad \(got -1\)" \
    "$CDPR" check paper.yaml --set sensors.imu.sigma=-1
expect 2 2 "a cable default, once, at its key" "^--set:1:24: robot\.cable_defaults\.E: Young's modulus must be positive, in Pa \(got -1\)" \
    "$CDPR" check paper.yaml --set robot.cable_defaults.E=-1
[ "$(grep -c "Young's modulus" "$T/err")" = 1 ] || fail "a cable default: reported $(grep -c "Young's modulus" "$T/err") times"
expect 2 2 "the wind's force (once 'residual nan of the weight')" "^--set:1:17: wind\.mean_speed: 1e\+300 makes the wind's force on the platform .* exceed 1e\+12 N" \
    "$CDPR" check paper.yaml --set wind.mean_speed=1e300
expect 2 2 "a point and a tower: the key the override gave" "^--set:1:23: robot\.cables\[1\]\.point: give either tower \+ height or point, not both" \
    "$CDPR" check paper.yaml --set 'robot.cables[1].point=[0, 0, 15]'

# ---- cdpr check: --set and the embedded scenario, like cdpr run ----
expect 0 2 "check without a file" "^paper scenario: valid: 4 towers, 8 cables, 265\.3 s to simulate" "$CDPR" check
expect 0 2 "check --set=, without a file" "^paper scenario: valid: 4 towers, 8 cables, 20\.0 s to simulate" "$CDPR" check --set=simulation.duration=20
expect 2 2 "check --set, without a file" "^--set:1:21: simulation\.duration: must be zero" "$CDPR" check --set simulation.duration=-1

echo "cli_extremes: $checks checks"
if [ $fails -ne 0 ]; then echo "cli_extremes: $fails failure(s)"; exit 1; fi
echo "cli_extremes: all checks passed"
