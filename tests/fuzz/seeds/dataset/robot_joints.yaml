format: handeye-dataset/1
setup: eye_to_hand
robot:
  convention: modified_dh
  joints:
    - {a: 0, alpha: 0, d: 0, theta: 0}
    - {a: 0.155, alpha: -1.5707963267948966, d: 0, theta: 0}
    - {a: 0.36, alpha: 0, d: 0, theta: 0}
  base_from_link0: {t: [0, 0, 0.1], q_wxyz: [1, 0, 0, 0]}
  last_from_flange: {t: [0, 0, 0.05], rotvec: [0, 0, 0]}
camera: {width: 1600, height: 1200, model: pinhole, intrinsics: [1400, 1400, 799.5, 599.5]}
target: {type: charuco, cols: 5, rows: 7, square: 0.03, marker: 0.022, dictionary: DICT_6X6_250}
samples:
  - {id: a, joints: [0.1, -0.2, 0.3], corners: [[0, 10, 20], [23, 40, 50]]}
  - {id: b, joints: [0.2, -0.1, 0.4], image: images/b.png}
ground_truth:
  flange_from_target: {t: [0, 0, 0.1], q_wxyz: [1, 0, 0, 0]}
  base_from_camera: {t: [1, 0, 0.5], rotvec: [0, 1.5, 0]}
  pixel_noise: 0.3
