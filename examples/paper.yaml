# The robot of the paper, section IV: four 15 m towers on a 20 m x 20 m square, a 350 kg platform,
# eight Dyneema cables (four upper, four lower), a lemniscate at 4 m height at up to 0.15 m/s.
# SI units throughout. Values the paper gives are marked "paper"; every other value carries a
# one-line reason. The schema is documented in docs/scenario.md.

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
    eta: 1e8                # loss factor eta*omega/E = <!--gen:modes:paper:loss_z-->0.0223<!--/gen--> at the <!--gen:modes:paper:f_z-->4.62<!--/gen--> Hz vertical mode (cdpr modes)
    diameter: 0.012         # a common 12 mm HMPE rope: E*S = 1.47e7 N, 2 kN stretches a 14 m cable by ~2 mm
    activation_a: 5         # eq. 3: with b below, half-activation at 25 um of stretch
    activation_b: 2e5       # half-activation at a/b = 25 um, ~1 % of the working stretch: sharp but smooth for ode45
    force_min: 0            # tension-only cable: no lower bound beyond zero
    force_max: 20000        # ten times the working tension, well below a 12 mm HMPE rope's ~100 kN break load

  # Upper cables from the tower tops to the BOTTOM rim, lower cables at 4.25 m to the TOP rim, so
  # the lower cables lie in the horizontal plane z = 4.25 m when the platform is at its 4 m
  # target (section III.C). Distal anchors: the rim corner facing the cable's tower, r = 0.4 m.
  # Crossing the rims keeps every pose of |x|, |y| <= 8 m at 4 m height holdable with all cables
  # taut; with the upper cables on the top rim the pre-tension distribution fails 1.5 m off centre.
  cables:
    - name: upper1
      role: upper
      tower: 1
      height: 15
      distal: [-0.28284271247461906, -0.28284271247461906, -0.25]
    - name: upper2
      role: upper
      tower: 2
      height: 15
      distal: [0.28284271247461906, -0.28284271247461906, -0.25]
    - name: upper3
      role: upper
      tower: 3
      height: 15
      distal: [0.28284271247461906, 0.28284271247461906, -0.25]
    - name: upper4
      role: upper
      tower: 4
      height: 15
      distal: [-0.28284271247461906, 0.28284271247461906, -0.25]
    - name: lower1
      role: lower
      tower: 1
      height: 4.25          # target height 4 m plus the half height of the platform (top rim)
      distal: [-0.28284271247461906, -0.28284271247461906, 0.25]
    - name: lower2
      role: lower
      tower: 2
      height: 4.25          # as lower1
      distal: [0.28284271247461906, -0.28284271247461906, 0.25]
    - name: lower3
      role: lower
      tower: 3
      height: 4.25          # as lower1
      distal: [0.28284271247461906, 0.28284271247461906, 0.25]
    - name: lower4
      role: lower
      tower: 4
      height: 4.25          # as lower1
      distal: [-0.28284271247461906, 0.28284271247461906, 0.25]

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
  rate: 100                 # above twice the fastest mode, <!--gen:modes:paper:f_roll-->18.8<!--/gen--> Hz (roll/pitch; vertical <!--gen:modes:paper:f_z-->4.62<!--/gen--> Hz, cdpr modes)
  precision: 10             # enough digits for um-scale errors on 10 m coordinates

# The paper's final configuration (Figs. 10-11): compensation with filtered errors under wind
# pulsations, with the torsional damper. `cdpr paper` switches parts off to draw Figs. 3-9.

damper:
  enabled: true             # section III.F: the final configuration carries the damper
  inertia: 4                # paper: J_d
  mass: 50                  # paper: m_d
  stiffness: 391.417        # Den Hartog for the yaw mode before the damper is mounted (cdpr tune-damper --set damper.enabled=false; docs/paper.md); the paper's 3.0728 suits a 1.0 rad/s mode
  damping: 17.1337          # Den Hartog optimum (zeta 0.19) for the same mode; the paper's 0.6171 is zeta 0.077 at 1.0 rad/s
  transverse_inertia: 2.1666666666666665  # 50*(3*0.16+0.04)/12: a 0.2 m tall solid cylinder of radius 0.4

sensors:
  ideal: false              # realistic sensors (noise figures in docs/estimation.md)
  seed: 1                   # same seed, same readings

control:
  enabled: true             # section III.D: both PID processes on the upper cables

wind:
  enabled: true             # section III.E: wind pulsations
  seed: 1                   # same seed, same wind
  spectrum: white           # the paper: white noise, band-limited
  mean_speed: 5             # a moderate breeze on a construction site
  turbulence_intensity: 0.15  # typical of open terrain
  cutoff_hz: 2              # above the <!--gen:modes:paper:f_yaw-->1.80<!--/gen--> Hz yaw mode, below the <!--gen:modes:paper:f_z-->4.62<!--/gen--> Hz vertical mode (cdpr modes)

filter:
  enabled: true             # section III.E: both regulators see filtered errors
