#!/bin/bash
# cli_errors.sh CDPR SRC — every class of bad input is refused with exit status 2 and a message
# FILE:LINE:COL: field.path: what is wrong, at the exact position (counted by hand in the base file
# below); inputs that are huge, deep, binary or endless fail fast; a numerical failure exits 1 and
# names the simulated time. docs/reliability.md lists the guarantees.
set -u
CDPR=$(cd "$(dirname "$1")" && pwd)/$(basename "$1") # absolute: the script works in a temporary directory
SRC=$(cd "$2" && pwd)
fails=0
checks=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T" || exit 1

now_ms() { echo $(($(date +%s%N) / 1000000)); }

# Memory cap of the commands below (2 GB): a loader that swallowed an endless input would fail here
# instead of taking the machine down. ASan reserves terabytes of address space, so an ASan binary
# gets its RSS limit instead of ulimit -v.
if grep -q __asan_init "$CDPR"; then
    export ASAN_OPTIONS="${ASAN_OPTIONS:-}${ASAN_OPTIONS:+:}hard_rss_limit_mb=2048"
    memcap() { "$@"; }
else
    memcap() { (ulimit -v 2000000 && exec "$@"); }
fi

# expect_bad NAME LIMIT_S REGEX CMD...: exit status 2 within LIMIT_S seconds, nothing on stdout, and a
# line of stderr matching the extended REGEX.
expect_bad() {
    local name=$1 limit=$2 re=$3
    shift 3
    checks=$((checks + 1))
    local t0 t1 rc
    t0=$(now_ms)
    memcap timeout $((limit + 10)) "$@" >"$T/out" 2>"$T/err"
    rc=$?
    t1=$(now_ms)
    if [ $rc -ne 2 ]; then
        fail "$name: exit status $rc, expected 2"
        head -5 "$T/err" | sed 's/^/    /'
        return
    fi
    if ! grep -qE -- "$re" "$T/err"; then
        fail "$name: no message matching: $re"
        head -5 "$T/err" | cut -c1-300 | sed 's/^/    /'
    fi
    [ -s "$T/out" ] && fail "$name: wrote to stdout: $(head -c 200 "$T/out")"
    [ $((t1 - t0)) -le $((limit * 1000)) ] || fail "$name: took $((t1 - t0)) ms (limit ${limit} s)"
}

# The base scenario: three rigid towers, six cables. Line and column numbers below refer to it.
cat >base.yaml <<'EOF'
robot:
  towers:
    - {base: [-5, -3, 0], height: 8, rigid: true}
    - {base: [5, -3, 0], height: 8, rigid: true}
    - {base: [0, 6, 0], height: 8, rigid: true}
  platform:
    mass: 20
    shape: {type: box, size: [0.6, 0.6, 0.3]}
  cable_defaults: {diameter: 0.006}
  cables:
    - {role: upper, tower: 1, height: 8, distal: [0, -0.3, 0.15]}
    - {role: upper, tower: 1, height: 8, distal: [-0.26, 0.15, 0.15]}
    - {role: upper, tower: 2, height: 8, distal: [0, -0.3, 0.15]}
    - {role: upper, tower: 2, height: 8, distal: [0.26, 0.15, 0.15]}
    - {role: upper, tower: 3, height: 8, distal: [0.26, 0.15, 0.15]}
    - {role: upper, tower: 3, height: 8, distal: [-0.26, 0.15, 0.15]}
trajectory: {kind: hold, center: [0, 0, 4]}
simulation: {duration: 2, pretension: {upper: 100}}
EOF
# the base must be valid, or every case below could fail for the wrong reason
"$CDPR" check base.yaml >"$T/out" 2>"$T/err" || { cat "$T/err"; echo "FAIL: the base scenario is not valid"; exit 1; }
grep -q "valid: 3 towers, 6 cables" "$T/out" || { echo "FAIL: cdpr check base.yaml: $(cat "$T/out")"; exit 1; }

# variant NAME SED-SCRIPT: NAME.yaml is base.yaml edited by sed
variant() { sed "$2" base.yaml >"$1.yaml"; cmp -s base.yaml "$1.yaml" && fail "variant $1: the edit changed nothing"; }

