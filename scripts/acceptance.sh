#!/usr/bin/env bash
# Runs the acceptance configurations of the estimation/compensation and wind/damper work on the
# paper scenario and prints one line per run: RMS errors, estimator error, tension range, run time.
# Usage: scripts/acceptance.sh [CDPR_BINARY] [OUT_DIR]
set -euo pipefail
cdpr=${1:-build/cdpr}
out=${2:-out/acceptance}
mkdir -p "$out"
no_wind="--set wind.enabled=false --set damper.enabled=false"
runs=(
  "open_ideal|$no_wind --set control.enabled=false --set sensors.ideal=true"
  "open_noisy|$no_wind --set control.enabled=false"
  "comp_ideal|$no_wind --set control.enabled=true --set sensors.ideal=true --set filter.enabled=false"
  "comp_noisy|$no_wind --set control.enabled=true --set filter.enabled=false"
  "comp_noisy_filtered|$no_wind --set control.enabled=true --set filter.enabled=true"
  "wind_open|--set damper.enabled=false --set control.enabled=false"
  "wind_comp_unfiltered|--set damper.enabled=false --set control.enabled=true --set filter.enabled=false"
  "wind_comp_filtered|--set damper.enabled=false --set control.enabled=true --set filter.enabled=true"
  "wind_paper_damper|--set control.enabled=true --set filter.enabled=true --set damper.enabled=true --set damper.stiffness=3.0728 --set damper.damping=0.6171"
  "wind_tuned_damper|--set control.enabled=true --set filter.enabled=true --set damper.enabled=true"
)
num() { grep -o "\"$2\": {\"rms\": [-0-9.e]*" "$1" | sed 's/.*: //'; }
printf '%-22s %9s %9s %9s %9s %9s %9s %9s %8s %8s %6s\n' run ex_mm ey_mm ez_mm roll_mrad pitch_mrad yaw_mrad est_err_mm Tmin_N Tmax_N wall_s
for r in "${runs[@]}"; do
  name=${r%%|*}; args=${r#*|}
  # shellcheck disable=SC2086
  "$cdpr" run --quiet --force -o "$out/$name" $args >/dev/null
  s="$out/$name/summary.json"
  tmin=$(grep -o '"min": [-0-9.e]*' "$s" | sed 's/.*: //' | sort -g | head -1)
  tmax=$(grep -o '"max": [-0-9.e]*' "$s" | sed 's/.*: //' | sort -g | tail -1)
  wall=$(grep -o '"wall_time_s": [0-9.e]*' "$s" | sed 's/.*: //')
  awk -v n="$name" -v ex="$(num "$s" ex)" -v ey="$(num "$s" ey)" -v ez="$(num "$s" ez)" -v er="$(num "$s" eroll)" \
      -v ep="$(num "$s" epitch)" -v ey2="$(num "$s" eyaw)" -v ee="$(num "$s" ez_est_error)" -v a="$tmin" -v b="$tmax" -v w="$wall" \
      'BEGIN { printf "%-22s %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f %8.0f %8.0f %6.2f\n", n, 1e3*ex, 1e3*ey, 1e3*ez, 1e3*er, 1e3*ep, 1e3*ey2, 1e3*ee, a, b, w }'
done
