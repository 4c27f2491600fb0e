# the trajectory has neither line nor waypoints nor joint_path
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
    samples: 11
