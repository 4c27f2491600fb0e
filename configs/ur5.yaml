# Universal Robots UR5: how precisely must the six joints hold so that a tool point 100 mm beyond
# the flange stays within +/-0.5 mm? The URDF (robots/ur5.urdf, from example-robot-data; see
# robots/README.md) has three leaf links, so the chain names its tip: tool0, the flange frame
# (its z axis points out of the flange).
#
# Six joints for three position equations: the arm is redundant, and every reachable point has a
# continuous family of solutions. `chainacc` lists the distinct ones its multi-start finds; the seed
# picks the member to analyse.
#
# Numbers are SI (m, rad) unless they carry a unit: "0.5 mm", "30 deg".

robot:
  urdf: ../robots/ur5.urdf       # relative to this file
  base: base_link                # the arm's base (the root link 'world' is fixed to it)
  tip: tool0                     # the flange frame
  tool:                          # the tool point, 100 mm along tool0's z (out of the flange)
    xyz: [0, 0, 0.1]

display:
  angle: deg                     # deg or rad
  length: mm                     # m or mm

# Allowed absolute errors of the tool point along the base axes.
allowed:
  x: 0.5 mm
  y: 0.5 mm
  z: 0.5 mm

# equal-errors is the paper's eq. 16; equal-effects gives each joint the same share of the error.
# The tool point is on the wrist-3 axis, so wrist 3 does not move it: equal-effects reports it as
# unconstrained. At T0 the tool point hangs below the (nearly horizontal) wrist-2 axis, so z does
# not change to first order with wrist 2; equal-effects then allows wrist 2 about 18 deg for z,
# and the corner check shows what first order hides: at +/-18 deg the point rises by about 9 mm.
# The combined ('all') errors pass every corner.
methods: [equal-errors, equal-effects]

points:
  # In front of the robot (+x of base_link), 250 mm above the base. The seed is the usual UR
  # working pose: upper arm vertical, elbow up and bent 90 deg, wrist 2 at -90 deg so that the
  # flange faces down; every joint well inside its limits (+/-360 deg, the elbow +/-180 deg).
  - name: T0
    position: [0.50, 0.10, 0.25]
    seed: ["0 deg", "-90 deg", "90 deg", "-90 deg", "-90 deg", "0 deg"]

trajectories:
  # A 400 mm pass along y through T0, at constant height, on the same elbow-up branch.
  - name: Ty
    line: { from: [0.50, -0.10, 0.25], to: [0.50, 0.30, 0.25] }
    samples: 41
    seed: ["0 deg", "-90 deg", "90 deg", "-90 deg", "-90 deg", "0 deg"]   # at the first sample
