# The paper's robot (examples/paper.yaml) with its cables run over swivel pulleys to winches, as on a real
# tower: every proximal anchor of the paper becomes the entry point of a pulley of radius 0.15 m (a 300 mm
# sheave, 25 rope diameters, for the 12 mm rope) that swivels about the tower's vertical; the rope runs down
# the tower's axis to a winch at its foot. What stretches is the whole run (winch -> pulley -> platform, about
# 32 m for an upper cable instead of 17 m), what the winch pays out is its rest length, and the tower carries
# the pulley's resultant at the pulley's height (docs/model.md, "Pulleys"). The lower pulleys sit one radius
# lower than the paper's anchors (4.10 m), so that their ropes leave the top of the sheaves level with the
# platform's top rim at the target: the lower cables are horizontal there, as section III.C has them. Open loop as
# examples/paper.yaml's `open_loop`; the estimator of III.C takes each lower rope from its pulley's exit point
# (docs/estimation.md, "Pulleys"), so `--set control.enabled=true` closes the loop. Everything else is
# examples/paper.yaml's. Try:
#   cdpr check examples/pulleys.yaml
#   cdpr run examples/pulleys.yaml -o out-pulleys
#   cdpr ik examples/pulleys.yaml --pose 2,1,4,0,0,0
#   cdpr run examples/pulleys.yaml --set control.enabled=true -o out-pulleys-closed

robot:
  gravity: [0, 0, -9.81]
  damping:
    linear: 10      # air drag of a ~1 m body at walking speeds: small (paper: "viscosities of media", eq. 5)
    angular: 2      # the same drag acting on the platform's rotation, small
  tower_coupling: paper   # paper, III.B: cable elongation = tower deflection of eq. 7 (robot files default to reciprocal, docs/model.md)

  towers:           # paper: H = 15 m, c = d = 20 m, steel E = 200 GPa
    - base: [-10, -10, 0]
      height: 15
      E: 200e9
      outer_diameter: 0.6   # a plausible 15 m steel mast whose top bends ~7 mm under the kN cable loads: the tower effect is visible
      wall: 0.012           # I = 9.6e-4 m^4; a thinner 0.5 m x 10 mm mast bends so much that the lower cables go slack
    - base: [10, -10, 0]
      height: 15
      E: 200e9
      outer_diameter: 0.6   # as tower 1
      wall: 0.012           # as tower 1
    - base: [10, 10, 0]
      height: 15
      E: 200e9
      outer_diameter: 0.6   # as tower 1
      wall: 0.012           # as tower 1
    - base: [-10, 10, 0]
      height: 15
      E: 200e9
      outer_diameter: 0.6   # as tower 1
      wall: 0.012           # as tower 1

  platform:
    mass: 350               # paper
    com: [0, 0, 0]          # the platform origin is its centre of mass (a symmetric body)
    shape:                  # gives J_zz = m r^2 / 2 = 28 kg m^2 (paper's J) for r = 0.4 m
      type: cylinder
      radius: 0.4           # implied by m = 350 kg and J = 28 kg m^2
      height: 0.5           # a squat drum; sets the transverse inertia and the anchor rims at z = +-0.25

  cable_defaults:
    E: 130e9                # paper: Dyneema, 130 GPa
    eta: 1e8                # as examples/paper.yaml: a light structural damping
    diameter: 0.012         # a common 12 mm HMPE rope: E*S = 1.47e7 N, 2 kN stretches a 14 m cable by ~2 mm
    activation_a: 5         # eq. 3: with b below, half-activation at 25 um of stretch
    activation_b: 2e5       # half-activation at a/b = 25 um, ~1 % of the working stretch: sharp but smooth for ode45
    force_min: 0            # tension-only cable: no lower bound beyond zero
    force_max: 20000        # ten times the working tension, well below a 12 mm HMPE rope's ~100 kN break load

  # The paper's anchors, each now a pulley's entry point. Upper cables from the tower tops to the
  # BOTTOM rim, lower cables from pulleys entered at 4.10 m to the TOP rim: they leave the sheaves' tops at
  # 4.25 m, so the lower cables lie in the horizontal plane z = 4.25 m when the platform is at its 4 m target
  # (section III.C). Distal anchors: the rim corner facing the cable's tower, r = 0.4 m.
  # Crossing the rims keeps every pose of |x|, |y| <= 8 m at 4 m height holdable with all cables
  # taut; with the upper cables on the top rim the pre-tension distribution fails 1.5 m off centre.
  cables:
    - name: upper1
      role: upper
      tower: 1
      height: 15
      distal: [-0.28284271247461906, -0.28284271247461906, -0.25]
      pulley:
        radius: 0.15      # a 300 mm sheave: 25 rope diameters, the usual minimum for HMPE rope
        axis: [0, 0, 1]   # swivels about the tower's vertical; the rope arrives from below along it
        winch: [-10, -10, 0]  # the winch at the tower's foot: the rope runs straight down the tower
    - name: upper2
      role: upper
      tower: 2
      height: 15
      distal: [0.28284271247461906, -0.28284271247461906, -0.25]
      pulley: {radius: 0.15, winch: [10, -10, 0]}   # as upper1: up the tower's axis from its foot
    - name: upper3
      role: upper
      tower: 3
      height: 15
      distal: [0.28284271247461906, 0.28284271247461906, -0.25]
      pulley: {radius: 0.15, winch: [10, 10, 0]}   # as upper1: up the tower's axis from its foot
    - name: upper4
      role: upper
      tower: 4
      height: 15
      distal: [-0.28284271247461906, 0.28284271247461906, -0.25]
      pulley: {radius: 0.15, winch: [-10, 10, 0]}   # as upper1: up the tower's axis from its foot
    - name: lower1
      role: lower
      tower: 1
      height: 4.10          # the top rim at the target (4 m plus the platform's half height, 4.25 m) less the
                            # pulley's radius: the rope leaves the sheave's top level with the rim
      distal: [-0.28284271247461906, -0.28284271247461906, 0.25]
      pulley: {radius: 0.15, winch: [-10, -10, 0]}   # as upper1: up the tower's axis from its foot
    - name: lower2
      role: lower
      tower: 2
      height: 4.10          # as lower1
      distal: [0.28284271247461906, -0.28284271247461906, 0.25]
      pulley: {radius: 0.15, winch: [10, -10, 0]}   # as upper1: up the tower's axis from its foot
    - name: lower3
      role: lower
      tower: 3
      height: 4.10          # as lower1
      distal: [0.28284271247461906, 0.28284271247461906, 0.25]
      pulley: {radius: 0.15, winch: [10, 10, 0]}   # as upper1: up the tower's axis from its foot
    - name: lower4
      role: lower
      tower: 4
      height: 4.10          # as lower1
      distal: [-0.28284271247461906, 0.28284271247461906, 0.25]
      pulley: {radius: 0.15, winch: [-10, 10, 0]}   # as upper1: up the tower's axis from its foot

