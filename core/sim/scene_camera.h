// Typical lenses for the synthetic scenes: a camera of each model with the
// coefficients such a lens has and the focal length that gives the field of
// view asked for.
#ifndef HANDEYE_CORE_SIM_SCENE_CAMERA_H_
#define HANDEYE_CORE_SIM_SCENE_CAMERA_H_

#include <string>

#include "core/camera.h"

namespace handeye {

// The coefficients of a typical lens of the model (kannala_brandt k1..k4
// 0.02, -0.005, 0.001, -0.0002; double_sphere xi -0.2, alpha 0.6; eucm
// alpha 0.6, beta 1.1; mei xi 1.2, k1 -0.15, k2 0.03, p1 2e-4, p2 -1e-4;
// opencv the default scene distortion; pinhole none).
std::vector<double> TypicalDistortion(CameraModelType model);

// A width x height camera of `model` with TypicalDistortion, the principal
// point at the image centre, fx = fy chosen so that the ray fov_deg / 2
// off the axis lands on the left and right edges of the image (the
// horizontal field of view is fov_deg). Fails (false, *error) for a field
// of view the model cannot reach (pinhole and opencv: under 170 deg; the
// others: where the ray leaves the model's valid region, at most 220 deg).
bool SceneCameraForFov(CameraModelType model, double fov_deg, int width,
                       int height, CameraModel* camera, std::string* error);

}  // namespace handeye

#endif  // HANDEYE_CORE_SIM_SCENE_CAMERA_H_
