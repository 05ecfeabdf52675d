format: handeye-result/1
setup: eye_to_hand
dataset: {path: d.yaml, sha256: ""}
closed_form:
  method: shah
  flange_from_target:
    matrix: [[1, 0, 0, 0.1], [0, 1, 0, 0], [0, 0, 1, 0.05], [0, 0, 0, 1]]
  base_from_camera:
    t: [1.0, 0.0, 1.2]
    rotvec: [3.14159, 0, 0]
  diagnostics: {singular_values: [1, 1, 1, 0.5], status: weak, message: "small rotations"}
residuals: {rms_px: 1.5, median_px: 1.2, p95_px: 3.0, samples: []}
