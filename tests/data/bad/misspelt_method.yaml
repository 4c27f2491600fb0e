# equal-error is a misspelling of the method equal-errors
robot:
  urdf: ../../../robots/rrr.urdf
  tip: link3
allowed:
  x: 7.5 mm
  y: 7.5 mm
  z: 12.5 mm
methods: [equal-error]
points:
  - name: P0
    position: [-0.25, 1.50, 1.50]
