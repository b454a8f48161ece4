%YAML:1.0
---
# "color" for "colour" and plain number lists for the matrices
depth_unit_mm: 1
depth:
   width: 64
   height: 48
   fx: 52.5
   fy: 52.5
   cx: 31.5
   cy: 23.5
   k1: 0
   k2: 0
   p1: 0
   p2: 0
   k3: 0
color:
   width: 80
   height: 60
   fx: 60.
   fy: 60.
   cx: 39.5
   cy: 29.5
   k1: 0.01
   k2: -0.002
   p1: 0.
   p2: 0.
   k3: 0.
rotation: [ 1, 0, 0, 0, 1, 0, 0, 0, 1 ]
translation: [ 0.025, 0, 0 ]
