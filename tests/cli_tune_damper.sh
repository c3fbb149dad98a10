#!/usr/bin/env bash
# cdpr tune-damper on the paper scenario: the printed tuning follows Den Hartog's rules from the printed
# yaw frequency (f = 1/(1+mu), c_d = J_d (f w_p)^2, zeta = sqrt(3 mu / (8 (1+mu)^3)), b_d = 2 zeta J_d w_p),
# w_p = sqrt(k / J_zz) from the printed stiffness, the paper's damper implies w_p = 1.0017 rad/s, and bad
# options exit 2. Usage: cli_tune_damper.sh CDPR_BINARY SOURCE_DIR
set -u
bin=$1
fail=0
out=$("$bin" tune-damper --json) || { echo "FAIL: tune-damper exited $?"; exit 1; }
get() { printf '%s\n' "$out" | grep -o "\"$1\": [-0-9.e+]*" | head -1 | sed 's/.*: //'; }
k=$(get yaw_stiffness); J=$(get platform_inertia_zz); wp=$(get omega_p); Jd=$(get damper_inertia)
cd_=$(get stiffness); bd=$(get damping); wpp=$(get implied_omega_p)
awk -v k="$k" -v J="$J" -v wp="$wp" -v Jd="$Jd" -v c="$cd_" -v b="$bd" -v wpp="$wpp" 'BEGIN {
  mu = Jd / J; f = 1 / (1 + mu); z = sqrt(3 * mu / (8 * (1 + mu)^3));
  bad = 0
  if (!(k > 0)) { print "FAIL: yaw stiffness not positive: " k; bad = 1 }
  if (abs(wp - sqrt(k / J)) > 1e-6 * wp) { print "FAIL: omega_p " wp " != sqrt(k/J) " sqrt(k / J); bad = 1 }
  if (abs(c - Jd * (f * wp)^2) > 1e-6 * c) { print "FAIL: c_d " c " != " Jd * (f * wp)^2; bad = 1 }
  if (abs(b - 2 * z * Jd * wp) > 1e-6 * b) { print "FAIL: b_d " b " != " 2 * z * Jd * wp; bad = 1 }
  if (abs(wpp - 1.0017) > 1e-3) { print "FAIL: paper damper implies " wpp " rad/s, expected 1.0017"; bad = 1 }
  exit bad }
  function abs(x) { return x < 0 ? -x : x }' || fail=1
"$bin" tune-damper --inertia -3 >/dev/null 2>&1; [ $? = 2 ] || { echo "FAIL: --inertia -3 must exit 2"; fail=1; }
"$bin" tune-damper --pose 1,2 >/dev/null 2>&1; [ $? = 2 ] || { echo "FAIL: a 2-number pose must exit 2"; fail=1; }
# a larger damper inertia asks for a stiffer spring (c_d = J_d (f w_p)^2 grows with J_d here)
c8=$("$bin" tune-damper --json --inertia 8 | grep -o '"stiffness": [-0-9.e+]*' | sed 's/.*: //')
awk -v a="$cd_" -v b="$c8" 'BEGIN { exit !(b > a) }' || { echo "FAIL: c_d for J_d 8 ($c8) not above J_d 4 ($cd_)"; fail=1; }
[ $fail = 0 ] && echo "cli_tune_damper: all checks passed"
exit $fail