trajectory:
  kind: lemniscate          # paper: "planar curvilinear trajectory"; a figure-eight visits all four quadrants
  center: [0, 0, 4]         # paper: at height 4 m; centred in the square of the towers
  orientation: [0, 0, 0]    # paper, III.C: the target Tait-Bryan angles are zero
  radius_x: 4               # spans 8 m of the 20 m square: well inside the towers' footprint
  radius_y: 4               # same reason
  z_amplitude: 0            # paper: planar
  phase: 0                  # start at the centre of the figure-eight
  laps: 1                   # one figure-eight
  max_speed: 0.15           # paper
  max_accel: 0.05           # gentle: 2V/A = 6 s to reach 0.15 m/s
  hold_start: 2             # settle at the start before moving
  hold_end: 5               # watch the residual oscillation after arriving

simulation:
  duration: 0               # 0 = the trajectory's duration
  method: auto              # ode45's tableau (dp45) where steps are free; rk43 where every 1 ms sample stops them
  rtol: 1e-6                # ode45's default relative tolerance
  atol: 1e-6                # 1 um / 1 um/s / 1 urad/s: far below the mm-scale errors studied; tighter only slows ode45
  max_step: 0               # no limit: the error control finds the step
  initial_step: 0           # automatic
  sample_rate: 1000         # a typical 1 kHz sampled-data controller
  sampled_inputs: false     # the open-loop rest lengths follow the target smoothly
  rest_lengths: pretension  # the estimator of III.C needs taut lower cables; the paper assumes highly stressed cables (III.A)
  pretension:
    upper: 2000             # reference only: the upper cables settle at ~1.4 kN, what the weight needs
    lower: 2000             # bending towers take ~800 N of it back; ~1.2 kN remain, taut with margin
    other: 1000             # no cable of role other in this robot; the default
  rest_table_rate: 50       # the rest lengths change slowly (0.15 m/s): 50 Hz interpolated table is ample

output:
  rate: 100                 # as examples/paper.yaml: above twice the fastest mode
  precision: 10             # enough digits for um-scale errors on 10 m coordinates

control:
  enabled: false            # open loop, as examples/paper.yaml's open_loop run; true closes the loop of III.D
