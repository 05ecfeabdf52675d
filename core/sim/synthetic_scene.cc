#include "core/sim/synthetic_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include <glog/logging.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "core/axyb_mapping.h"
#include "core/rotation.h"
#include "core/sim/inverse_kinematics.h"
#include "core/sim/planar_views.h"

namespace handeye {

namespace {

constexpr double kDeg = M_PI / 180.0;

// ---------------------------------------------------------------- random --

Eigen::Matrix3d RotZ(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// A rotation about an axis in the xy plane (azimuth `phi`) by `angle`.
Eigen::Matrix3d InPlaneAxisRotation(double angle, double phi) {
  return ExpSO3(angle * Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.0));
}

// ----------------------------------------------------------------- views --

// Why candidate views were rejected, counted for the error message.
struct Rejections {
  int ik = 0;
  int behind = 0;
  int distance = 0;
  int angle = 0;
  int outside = 0;

  std::string Describe() const {
    std::ostringstream out;
    out << "inverse kinematics failed, singular or beyond the joint limits "
        << ik
        << ", board behind the camera " << behind << ", distance out of range "
        << distance << ", viewing angle too large " << angle
        << ", board not wholly in the image " << outside;
    return out.str();
  }
};

// A candidate camera_from_target (see the header): the line of sight tilted
// by up to max_view_angle (uniform over the spherical cap, hence the sqrt),
// the distance uniform, roll uniform, the board centre off-axis by up to
// max_off_axis (uniform over the disc).
Rigid3d SampleCameraFromTarget(const SceneOptions& o,
                               const Eigen::Vector3d& centre,
                               SceneRandom* rng) {
  const double tilt = o.max_view_angle * std::sqrt(rng->Uniform());
  const double tilt_azimuth = rng->Uniform(0.0, 2.0 * M_PI);
  const double distance = rng->Uniform(o.min_distance, o.max_distance);
  const double roll = rng->Uniform(-o.max_roll, o.max_roll);
  const double off = o.max_off_axis * std::sqrt(rng->Uniform());
  const double off_azimuth = rng->Uniform(0.0, 2.0 * M_PI);
  const Eigen::Matrix3d r_tilt = InPlaneAxisRotation(tilt, tilt_azimuth);
  const Eigen::Matrix3d target_r_camera =
      r_tilt * RotZ(roll) * InPlaneAxisRotation(off, off_azimuth);
  const Eigen::Vector3d camera_in_target = centre - distance * r_tilt.col(2);
  return Rigid3d::FromRotationTranslation(target_r_camera, camera_in_target)
      .Inverse();
}

// The home view: straight on, mid-range, no roll, centred.
Rigid3d HomeCameraFromTarget(const SceneOptions& o,
                             const Eigen::Vector3d& centre) {
  const double distance = 0.5 * (o.min_distance + o.max_distance);
  return Rigid3d(Eigen::Quaterniond::Identity(),
                 -centre + Eigen::Vector3d(0.0, 0.0, distance));
}

// The visibility rules of an accepted view. Returns false and counts the
// reason otherwise.
bool ViewIsVisible(const SceneOptions& o,
                   const CameraModel& camera,
                   const std::vector<Eigen::Vector3d>& corners,
                   const Eigen::Vector3d& centre,
                   const Rigid3d& camera_from_target,
                   Rejections* rejections) {
  // The camera must be on the board's front (-z) side, within the cone.
  const Eigen::Vector3d camera_in_target =
      camera_from_target.Inverse().translation;
  const Eigen::Vector3d line_of_sight = camera_in_target - centre;
  if (!(line_of_sight.z() < 0.0)) {
    ++rejections->behind;
    return false;
  }
  const double distance = (camera_from_target * centre).norm();
  if (distance < o.min_distance || distance > o.max_distance) {
    ++rejections->distance;
    return false;
  }
  const double angle =
      std::atan2(line_of_sight.head<2>().norm(), -line_of_sight.z());
  if (angle > o.max_view_angle) {
    ++rejections->angle;
    return false;
  }
  const double lo_u = o.image_margin, hi_u = camera.width - 1 - o.image_margin;
  const double lo_v = o.image_margin, hi_v = camera.height - 1 - o.image_margin;
  for (const Eigen::Vector3d& corner : corners) {
    const Eigen::Vector3d p = camera_from_target * corner;
    Eigen::Vector2d uv;
    // A wide-angle model sees past 90 deg; its projection refuses what is
    // outside its valid region.
    const bool wide = IsWideAngle(camera.model);
    if (!wide && !(p.z() > 1e-3)) {
      ++rejections->behind;
      return false;
    }
    // Beyond |x|, |y| = z a distortion polynomial may fold back into the
    // image; no sensible view needs that.
    if (!wide && (std::abs(p.x()) > p.z() || std::abs(p.y()) > p.z())) {
      ++rejections->outside;
      return false;
    }
    if (!Project(camera, p, &uv) || uv.x() < lo_u || uv.x() > hi_u ||
        uv.y() < lo_v || uv.y() > hi_v) {
      ++rejections->outside;
      return false;
    }
  }
  return true;
}

// k distinct indices out of [0, n), in the order drawn (partial
// Fisher-Yates).
std::vector<int> SampleWithoutReplacement(int n, int k, SceneRandom* rng) {
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  for (int i = 0; i < k; ++i) {
    const int j = i + static_cast<int>(rng->UniformInt(n - i));
    std::swap(all[i], all[j]);
  }
  all.resize(k);
  return all;
}

std::string SampleId(int index) {
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "%03d", index + 1);
  return buffer;
}

}  // namespace

