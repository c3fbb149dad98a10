# Wind robustness: the paper's four configurations under wind (section III, Figs. 6-9) each met by the same
# 100 wind realisations (paired replicates of wind.seed), so that the differences between configurations are
# not sampling noise. Ideal sensors, as in the paper's wind figures. docs/sweep.md shows the figure.
#   build/cdpr sweep examples/studies/wind-robustness.yaml -o out/wind && build/cdpr plot out/wind
# Runs of 60 s instead of the paper's 265 s, to keep the 400 runs to about two CPU-minutes: the RMS errors
# under wind settle within the first seconds. Raise simulation.duration for full-length runs.
scenario: ../paper.yaml
set:
  simulation.duration: 60
  sensors.ideal: true
  wind.enabled: true
cases:
  - {name: no compensation, set: {control.enabled: false, damper.enabled: false}}
  - {name: raw compensation, set: {control.enabled: true, filter.enabled: false, damper.enabled: false}}
  - {name: filtered compensation, set: {control.enabled: true, filter.enabled: true, damper.enabled: false}}
  - {name: filtered + damper, set: {control.enabled: true, filter.enabled: true, damper.enabled: true}}
replicates: {count: 100, seeds: [wind.seed], paired: true}
