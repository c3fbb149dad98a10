#!/bin/bash
# embed_estimator_only.sh CDPR ESTIMATOR_ONLY — the estimator embedded alone (examples/embed/estimator_only.c,
# linked with cdpr-core only) reproduces the simulation's ez_est from a recorded run: an open-loop run of
# the paper scenario with realistic sensor noise, its measurements recorded with 17 significant digits.
set -u
cdpr=$1
est=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$cdpr" run --quiet -o "$tmp/run" --set simulation.duration=40 --set control.enabled=false \
  --set output.measurements=true --set output.precision=17 >/dev/null || { echo "FAIL: cdpr run"; exit 1; }
if ldd "$est" 2>/dev/null | grep -Eq 'sundials|yaml'; then echo "FAIL: estimator_only links SUNDIALS or libyaml"; exit 1; fi
"$est" "$tmp/run/timeseries.csv" || { echo "FAIL: estimator_only disagrees with the simulation"; exit 1; }
echo "embed_estimator_only: passed"