# ---- values ----
variant unknown '17s/}$/, speed: 3}/'
expect_bad "unknown key" 10 "^unknown\.yaml:17:45: trajectory\.speed: unknown key 'speed'" "$CDPR" check unknown.yaml
variant typo '7s/mass: 20/masss: 20/'
expect_bad "misspelt key" 10 "^typo\.yaml:7:5: robot\.platform\.masss: unknown key 'masss' \(did you mean 'mass'\?\)" "$CDPR" check typo.yaml
variant wrongtype '7s/20/[20]/'
expect_bad "wrong type" 10 "^wrongtype\.yaml:7:11: robot\.platform\.mass: expected a number, got a list" "$CDPR" check wrongtype.yaml
variant units '7s/20/12.5kg/'
expect_bad "12.5kg" 10 "^units\.yaml:7:11: robot\.platform\.mass: '12\.5kg' is not a number: unexpected 'kg'" "$CDPR" check units.yaml
expect_bad "12.5kg (run)" 10 "^units\.yaml:7:11: robot\.platform\.mass: '12\.5kg' is not a number" "$CDPR" run units.yaml -o "$T/never" --quiet
[ -e "$T/never" ] && fail "a refused run created its output directory"
variant missing '7d'
expect_bad "missing field (mass)" 10 "^missing\.yaml:7:5: robot\.platform\.mass: missing required key 'mass'" "$CDPR" check missing.yaml
variant nodistal '11s/, distal: \[0, -0.3, 0.15\]//'
expect_bad "missing field (distal)" 10 "^nodistal\.yaml:11:7: robot\.cables\[1\]\.distal: missing required key 'distal'" "$CDPR" check nodistal.yaml
variant dup '7a\    mass: 21'
expect_bad "duplicate key" 10 "^dup\.yaml:8:5: robot\.platform\.mass: duplicate key 'mass' \(first given at line 7, column 5\)" "$CDPR" check dup.yaml
variant nan '7s/20/.nan/'
expect_bad "NaN" 10 "^nan\.yaml:7:11: robot\.platform\.mass: '\.nan' is not allowed: values must be finite" "$CDPR" check nan.yaml
variant inf '3s/height: 8/height: .inf/'
expect_bad ".inf" 10 "^inf\.yaml:3:35: robot\.towers\[1\]\.height: '\.inf' is not allowed" "$CDPR" check inf.yaml
variant huge '7s/20/1e999/'
expect_bad "1e999" 10 "^huge\.yaml:7:11: robot\.platform\.mass: '1e999' is not a finite decimal number" "$CDPR" check huge.yaml
variant vec2 '17s/\[0, 0, 4\]/[0, 4]/'
expect_bad "short vector" 10 "^vec2\.yaml:17:34: trajectory\.center: expected a list of 3 numbers \[x, y, z\], got 2 numbers" "$CDPR" check vec2.yaml

# ---- physics ----
variant mass0 '7s/20/0/'
expect_bad "zero mass" 10 "^mass0\.yaml:7:11: robot\.platform\.mass: must be positive, in kg \(got 0\)" "$CDPR" check mass0.yaml
variant massneg '7s/20/-3/'
expect_bad "negative mass" 10 "^massneg\.yaml:7:11: robot\.platform\.mass: must be positive, in kg \(got -3\)" "$CDPR" check massneg.yaml
variant area0 '12s/}$/, area: 0}/'
expect_bad "zero-area cable" 10 "^area0\.yaml:12:77: robot\.cables\[2\]\.area: cross-section must be positive, in m\^2 \(got 0\)" "$CDPR" check area0.yaml
expect_bad "zero-area cable (--set)" 10 "^--set:1:22: robot\.cables\[2\]\.area: cross-section must be positive" "$CDPR" check base.yaml --set 'robot.cables[2].area=0'
variant samecable '12s/.*/    - {role: upper, tower: 1, height: 8, distal: [0, -0.3, 0.15]}/'
expect_bad "coincident anchors (two cables)" 10 "^samecable\.yaml:12:50: robot\.cables\[2\]\.distal: coincides with cable 1 at both ends" "$CDPR" check samecable.yaml
variant sametower '4s/5, -3/-5, -3/'
expect_bad "coincident anchors (two towers on one base)" 10 "^sametower\.yaml:13:50: robot\.cables\[3\]\.distal: coincides with cable 1 at both ends" "$CDPR" check sametower.yaml
variant tower4 '13s/tower: 2/tower: 4/'
expect_bad "tower index beyond the towers" 10 "^tower4\.yaml:13:28: robot\.cables\[3\]\.tower: no tower 4 \(the robot has 3\)" "$CDPR" check tower4.yaml
variant tower0 '13s/tower: 2/tower: 0/'
expect_bad "tower index 0" 10 "^tower0\.yaml:13:28: robot\.cables\[3\]\.tower: tower 0: towers are numbered from 1" "$CDPR" check tower0.yaml
# target outside the towers' footprint (rigid rest lengths: the tension distribution is not asked)
variant far '17s/\[0, 0, 4\]/[30, 0, 4]/'
expect_bad "target outside the footprint" 10 "^far\.yaml:17:13: trajectory: the target \(30\.000, 0\.000, 4\.000\) m at t = 0\.000 s lies outside the towers' footprint" \
    "$CDPR" check far.yaml --set simulation.rest_lengths=rigid
