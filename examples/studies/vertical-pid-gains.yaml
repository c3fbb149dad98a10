# The vertical PID (process (a), section III.D) over a 9 x 9 grid of its gains, logarithmic: k_p from 0.01
# (the default) to 30, k_i from 0.1 to 30 (default 0.5). No wind, ideal sensors, 30 s runs (81 runs, about
# 20 CPU-seconds). `cdpr plot` draws log10 of the RMS vertical error over the grid and marks the runs that
# failed or lost a cable's tension: where the loop stops being stable. docs/sweep.md shows the figure.
#   build/cdpr sweep examples/studies/vertical-pid-gains.yaml -o out/gains && build/cdpr plot out/gains
scenario: ../paper.yaml
set:
  simulation.duration: 30
  sensors.ideal: true
  wind.enabled: false
  damper.enabled: false
  control.enabled: true
vary:
  control.vertical_pid.kp: {from: 0.01, to: 30, count: 9, scale: log}
  control.vertical_pid.ki: {from: 0.1, to: 30, count: 9, scale: log}
