# The R-R-R example of Ursu-Fischer (2016), "A computing method of the positional accuracy for the
# R-R-R type serial robot". `cargo run --release -- analyze` runs this file (a copy is built into
# the binary, so `chainacc analyze` works from any folder).
#
# Numbers are SI (m, rad) unless they carry a unit: "7.5 mm", "15 deg".

robot:
  urdf: ../robots/rrr.urdf      # relative to this file
  base: base_link
  tip: link3
  tool:                          # the paper's point P in frame 3: (p1, p2, p3)
    xyz: [0.15, 0.60, 0.40]

display:
  angle: deg                     # deg or rad
  length: m                      # m or mm

# Allowed absolute errors of P along the base axes (the paper's |dx_P0|, |dy_P0|, |dz_P0|).
allowed:
  x: 7.5 mm
  y: 7.5 mm
  z: 12.5 mm

# equal-errors is the paper's eq. 16; equal-effects gives each joint the same share of the error.
methods: [equal-errors, equal-effects]

# Beyond the paper: also find, by bisection, the largest tolerances for which the worst error over
# the whole joint-error box (corners, edges and inside) stays within the allowed errors, and the
# ones proven by a second-order bound. The first-order values fail at some corners (Table 3).
certify: true

# Also compare equal errors with the allocation that allows the largest box of joint errors, and
# estimate by Monte Carlo how many tool points land inside the limits. `corners` puts each joint at
# -dq or +dq (full-size systematic offsets): the case the corner check describes; with `uniform`
# the first-order failures, slivers at the corners, are too rare to see.
allocation: {}
monte_carlo: { samples: 100000, seed: 1, distribution: corners }

# Beyond the paper, the direct model of Negrean and Crisan: plausible errors of the robot's own
# geometry carried to P at the point and at every trajectory sample (linear, second order, exact,
# worst case, 3 sigma, each error's share), with the allowed parameter errors for the allowed
# errors above and statistical tolerances for 99.73 % of tool points inside them, checked by
# Monte Carlo. A value is a bound (signed; the worst case uses its size), `{ sigma: ... }` a
# standard deviation. Plausible for 1 m links: lengths machined to +/-0.05 mm, links assembled
# square to +/-0.01 deg, joint 3's axis tilted by up to 0.1 mrad, the tool point located to
# +/-0.05 mm, encoder zero offsets of 0.005 deg (1 sigma). Names: `chainacc info` lists the
# joints; J.q, J.origin.x|y|z|rx|ry|rz, J.axis.px|py|pz|kx|ky|kz, tool.*, J.dh.* (README).
geometric_errors:
  parameters:
    joint2.origin.z: 0.05 mm           # L1, the height of joint 2's axis
    joint3.origin.y: 0.05 mm           # L2, the length of link 2
    joint2.origin.ry: 0.01 deg         # joint 2's axis square to joint 1's
    joint3.origin.rz: 0.01 deg         # joint 3's axis parallel to joint 2's
    joint3.axis.kz: 0.1 mrad           # joint 3's bearing tilts its axis
    tool.x: 0.05 mm                    # the tool point P in frame 3
    tool.y: 0.05 mm
    tool.z: 0.05 mm
    joint1.q: { sigma: 0.005 deg }     # encoder zero offsets
    joint2.q: { sigma: 0.005 deg }
    joint3.q: { sigma: 0.005 deg }
  samples: 20000                       # Monte Carlo check of the statistical tolerances
  allowed_velocity: { x: 20 mm/s, y: 20 mm/s, z: 20 mm/s }  # the joint-rate errors allowed along the timed passes

points:
  - name: P0
    position: [-0.25, 1.50, 1.50]
    # The paper analyses the branch (15.123, 36.940, -78.679) deg; start Newton-Raphson near it.
    seed: ["15 deg", "37 deg", "-79 deg"]
    all_branches: true             # also tabulate the four branches and name the most tolerant

