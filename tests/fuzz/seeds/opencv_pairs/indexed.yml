%YAML:1.0
---
frameCount: 2
T1_0: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 1., 0., 0., 0.5, 0., 1., 0., 0., 0., 0., 1., 0.4, 0., 0., 0., 1. ]
T2_0: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 1., 0., 0., 0., 0., -1., 0., 0., 0., 0., -1., 0.5, 0., 0., 0., 1. ]
T1_1: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 1., 0., 0., 0., 0., -1., 0., 0., 0., 0., -1., 0.5, 0., 0., 0., 1. ]
T2_1: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 1., 0., 0., 0.5, 0., 1., 0., 0., 0., 0., 1., 0.4, 0., 0., 0., 1. ]
