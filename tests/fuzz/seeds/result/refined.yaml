format: handeye-result/1
setup: eye_in_hand
dataset: {path: dataset.yaml, sha256: 0f3c1a2b4d5e6f708192a3b4c5d6e7f8091a2b3c4d5e6f708192a3b4c5d6e7f8}
closed_form:
  method: dq_two_step
  flange_from_camera:
    t: [0.01, -0.02, 0.08]
    q_wxyz: [0.7071067811865476, 0, 0, 0.7071067811865476]
  base_from_target:
    t: [0.6, 0.1, 0.0]
    q_wxyz: [1, 0, 0, 0]
  diagnostics:
    singular_values: [2.1, 1.7, 0.9, 0.01]
    status: ok
    message: ""
refined:
  flange_from_camera:
    t: [0.0101, -0.0199, 0.0802]
    q_wxyz: [0.7071067811865476, 0, 0, 0.7071067811865476]
  base_from_target:
    t: [0.6002, 0.0998, 0.0001]
    q_wxyz: [1, 0, 0, 0]
uncertainty:
  sigma_px: 0.31
  parameters:
    - {name: flange_from_camera.rx, value: 0.0, std: 0.01, unit: deg}
    - {name: flange_from_camera.tx, value: 10.1, std: 0.2, unit: mm}
  covariance:
    labels: [flange_from_camera.rx, flange_from_camera.tx]
    matrix: [[3.0e-8, 0], [0, 4.0e-8]]
  fixed: [{name: robot.joint1.theta, reason: "not separable from base_from_target"}]
residuals:
  rms_px: 0.32
  median_px: 0.27
  p95_px: 0.61
  samples:
    - {id: "001", rms_px: 0.3, corners: 54, status: used, reason: ""}
    - {id: "002", rms_px: 2.5, corners: 54, status: rejected, reason: "view residual"}
solver: {iterations: 7, termination: converged, seconds: 0.01}
exports:
  matrix.flange_from_camera: "[[0, -1, 0, 0.0101], [1, 0, 0, -0.0199], [0, 0, 1, 0.0802], [0, 0, 0, 1]]"
