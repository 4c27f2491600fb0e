# Franka Emika Panda: how precisely must the seven joints hold so that the tool centre point
# between the fingers stays within +/-0.5 mm? The URDF (robots/panda.urdf, from
# example-robot-data; see robots/README.md) ends in the hand and two fingers, so the chain names its
# tip: panda_hand_tcp, the hand's tool centre point, 103.4 mm beyond the hand's flange on the
# joint-7 axis (joint 7 turns it in place, so equal-effects leaves joint 7 unconstrained).
#
# Seven joints for three position equations: the arm is redundant, and every reachable point has
# a continuous family of solutions. `chainacc` lists the distinct ones its multi-start finds (many
# are outside the limits of joints 4 and 6); the seed picks the member to analyse.
#
# Numbers are SI (m, rad) unless they carry a unit: "0.5 mm", "30 deg".

robot:
  urdf: ../robots/panda.urdf     # relative to this file
  base: panda_link0              # the root link
  tip: panda_hand_tcp            # the hand's tool centre point (a fixed frame: no tool offset needed)

display:
  angle: deg                     # deg or rad
  length: mm                     # m or mm

# Allowed absolute errors of the tool point along the base axes.
allowed:
  x: 0.5 mm
  y: 0.5 mm
  z: 0.5 mm

# equal-errors is the paper's eq. 16; equal-effects gives each joint the same share of the error.
methods: [equal-errors, equal-effects]

points:
  # In front of the robot (+x of panda_link0), 400 mm above the base. The seed is Franka's "ready"
  # pose: elbow up, the hand pointing down, every joint inside its limits (joint 4 must stay in
  # -176 .. -4 deg and joint 6 in -1 .. 215 deg).
  - name: H0
    position: [0.40, 0.10, 0.40]
    seed: ["0 deg", "-45 deg", "0 deg", "-135 deg", "0 deg", "90 deg", "45 deg"]

trajectories:
  # A 200 mm pass along x through H0, at constant height, on the same branch. The IK of a
  # redundant arm picks one member of the family per sample, so at H0 the joint values can differ
  # a little from the point's above.
  - name: Hx
    line: { from: [0.30, 0.10, 0.40], to: [0.50, 0.10, 0.40] }
    samples: 41
    seed: ["0 deg", "-45 deg", "0 deg", "-135 deg", "0 deg", "90 deg", "45 deg"]   # first sample
