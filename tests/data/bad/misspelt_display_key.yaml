# lenght is a misspelling of length (display has two keys: serde says "expected `angle` or `length`")
robot:
  urdf: ../../../robots/rrr.urdf
  tip: link3
display:
  angle: deg
  lenght: mm
allowed:
  x: 7.5 mm
  y: 7.5 mm
  z: 12.5 mm
points:
  - name: P0
    position: [-0.25, 1.50, 1.50]
