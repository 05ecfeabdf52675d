#include "core/sim/synthetic_rig.h"

#include <cmath>
#include <random>

#include "core/rotation.h"
#include "core/target.h"

namespace handeye {
namespace {

Eigen::Vector3d UniformInBall(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Vector3d w;
  do {
    w = Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
  } while (w.squaredNorm() > 1.0);
  return w;
}

}  // namespace

bool RigSceneOptions::IsValid(std::string* error) const {
  if (num_cameras < 1 || num_cameras > 16) {
    *error = "cameras: must be 1..16, got " + std::to_string(num_cameras);
    return false;
  }
  if (!(baseline_m > 0.0) || baseline_m > 1.0) {
    *error = "baseline: must be in (0, 1] m";
    return false;
  }
  if (num_views < 3) {
    *error = "views: a rig needs at least 3, got " + std::to_string(num_views);
    return false;
  }
  if (!(pixel_noise >= 0.0)) {
    *error = "pixel_noise: must be >= 0";
    return false;
  }
  return true;
}

Dataset MakeRigScene(const RigSceneOptions& options) {
  std::mt19937_64 geometry(options.geometry_seed);
  std::mt19937_64 noise(options.noise_seed);
  std::normal_distribution<double> pixel(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Dataset d;
  d.setup = options.setup;
  TargetSpec target;
  target.type = TargetType::kChessboard;
  target.cols = 9;
  target.rows = 6;
  target.square = 0.04;
  d.target = target;
  const std::vector<Eigen::Vector3d> corners = CornersInTarget(target);
  const Eigen::Vector3d board_centre(0.5 * (target.cols - 1) * target.square,
                                     0.5 * (target.rows - 1) * target.square,
                                     0.0);
  CameraModel model;
  model.width = 1280;
  model.height = 1024;
  model.fx = model.fy = 1000.0;
  model.cx = 639.5;
  model.cy = 511.5;
  const int n = options.num_cameras;
  // The rig: cameras along x of the rig's centre frame, looking along z.
  std::vector<Rigid3d> centre_from_camera;
  for (int k = 0; k < n; ++k) {
    RigCamera camera;
    camera.id =
        n == 2 ? (k == 0 ? "left" : "right") : "cam" + std::to_string(k);
    camera.model = model;
    d.cameras.push_back(camera);
    centre_from_camera.push_back(Rigid3d::FromRotationTranslation(
        ExpSO3(Eigen::Vector3d(0.0, 0.02 * (k - 0.5 * (n - 1)), 0.0)),
        Eigen::Vector3d((k - 0.5 * (n - 1)) * options.baseline_m, 0.0, 0.0)));
  }
  // Where the rig's centre sits: on the flange (eye_in_hand) or in the
  // cell (eye_to_hand), and the other unknown.
  const bool eih = options.setup == Setup::kEyeInHand;
  const Rigid3d parent_from_centre =
      eih ? Rigid3d::FromRotationTranslation(
                ExpSO3(Eigen::Vector3d(0.1, -0.2, 0.3)),
                Eigen::Vector3d(0.03, -0.02, 0.12))
          : Rigid3d::FromRotationTranslation(
                ExpSO3(Eigen::Vector3d(M_PI * 0.9, 0.2, 0.1)),
                Eigen::Vector3d(0.9, 0.1, 1.2));
  // The board's z axis points away from the cameras (into the board as
  // they see it): OpenCV's convention, so that a detector labels the
  // rendered images as the truth does. The scene is stated in the frame
  // "towards" (z towards the cameras); towards_from_board is a half-turn
  // about the board's middle row, which maps the corners onto each other.
  const Rigid3d towards_from_board(
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())),
      Eigen::Vector3d(0.0, (target.rows - 1) * target.square, 0.0));
  const Rigid3d shared =
      (eih ? Rigid3d::FromRotationTranslation(
                 ExpSO3(Eigen::Vector3d(0.05, 0.1, 1.0)),
                 Eigen::Vector3d(0.8, 0.1, -0.05))
           : Rigid3d::FromRotationTranslation(
                 ExpSO3(Eigen::Vector3d(0.2, -0.1, 0.4)),
                 Eigen::Vector3d(-0.08, 0.05, 0.1))) *
      towards_from_board;
  GroundTruth truth;
  for (int k = 0; k < n; ++k) {
    truth.cameras.emplace_back(d.cameras[k].id,
                               parent_from_centre * centre_from_camera[k]);
  }
  (eih ? truth.world_side : truth.robot_side) = shared;
  (eih ? truth.robot_side : truth.world_side) = truth.cameras.front().second;
  truth.pixel_noise = options.pixel_noise;
  d.ground_truth = truth;

  const Eigen::Matrix3d flip =
      Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal().toDenseMatrix();
  const double max_tilt = options.max_tilt_deg * M_PI / 180.0;
  int made = 0;
  for (int attempt = 0;
       made < options.num_views && attempt < 100 * options.num_views;
       ++attempt) {
    // The rig's centre looks at the board's centre from `distance_m`, its
    // direction tilted up to max_tilt from the normal, rolled at random:
    // stated in the frame with z towards the cameras, then in the board's.
    Eigen::Vector3d w = UniformInBall(&geometry) * max_tilt;
    w.z() = 0.0;
    const double roll = (unit(geometry) - 0.5) * M_PI;
    const double distance =
        options.distance_m * (0.85 + 0.3 * unit(geometry));
    const Eigen::Matrix3d r = ExpSO3(w) * flip *
                              ExpSO3(Eigen::Vector3d(0.0, 0.0, roll));
    const Rigid3d target_from_centre =
        towards_from_board.Inverse() * Rigid3d::FromRotationTranslation(
                             r, board_centre - distance * r.col(2));
    const Rigid3d centre_from_target = target_from_centre.Inverse();
    const Rigid3d base_from_flange =
        eih ? shared * target_from_centre * parent_from_centre.Inverse()
            : parent_from_centre * centre_from_target * shared.Inverse();
    Sample sample;
    char id[16];
    std::snprintf(id, sizeof(id), "%03d", made + 1);
    sample.id = id;
    sample.base_from_flange = base_from_flange;
    for (int k = 0; k < n; ++k) {
      const Rigid3d camera_from_target =
          centre_from_camera[k].Inverse() * centre_from_target;
      CameraView view;
      view.camera = d.cameras[k].id;
      bool inside = true;
      for (size_t c = 0; c < corners.size(); ++c) {
        Eigen::Vector2d uv;
        if (!Project(model, camera_from_target * corners[c], &uv) ||
            uv.x() < 0.0 || uv.y() < 0.0 || uv.x() > model.width - 1.0 ||
            uv.y() > model.height - 1.0) {
          inside = false;
          break;
        }
        uv += options.pixel_noise * Eigen::Vector2d(pixel(noise), pixel(noise));
        view.corners.push_back({static_cast<int>(c), uv});
      }
      if (inside) sample.views.push_back(view);
    }
    if (static_cast<int>(sample.views.size()) == n) {
      d.samples.push_back(sample);
      ++made;
    }
  }
  return d;
}

}  // namespace handeye