expect_bad "target outside the footprint (run)" 10 "^far\.yaml:17:13: trajectory: the target \(30\.000" \
    "$CDPR" run far.yaml -o "$T/far_out" --quiet --set simulation.rest_lengths=rigid
expect_bad "target far away (pre-tension)" 10 "^far\.yaml:17:13: trajectory: the cables cannot hold the platform at the target \(30\.000, 0\.000, 4\.000\) m" \
    "$CDPR" check far.yaml
# a platform the cables cannot hold: tension limits below what the weight needs (20 kg on six cables
# of at most 20 N), and a single cable pulling sideways from a tower 5 m off the target
expect_bad "infeasible tension limits" 10 "^--set:1:51: robot\.cable_defaults\.force_max: the cables cannot hold the platform at the target \(0\.000, 0\.000, 4\.000\) m at t = 0\.000 s: cable 1 would carry 58\.3 N, above its force_max 20 N" \
    "$CDPR" check base.yaml --set 'robot.cable_defaults={diameter: 0.006, force_max: 20}'
cat >one.yaml <<'EOF'
robot:
  towers: [{base: [5, 0, 0], height: 10, rigid: true}]
  platform: {mass: 10, inertia: [1, 1, 1]}
  cables: [{tower: 1, height: 10, distal: [0, 0, 0]}]
trajectory: {kind: hold, center: [0, 0, 5]}
EOF
expect_bad "one-cable robot" 10 "^one\.yaml:5:13: trajectory: the cables cannot hold the platform at the target \(0\.000, 0\.000, 5\.000\)" "$CDPR" check one.yaml

# ---- durations ----
expect_bad "negative duration" 10 "^--set:1:21: simulation\.duration: must be zero \(the trajectory's duration\) or a positive time" \
    "$CDPR" check base.yaml --set simulation.duration=-1
variant durneg '18s/duration: 2/duration: -0.5/'
expect_bad "negative duration (file)" 10 "^durneg\.yaml:18:24: simulation\.duration: must be zero" "$CDPR" run durneg.yaml -o "$T/never" --quiet
# the documented limit, 1e7 s, is the one enforced, and it costs no set-up time (the rest-length table covers the
# trajectory only); with wind the record of the whole run limits it, and the message says so at the key given
expect_bad "endless duration" 10 "^--set:1:21: simulation\.duration: 1\.1e\+07 s is out of range: times are at most 1e\+07 s" \
    "$CDPR" check base.yaml --set simulation.duration=1.1e7