// ---------------------------------------------------------------- scene --

bool SynthesizeScene(const SceneOptions& options,
                     Dataset* dataset,
                     SceneTruth* truth,
                     std::string* error) {
  CHECK(dataset != nullptr);
  std::string message;
  if (!options.IsValid(&message)) {
    if (error != nullptr) *error = "invalid scene options: " + message;
    return false;
  }
  SceneRandom rng(options.seed);
  const Setup setup = options.setup;
  const int n = options.robot.NumJoints();

  CameraModel camera = options.camera;
  if (options.distortion && camera.distortion.empty()) {
    camera.model = CameraModelType::kOpenCv;
    camera.distortion = DefaultSceneDistortion();
  }
  const std::vector<Eigen::Vector3d> corners = CornersInTarget(options.target);
  const Eigen::Vector3d centre = BoardCentre(corners);

  // The true robot: every DH parameter perturbed (always drawn, so the rest
  // of the stream does not depend on whether the noise is zero).
  SceneTruth local;
  SceneTruth& t = truth != nullptr ? *truth : local;
  t = SceneTruth();
  t.setup = setup;
  t.camera = camera;
  t.robot = options.robot;
  const int per_joint = KinematicParametersPerJoint(options.robot);
  t.dh_offsets.assign(per_joint * n, 0.0);
  for (int k = 0; k < per_joint * n; ++k) {
    t.dh_offsets[k] =
        rng.Gaussian(KinematicParameterIsAngle(options.robot, k)
                         ? options.dh_noise_angle
                         : options.dh_noise_length);
  }
  t.robot = ApplyKinematicOffsets(options.robot, t.dh_offsets);
  const RobotModel& true_robot = t.robot;

  // The two unknowns.
  const std::vector<double> home =
      options.home_joints.empty() ? DefaultHomeJoints(setup, options.robot)
                                  : options.home_joints;
  // Fewer than six joints cannot realise a sampled view: such a robot (a
  // positioner) samples its joints instead, uniformly within its limits
  // (else home +- pi), and keeps the visible views.
  // A chain with parallel axes (a SCARA) turns about one axis only: its
  // views are sampled as turns and shifts of the moving frame
  // (core/sim/planar_views.h) and realised by inverse kinematics.
  const bool planar = IsPlanarChain(options.robot);
  const bool joint_space = n < 6 && !planar;
  t.robot_side = options.robot_side.has_value()
                     ? *options.robot_side
                     : DefaultRobotSide(setup, options.target);
  const Rigid3d& x = t.robot_side;
  const Rigid3d home_pose = ForwardKinematics(true_robot, home);
  const Rigid3d home_view = HomeCameraFromTarget(options, centre);
  t.world_side = setup == Setup::kEyeInHand
                     ? home_pose * x * home_view
                     : home_pose * x * home_view.Inverse();
  // A bumped camera: moved in its own frame after the cell was laid out.
  Rigid3d& camera_pose =
      setup == Setup::kEyeInHand ? t.robot_side : t.world_side;
  camera_pose.translation += camera_pose.rotation * options.camera_shift;
  const Rigid3d& y = t.world_side;

  // Views: sample, solve IK on the true robot, keep the visible ones.
  Rejections rejections;
  const int max_attempts = options.views * options.max_attempts_per_view;
  while (static_cast<int>(t.views.size()) < options.views &&
         t.attempts < max_attempts) {
    ++t.attempts;
    if (joint_space) {
      std::vector<double> q(n);
      for (int i = 0; i < n; ++i) {
        const DhJoint& joint = options.robot.joints[i];
        double lo = home[i] - M_PI, hi = home[i] + M_PI;
        if (joint.has_limits) {
          lo = std::max(lo, joint.lower);
          hi = std::min(hi, joint.upper);
        }
        q[i] = rng.Uniform(lo, hi);
      }
      SceneView view;
      view.true_joints = q;
      view.base_from_flange = ForwardKinematics(true_robot, q);
      view.camera_from_target =
          SceneCameraFromTarget(setup, x, y, view.base_from_flange);
      if (!ViewIsVisible(options, camera, corners, centre,
                         view.camera_from_target, &rejections)) {
        continue;
      }
      view.id = SampleId(static_cast<int>(t.views.size()));
      t.views.push_back(std::move(view));
      continue;
    }
    Rigid3d wanted, goal;
    if (planar) {
      // The pivot: the camera's centre (eye_in_hand) or the board's.
      const Rigid3d moving = home_pose * x;
      const Eigen::Vector3d pivot = setup == Setup::kEyeInHand
                                        ? moving.translation
                                        : moving * centre;
      goal = SamplePlanarFlangePose(home_pose, x,
                                    PlanarChainAxis(true_robot), pivot,
                                    PlanarViewRange(), &rng);
      wanted = SceneCameraFromTarget(setup, x, y, goal);
    } else {
      wanted = SampleCameraFromTarget(options, centre, &rng);
      goal = setup == Setup::kEyeInHand ? y * wanted.Inverse() * x.Inverse()
                                        : y * wanted * x.Inverse();
    }
    // A converged IK realises `wanted` to 1e-10, so an invisible candidate
    // is refused before the (costlier) IK; the view is checked again below
    // on the pose actually reached.
    if (!ViewIsVisible(options, camera, corners, centre, wanted, &rejections)) {
      continue;
    }
    std::vector<double> q;
    if (!SolveInverseKinematics(true_robot, goal, home, &q)) {
      ++rejections.ik;
      continue;
    }
    bool within_limits = true;
    for (int i = 0; i < n; ++i) {
      // A margin for the encoder noise added to the reported joints.
      const DhJoint& joint = options.robot.joints[i];
      const double margin = 4.0 * options.joint_noise;
      within_limits &= JointReadingInRange(joint, q[i]) &&
                       (!joint.has_limits ||
                        (q[i] - margin >= joint.lower &&
                         q[i] + margin <= joint.upper));
    }
    if (!within_limits) {
      ++rejections.ik;
      continue;
    }
    SceneView view;
    view.true_joints = q;
    view.base_from_flange = ForwardKinematics(true_robot, q);
    view.camera_from_target =
        SceneCameraFromTarget(setup, x, y, view.base_from_flange);
    if (!ViewIsVisible(options,
                       camera,
                       corners,
                       centre,
                       view.camera_from_target,
                       &rejections)) {
      continue;
    }
    view.id = SampleId(static_cast<int>(t.views.size()));
    t.views.push_back(std::move(view));
  }
  if (static_cast<int>(t.views.size()) < options.views) {
    if (error != nullptr) {
      std::ostringstream out;
      out << "found only " << t.views.size() << " of " << options.views
          << " views in " << t.attempts
          << " attempts; rejected: " << rejections.Describe()
          << ". Widen the distance range or the angles, or check that the "
             "home configuration reaches the board";
      *error = out.str();
    }
    return false;
  }
  const int num_views = options.views;

  // Bad views: one joint off by 5-10 deg.
  for (int index :
       SampleWithoutReplacement(num_views, options.bad_views, &rng)) {
    SceneView& view = t.views[index];
    view.bad = true;
    view.bad_joint = static_cast<int>(rng.UniformInt(n));
    const double sign = rng.Uniform() < 0.5 ? -1.0 : 1.0;
    view.bad_offset = sign * rng.Uniform(5.0 * kDeg, 10.0 * kDeg);
  }

  // What the robot reports.
  dataset->setup = setup;
  dataset->camera = camera;
  dataset->target = options.target;
  dataset->robot.reset();
  if (options.use_joints) dataset->robot = options.robot;
  dataset->samples.assign(num_views, Sample());
  for (int v = 0; v < num_views; ++v) {
    SceneView& view = t.views[v];
    Sample& sample = dataset->samples[v];
    sample.id = view.id;
    view.reported_joints = view.true_joints;
    for (int i = 0; i < n; ++i) {
      view.reported_joints[i] += rng.Gaussian(options.joint_noise);
    }
    if (view.bad) view.reported_joints[view.bad_joint] += view.bad_offset;
    const Eigen::Vector3d rotation_noise =
        rng.GaussianVector(options.pose_noise_rotation);
    const Eigen::Vector3d translation_noise =
        rng.GaussianVector(options.pose_noise_translation);
    if (options.use_joints) {
      sample.joints = view.reported_joints;
    } else {
      // R <- R Exp(w), t <- t + dt: the tangent of io/formats/FORMATS.md.
      Rigid3d pose = ForwardKinematics(options.robot, view.reported_joints);
      pose = Rigid3d::FromRotationTranslation(
          pose.RotationMatrix() * ExpSO3(rotation_noise),
          pose.translation + translation_noise);
      sample.base_from_flange = pose;
    }
  }

  // Corners: true projection + noise.
  for (int v = 0; v < num_views; ++v) {
    const SceneView& view = t.views[v];
    Sample& sample = dataset->samples[v];
    sample.corners.resize(corners.size());
    for (size_t k = 0; k < corners.size(); ++k) {
      Eigen::Vector2d uv;
      CHECK(Project(camera, view.camera_from_target * corners[k], &uv));
      uv.x() += rng.Gaussian(options.pixel_noise);
      uv.y() += rng.Gaussian(options.pixel_noise);
      sample.corners[k].id = static_cast<int>(k);
      sample.corners[k].uv = uv;
    }
  }

  // Outliers: an exact share of all corners, each moved by outlier_px in a
  // random direction (turned back inwards on an axis that would leave the
  // image).
  const int per_view = static_cast<int>(corners.size());
  const int total = num_views * per_view;
  const int num_outliers =
      static_cast<int>(std::lround(options.outlier_fraction * total));
  for (int flat : SampleWithoutReplacement(total, num_outliers, &rng)) {
    const int v = flat / per_view, k = flat % per_view;
    const double direction = rng.Uniform(0.0, 2.0 * M_PI);
    Eigen::Vector2d shift =
        options.outlier_px *
        Eigen::Vector2d(std::cos(direction), std::sin(direction));
    Eigen::Vector2d& uv = dataset->samples[v].corners[k].uv;
    if (uv.x() + shift.x() < 0.0 || uv.x() + shift.x() > camera.width - 1)
      shift.x() = -shift.x();
    if (uv.y() + shift.y() < 0.0 || uv.y() + shift.y() > camera.height - 1)
      shift.y() = -shift.y();
    uv += shift;
    t.views[v].outlier_ids.push_back(k);
  }
  for (SceneView& view : t.views) {
    std::sort(view.outlier_ids.begin(), view.outlier_ids.end());
  }

  // A detector returns nothing outside the image: drop such corners (only
  // possible with a tiny image_margin and large noise).
  t.num_corners = 0;
  t.num_outliers = 0;
  for (int v = 0; v < num_views; ++v) {
    std::vector<CornerObservation>& observed = dataset->samples[v].corners;
    std::vector<int>& outliers = t.views[v].outlier_ids;
    std::vector<CornerObservation> kept;
    kept.reserve(observed.size());
    for (const CornerObservation& c : observed) {
      const bool inside = c.uv.x() >= -0.5 && c.uv.x() < camera.width - 0.5 &&
                          c.uv.y() >= -0.5 && c.uv.y() < camera.height - 0.5;
      if (inside) {
        kept.push_back(c);
      } else {
        outliers.erase(std::remove(outliers.begin(), outliers.end(), c.id),
                       outliers.end());
      }
    }
    observed = std::move(kept);
    t.num_corners += static_cast<int>(observed.size());
    t.num_outliers += static_cast<int>(outliers.size());
  }

  GroundTruth ground_truth;
  ground_truth.robot_side = x;
  ground_truth.world_side = y;
  if (options.use_joints) ground_truth.robot = true_robot;
  ground_truth.camera = camera;
  ground_truth.pixel_noise = options.pixel_noise;
  dataset->ground_truth = ground_truth;
  return true;
}

}  // namespace handeye
