# a trajectory needs at least 2 samples
robot:
  urdf: ../../../robots/rrr.urdf
  tip: link3
  tool:
    xyz: [0.15, 0.60, 0.40]
allowed:
  x: 7.5 mm
  y: 7.5 mm
  z: 12.5 mm
trajectories:
  - name: AB
    line: { from: [-0.50, 1.50, 1.50], to: [0.00, 1.50, 1.50] }
    samples: 1