checks=$((checks + 1))
t0=$(now_ms)
"$CDPR" check base.yaml --set simulation.duration=1e7 >"$T/out" 2>"$T/err" || fail "duration 1e7 (the documented limit) refused: $(head -2 "$T/err")"
[ $(($(now_ms) - t0)) -le 2000 ] || fail "duration 1e7: the check took $(($(now_ms) - t0)) ms"
grep -q "10000000.0 s to simulate" "$T/out" || fail "duration 1e7: $(cat "$T/out")"
expect_bad "negative hold" 10 "^--set:1:23: trajectory\.hold_start: " "$CDPR" check base.yaml --set trajectory.hold_start=-1
# zero is documented as "the trajectory's duration": 0 s for a hold without hold times, one row
checks=$((checks + 1))
"$CDPR" run base.yaml -o "$T/zero" --quiet --set simulation.duration=0 >/dev/null 2>"$T/err" || fail "duration 0: exit $? ($(head -1 "$T/err"))"
[ "$(wc -l <"$T/zero/timeseries.csv" 2>/dev/null)" = 2 ] || fail "duration 0 on a hold: expected the header and one row at t = 0"
checks=$((checks + 1))
"$CDPR" check base.yaml --set simulation.duration=0 --set trajectory.hold_start=3 >"$T/out" 2>&1 || fail "duration 0 with a 3 s hold: $(cat "$T/out")"
grep -q "3.0 s to simulate" "$T/out" || fail "duration 0 did not take the trajectory's 3 s: $(cat "$T/out")"

# ---- --set ----
expect_bad "--set without =" 10 "^--set:1:1: expected KEY=VALUE" "$CDPR" check base.yaml --set foo
expect_bad "--set without key" 10 "^--set:1:1: expected a key name" "$CDPR" check base.yaml --set =3
expect_bad "--set unknown key" 10 "^--set:1:12: simulation\.durationn: unknown key 'durationn' \(did you mean 'duration'\?\)" \
    "$CDPR" check base.yaml --set simulation.durationn=3
expect_bad "--set index too large" 10 "^--set:1:13: robot\.cables\[99\]\.area: index 99 is beyond the 6 entries" \
    "$CDPR" check base.yaml --set 'robot.cables[99].area=1'
expect_bad "--set index 0" 10 "^--set:1:13: robot\.cables\[0\]\.area: list indices start at 1" "$CDPR" check base.yaml --set 'robot.cables[0].area=1'
expect_bad "--set not a number" 10 "^--set:1:21: robot\.platform\.mass: 'abc' is not a number" "$CDPR" check base.yaml --set robot.platform.mass=abc
expect_bad "--set into a scalar" 10 "^--set:1:21: robot\.platform\.mass\.x: 'robot\.platform\.mass' is a scalar" \
    "$CDPR" check base.yaml --set robot.platform.mass.x=1
expect_bad "--set empty value" 10 "^--set:1:21: robot\.platform\.mass: empty value" "$CDPR" check base.yaml --set robot.platform.mass=
expect_bad "--set YAML syntax" 10 "^--set:1:19: YAML syntax error" "$CDPR" check base.yaml --set 'trajectory.center=[0, 0'
expect_bad "--set second override" 10 "^--set:2:17: simulation\.rtol: must lie in \[1e-12, 1\)" \
    "$CDPR" check base.yaml --set simulation.duration=1 --set simulation.rtol=-1
expect_bad "--set without argument" 10 "unknown or incomplete option '--set'" "$CDPR" run base.yaml --set
expect_bad "unknown option" 10 "unknown or incomplete option '--frobnicate'" "$CDPR" run base.yaml --frobnicate

