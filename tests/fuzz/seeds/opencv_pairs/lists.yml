%YAML:1.0
---
gripper2base:
   - !!opencv-matrix
      rows: 4
      cols: 4
      dt: d
      data: [ 1., 0., 0., 0.5, 0., 1., 0., 0., 0., 0., 1., 0.4, 0., 0., 0., 1. ]
   - !!opencv-matrix
      rows: 4
      cols: 4
      dt: d
      data: [ 1., 0., 0., 0., 0., -1., 0., 0., 0., 0., -1., 0.5, 0., 0., 0., 1. ]
target2cam:
   - !!opencv-matrix
      rows: 4
      cols: 4
      dt: d
      data: [ 1., 0., 0., 0., 0., -1., 0., 0., 0., 0., -1., 0.5, 0., 0., 0., 1. ]
   - !!opencv-matrix
      rows: 4
      cols: 4
      dt: d
      data: [ 1., 0., 0., 0.5, 0., 1., 0., 0., 0., 0., 1., 0.4, 0., 0., 0., 1. ]