# The paper's Fig. 4 moves P along AB (parallel to Ox), CD (parallel to Oy) and DE (parallel to
# Oz) but does not print the end points. These are 0.5 m long; AB and CD pass through P0 and DE
# starts where CD ends. Why these: P turns about the joint-3 axis at sqrt(p2^2 + p3^2) = 0.721 m,
# and the joint-3 axis about the joint-2 axis at L2 = 1 m, so P reaches 0.279 m to 1.721 m from
# the joint-2 axis. P0 is already at 1.594 m; along these segments that distance stays between
# 1.14 m and 1.65 m, away from the outer boundary (the elbow singularity, where the arm is
# stretched) and from joint 1's axis, so warm-started Newton-Raphson follows the paper's branch
# from end to end. (CD cannot go further in +y: y = 1.6 at x = -0.25, z = 1.5 is already out of
# reach.)
#
# Beyond the paper, the segments are timed (the Negrean & Crisan paper's polynomial interpolating
# functions, its eq. 36), each with another of the three ways of saying how fast: AB in a given
# 2 s with a quintic profile (at rest, with zero acceleration, at both ends; 0.47 m/s at the
# middle), CD at the tool point's limits of 0.25 m/s and 0.5 m/s^2 with a trapezoidal profile
# (0.5 s accelerating, 1.5 s at 0.25 m/s, 0.5 s braking), and DE as fast as joint limits of
# 20 deg/s and 40 deg/s^2 allow with a quintic profile. The samples stay where they were; each
# gains its time, the joint rates and accelerations and the tool's velocity and acceleration.
trajectories:
  - name: AB
    line: { from: [-0.50, 1.50, 1.50], to: [0.00, 1.50, 1.50] }
    samples: 51
    seed: ["15 deg", "37 deg", "-79 deg"]   # the paper's branch at the first sample
    all_branches: true             # follow AB from every branch too
    timing: { duration: 2 s, profile: quintic }
  - name: CD
    line: { from: [-0.25, 1.05, 1.50], to: [-0.25, 1.55, 1.50] }
    samples: 51
    seed: ["15 deg", "37 deg", "-79 deg"]
    timing: { speed: 0.25 m/s, acceleration: 0.5 m/s^2, profile: trapezoidal }
  - name: DE
    line: { from: [-0.25, 1.55, 1.50], to: [-0.25, 1.55, 1.00] }
    samples: 51
    seed: ["15 deg", "37 deg", "-79 deg"]
    timing: { joint_speed: 20 deg/s, joint_acceleration: 40 deg/s^2, profile: quintic }

# Dynamics (the seed's section 5): the torques of the URDF's inertials (uniform rods, documented
# in robots/rrr.urdf) held still at the points and along the three timed passes, and the torque
# errors of plausible parameter errors: masses known to 2 %, centres of mass to 5 mm, the two
# lengths of the geometry above and a 0.01 deg encoder offset of joint 2. At every sample the
# linear torque error, its worst case (the error band of <trajectory>_torques.png), the RSS, the
# joint-acceleration error M^-1 dtau of the actual robot under the nominal torques and the tool
# acceleration error it causes; their turning values (max, min, where) along each pass.
dynamics:
  gravity: [0, 0, -9.81]               # m/s^2, base frame (the default)
  errors:
    link1.mass: 2%
    link2.mass: 2%
    link3.mass: 2%
    link2.com.y: 5 mm                  # along the rod
    link3.com.y: 5 mm
    joint2.origin.z: 0.05 mm           # L1
    joint3.origin.y: 0.05 mm           # L2
    joint2.q: 0.01 deg                 # encoder zero offset
  # The inverse model at every point: how well must the masses and centres of mass above be
  # known so that the gravity torques are right to 0.5, 2 and 0.5 N m? (By equal errors, every
  # parameter the same relative error; by equal effects, the same share of the torque error.)
  allowed_torque: [0.5 N m, 2 N m, 0.5 N m]
