# mmm is not a unit (mm is)
robot:
  urdf: ../../../robots/rrr.urdf
  tip: link3
allowed:
  x: 7.5 mm
  y: 7.5 mmm
  z: 12.5 mm
points:
  - name: P0
    position: [-0.25, 1.50, 1.50]
