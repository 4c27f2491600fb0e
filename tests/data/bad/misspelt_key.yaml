# positon is a misspelling of position
robot:
  urdf: ../../../robots/rrr.urdf
  tip: link3
  tool:
    xyz: [0.15, 0.60, 0.40]
allowed:
  x: 7.5 mm
  y: 7.5 mm
  z: 12.5 mm
points:
  - name: P0
    positon: [-0.25, 1.50, 1.50]
