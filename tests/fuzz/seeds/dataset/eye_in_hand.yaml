format: handeye-dataset/1
setup: eye_in_hand
units: {length: mm, angle: deg}
camera: {width: 640, height: 480, model: opencv, intrinsics: [600, 600, 320, 240], distortion: [0.1, -0.05, 0, 0, 0]}
target: {type: chessboard, cols: 9, rows: 6, square: 23.6}
samples:
  - id: "001"
    base_from_flange: {t: [500, 100, 400], rotvec: [180, 0, 0]}
    corners: [[0, 100.5, 120.25], [1, 130.0, 121.0], [9, 101.0, 150.0]]
  - id: "002"
    base_from_flange: {t: [510, 90, 410], q_wxyz: [0.0, 1.0, 0.0, 0.0]}
    camera_from_target: {t: [10, 20, 500], q_xyzw: [0, 0, 0, 1]}
  - id: "003"
    base_from_flange: {matrix: [[1, 0, 0, 500], [0, -1, 0, 0], [0, 0, -1, 300], [0, 0, 0, 1]]}
    camera_from_target: {t: [0, 0, 450], rotvec: [5, 0, 0]}