# ---- whole files ----
: >empty.yaml
expect_bad "empty file" 10 "^empty\.yaml:1:1: empty document" "$CDPR" check empty.yaml
printf '# nothing but a comment\n' >comment.yaml
expect_bad "comment-only file" 10 "^comment\.yaml:1:1: empty document" "$CDPR" check comment.yaml
expect_bad "missing file" 10 "^nosuch\.yaml: cannot read the file: No such file or directory" "$CDPR" check nosuch.yaml
printf 'robot:\n  \x80\x81 junk\n' >badutf8.yaml
expect_bad "invalid UTF-8" 10 "^badutf8\.yaml:2:3: invalid text: invalid leading UTF-8 octet" "$CDPR" check badutf8.yaml
head -c 4096 "$CDPR" >junk.bin # binary junk: the start of an executable (NUL bytes, \x7fELF)
expect_bad "binary junk" 10 "^junk\.bin:[0-9]+:[0-9]+: invalid text: " "$CDPR" check junk.bin
printf 'robot: {platform: {mass: 1}}\n---\nrobot: {}\n' >twodocs.yaml
expect_bad "two documents" 10 "^twodocs\.yaml:2:1: a second YAML document" "$CDPR" check twodocs.yaml
printf 'robot:\n  towers:\n    - &t {base: [0, 0, 0], height: 8, rigid: true}\n    - *t\n' >alias.yaml
expect_bad "anchor" 10 "^alias\.yaml:3:7: robot\.towers\[1\]: anchors are not allowed \('&t'\)" "$CDPR" check alias.yaml
expect_bad "alias" 10 "^alias\.yaml:4:7: robot\.towers\[2\]: aliases are not allowed \('\*t'\)" "$CDPR" check alias.yaml
# 1000 levels of nesting: refused at level 65, at its bracket (column 8 + 63)
{ printf 'robot: '; for _ in $(seq 1000); do printf '['; done; for _ in $(seq 1000); do printf ']'; done; echo; } >deep.yaml
expect_bad "1000 levels of nesting" 10 "^deep\.yaml:1:71: robot(\[1\])+: nesting deeper than 64 levels" "$CDPR" check deep.yaml
# 10,000 cables (each on a fixed point): refused at once with the limit
awk 'BEGIN { print "robot:"; print "  platform: {mass: 350, inertia: [10, 10, 28]}"; print "  cables:";
    for (i = 0; i < 10000; i++) { a = 6.283185307179586 * i / 10000
        printf "    - {point: [%.6f, %.6f, 15], distal: [%.6f, %.6f, 0.25]}\n", 10 * cos(a), 10 * sin(a), 0.4 * cos(a), 0.4 * sin(a) } }' >many.yaml
expect_bad "10,000 cables" 10 "^many\.yaml:4:5: robot\.cables: 10000 cables: at most 4096 are allowed" "$CDPR" check many.yaml
# a 100 MB file (an ever longer list of towers) and an endless input must fail fast with a message
# about the size, not parse for half a minute into gigabytes
{ printf 'robot:\n  towers:\n'; yes '    - {base: [0, 0, 0], height: 15, rigid: true}' | head -n 2040817; } >big.yaml
[ "$(stat -c %s big.yaml)" -ge 100000000 ] || fail "big.yaml is only $(stat -c %s big.yaml) bytes"
expect_bad "100 MB file" 5 "^big\.yaml: .*(too large|larger than|at most)" "$CDPR" check big.yaml
rm -f big.yaml
expect_bad "endless input (/dev/zero)" 5 "^/dev/zero: .*(too large|larger than|at most)" "$CDPR" check /dev/zero

# ---- a numerical failure: exit 1, the time named, nothing under the final names ----
# Every value is in range, but the vertical loop has a gain of 1000 and nothing limits its output or the winches:
# the closed loop is unstable and reels the platform in until the integrator cannot go on (0.8 s).
UNSTABLE=(--set 'control.vertical_pid={kp: 1000, out_min: 0, out_max: 0, rate_max: 0}' --set 'control.winch={tau: 0, speed_max: 0}'
    --set simulation.duration=3 --set wind.duration=1)
checks=$((checks + 1))
cp "$SRC/examples/paper.yaml" paper.yaml
"$CDPR" run paper.yaml -o "$T/num" --quiet "${UNSTABLE[@]}" >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 1 ] || fail "numerical failure: exit status $rc, expected 1"
grep -qE "^paper\.yaml: the run failed: t = [0-9]+\.[0-9]+ s: the integrator failed" "$T/err" ||
    fail "numerical failure: no message naming the time: $(head -2 "$T/err")"
grep -qE "^t = [0-9]+\.[0-9]+ s: " "$T/num/error.txt" 2>/dev/null || fail "numerical failure: error.txt missing or without the time"
[ -e "$T/num/timeseries.csv" ] && fail "numerical failure: the rows sit under the final name timeseries.csv"
[ -e "$T/num/summary.json" ] && fail "numerical failure: a summary.json looks like a finished run"
[ -e "$T/num/timeseries.csv.partial" ] || fail "numerical failure: the rows computed before the failure were not kept (.partial)"

echo "cli_errors: $checks checks"
if [ $fails -ne 0 ]; then echo "cli_errors: $fails failure(s)"; exit 1; fi
echo "cli_errors: all checks passed"
