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

std::string RigCameraId(int index, int count) {
  if (count == 2) return index == 0 ? "left" : "right";
  return "cam" + std::to_string(index);
}

// What every step of the scene shares: the options, the camera with its
// distortion, the board, the home configuration and the two streams.
struct SceneBuild {
  const SceneOptions& o;
  CameraModel camera;
  std::vector<Eigen::Vector3d> corners;
  Eigen::Vector3d centre;
  std::vector<double> home;
  SceneRandom* rng;    // the geometry
  SceneRandom* noise;  // the robot report, pixel noise and outliers
};

// The true robot: every DH parameter perturbed (always drawn, so the rest
// of the stream does not depend on whether the noise is zero).
void DrawTrueRobot(const SceneBuild& b, SceneTruth* t) {
  const SceneOptions& o = b.o;
  const int n = o.robot.NumJoints();
  const int per_joint = KinematicParametersPerJoint(o.robot);
  t->dh_offsets.assign(per_joint * n, 0.0);
  for (int k = 0; k < per_joint * n; ++k) {
    t->dh_offsets[k] = b.rng->Gaussian(KinematicParameterIsAngle(o.robot, k)
                                           ? o.dh_noise_angle
                                           : o.dh_noise_length);
  }
  t->robot = ApplyKinematicOffsets(o.robot, t->dh_offsets);
}

// The rig's cameras in camera 0's frame: camera k at k * baseline along x,
// turned about y towards camera 0's optical axis at the home distance.
std::vector<SceneCamera> LayOutRig(const SceneOptions& o) {
  const double home_distance = 0.5 * (o.min_distance + o.max_distance);
  std::vector<SceneCamera> cameras(o.cameras);
  for (int k = 0; k < o.cameras; ++k) {
    cameras[k].id = o.cameras == 1 ? "camera" : RigCameraId(k, o.cameras);
    const double offset = k * o.baseline;
    cameras[k].camera0_from_camera = Rigid3d::FromRotationTranslation(
        ExpSO3(Eigen::Vector3d(0.0, -std::atan2(offset, home_distance), 0.0)),
        Eigen::Vector3d(offset, 0.0, 0.0));
  }
  return cameras;
}

// The two unknowns of camera 0, fixed by the home view (see the header),
// and the bumped camera.
void LayOutCell(const SceneBuild& b, SceneTruth* t) {
  const SceneOptions& o = b.o;
  t->robot_side = o.robot_side.has_value()
                      ? *o.robot_side
                      : DefaultRobotSide(o.setup, o.target);
  const Rigid3d home_pose = ForwardKinematics(t->robot, b.home);
  const Rigid3d home_view = HomeCameraFromTarget(o, b.centre);
  t->world_side = o.setup == Setup::kEyeInHand
                      ? home_pose * t->robot_side * home_view
                      : home_pose * t->robot_side * home_view.Inverse();
  // A bumped camera: moved in its own frame after the cell was laid out.
  Rigid3d& camera_pose =
      o.setup == Setup::kEyeInHand ? t->robot_side : t->world_side;
  camera_pose.translation += camera_pose.rotation * o.camera_shift;
  t->cameras = LayOutRig(o);
}

// ViewIsVisible for every camera of the rig, camera 0 seeing the target at
// camera0_from_target.
bool RigSeesTheBoard(const SceneBuild& b, const SceneTruth& t,
                     const Rigid3d& camera0_from_target,
                     Rejections* rejections) {
  for (size_t k = 0; k < t.cameras.size(); ++k) {
    const Rigid3d camera_from_target =
        k == 0 ? camera0_from_target
               : t.cameras[k].camera0_from_camera.Inverse() *
                     camera0_from_target;
    if (!ViewIsVisible(b.o, b.camera, b.corners, b.centre, camera_from_target,
                       rejections)) {
      return false;
    }
  }
  return true;
}

// Keeps the view at joints q (true robot) when the rig sees the board.
bool AcceptView(const SceneBuild& b, const std::vector<double>& q,
                SceneTruth* t, Rejections* rejections) {
  SceneView view;
  view.true_joints = q;
  view.base_from_flange = ForwardKinematics(t->robot, q);
  view.camera_from_target = SceneCameraFromTarget(
      b.o.setup, t->robot_side, t->world_side, view.base_from_flange);
  if (!RigSeesTheBoard(b, *t, view.camera_from_target, rejections)) {
    return false;
  }
  view.id = SampleId(static_cast<int>(t->views.size()));
  t->views.push_back(std::move(view));
  return true;
}

// A chain of fewer than six joints (a positioner): joints uniform within
// the limits (else home +- pi).
void TryJointSpaceView(const SceneBuild& b, SceneTruth* t,
                       Rejections* rejections) {
  const int n = b.o.robot.NumJoints();
  std::vector<double> q(n);
  for (int i = 0; i < n; ++i) {
    const DhJoint& joint = b.o.robot.joints[i];
    double lo = b.home[i] - M_PI, hi = b.home[i] + M_PI;
    if (joint.has_limits) {
      lo = std::max(lo, joint.lower);
      hi = std::min(hi, joint.upper);
    }
    q[i] = b.rng->Uniform(lo, hi);
  }
  AcceptView(b, q, t, rejections);
}

// A sampled view realised by inverse kinematics on the true robot: a
// planar chain's turn and shift of the moving frame, else a sampled
// camera_from_target.
void TryIkView(const SceneBuild& b, SceneTruth* t, Rejections* rejections) {
  const SceneOptions& o = b.o;
  const Setup setup = o.setup;
  const Rigid3d& x = t->robot_side;
  const Rigid3d& y = t->world_side;
  Rigid3d wanted, goal;
  if (IsPlanarChain(o.robot)) {
    // The pivot: the camera's centre (eye_in_hand) or the board's.
    const Rigid3d home_pose = ForwardKinematics(t->robot, b.home);
    const Rigid3d moving = home_pose * x;
    const Eigen::Vector3d pivot = setup == Setup::kEyeInHand
                                      ? moving.translation
                                      : moving * b.centre;
    goal = SamplePlanarFlangePose(home_pose, x, PlanarChainAxis(t->robot),
                                  pivot, PlanarViewRange(), b.rng);
    wanted = SceneCameraFromTarget(setup, x, y, goal);
  } else {
    wanted = SampleCameraFromTarget(o, b.centre, b.rng);
    goal = setup == Setup::kEyeInHand ? y * wanted.Inverse() * x.Inverse()
                                      : y * wanted * x.Inverse();
  }
  // A converged IK realises `wanted` to 1e-10, so an invisible candidate
  // is refused before the (costlier) IK; the view is checked again on the
  // pose actually reached.
  if (!RigSeesTheBoard(b, *t, wanted, rejections)) return;
  std::vector<double> q;
  if (!SolveInverseKinematics(t->robot, goal, b.home, &q)) {
    ++rejections->ik;
    return;
  }
  bool within_limits = true;
  for (int i = 0; i < o.robot.NumJoints(); ++i) {
    // A margin for the encoder noise added to the reported joints.
    const DhJoint& joint = o.robot.joints[i];
    const double margin = 4.0 * o.joint_noise;
    within_limits &= JointReadingInRange(joint, q[i]) &&
                     (!joint.has_limits || (q[i] - margin >= joint.lower &&
                                            q[i] + margin <= joint.upper));
  }
  if (!within_limits) {
    ++rejections->ik;
    return;
  }
  AcceptView(b, q, t, rejections);
}

// Views: sample, keep the visible ones, up to views * max_attempts_per_view
// candidates. False with *error counting the rejections when too few.
bool FindViews(const SceneBuild& b, SceneTruth* t, std::string* error) {
  const SceneOptions& o = b.o;
  const bool joint_space =
      o.robot.NumJoints() < 6 && !IsPlanarChain(o.robot);
  Rejections rejections;
  const int max_attempts = o.views * o.max_attempts_per_view;
  if (o.home_view_first) {
    ++t->attempts;
    if (!AcceptView(b, b.home, t, &rejections)) {
      if (error != nullptr) {
        *error = "the home view is not visible: " + rejections.Describe();
      }
      return false;
    }
  }
  while (static_cast<int>(t->views.size()) < o.views &&
         t->attempts < max_attempts) {
    ++t->attempts;
    if (joint_space) {
      TryJointSpaceView(b, t, &rejections);
    } else {
      TryIkView(b, t, &rejections);
    }
  }
  if (static_cast<int>(t->views.size()) == o.views) return true;
  if (error != nullptr) {
    std::ostringstream out;
    out << "found only " << t->views.size() << " of " << o.views
        << " views in " << t->attempts
        << " attempts; rejected: " << rejections.Describe()
        << ". Widen the distance range or the angles, or check that the "
           "home configuration reaches the board";
    if (o.cameras > 1) {
      out << " (every one of the " << o.cameras
          << " cameras must see the whole board)";
    }
    *error = out.str();
  }
  return false;
}

// Bad views: one joint off by 5-10 deg.
void SpoilBadViews(const SceneBuild& b, SceneTruth* t) {
  const int n = b.o.robot.NumJoints();
  for (int index : SampleWithoutReplacement(static_cast<int>(t->views.size()),
                                            b.o.bad_views, b.rng)) {
    SceneView& view = t->views[index];
    view.bad = true;
    view.bad_joint = static_cast<int>(b.rng->UniformInt(n));
    const double sign = b.rng->Uniform() < 0.5 ? -1.0 : 1.0;
    view.bad_offset = sign * b.rng->Uniform(5.0 * kDeg, 10.0 * kDeg);
  }
}

// What the robot reports, once per sample.
void ReportRobot(const SceneBuild& b, SceneTruth* t,
                 std::vector<Sample>* samples) {
  const SceneOptions& o = b.o;
  for (size_t v = 0; v < t->views.size(); ++v) {
    SceneView& view = t->views[v];
    Sample& sample = (*samples)[v];
    sample.id = view.id;
    view.reported_joints = view.true_joints;
    for (double& joint : view.reported_joints) {
      joint += b.noise->Gaussian(o.joint_noise);
    }
    if (view.bad) view.reported_joints[view.bad_joint] += view.bad_offset;
    const Eigen::Vector3d rotation_noise =
        b.noise->GaussianVector(o.pose_noise_rotation);
    const Eigen::Vector3d translation_noise =
        b.noise->GaussianVector(o.pose_noise_translation);
    if (o.use_joints) {
      sample.joints = view.reported_joints;
    } else {
      // R <- R Exp(w), t <- t + dt: the tangent of io/formats/FORMATS.md.
      Rigid3d pose = ForwardKinematics(o.robot, view.reported_joints);
      pose = Rigid3d::FromRotationTranslation(
          pose.RotationMatrix() * ExpSO3(rotation_noise),
          pose.translation + translation_noise);
      sample.base_from_flange = pose;
    }
  }
}

// Corners: true projection + noise, each camera's into the sample's view
// of it.
void ObserveCorners(const SceneBuild& b, const SceneTruth& t,
                    std::vector<Sample>* samples) {
  for (size_t v = 0; v < t.views.size(); ++v) {
    Sample& sample = (*samples)[v];
    sample.views.assign(t.cameras.size(), CameraView());
    for (size_t c = 0; c < t.cameras.size(); ++c) {
      const Rigid3d camera_from_target =
          t.CameraFromTarget(static_cast<int>(v), static_cast<int>(c));
      CameraView& view = sample.views[c];
      view.camera = t.cameras[c].id;
      view.corners.resize(b.corners.size());
      for (size_t k = 0; k < b.corners.size(); ++k) {
        Eigen::Vector2d uv;
        CHECK(Project(b.camera, camera_from_target * b.corners[k], &uv));
        uv.x() += b.noise->Gaussian(b.o.pixel_noise);
        uv.y() += b.noise->Gaussian(b.o.pixel_noise);
        view.corners[k].id = static_cast<int>(k);
        view.corners[k].uv = uv;
      }
    }
  }
}

// Outliers: an exact share of all corners, each moved by outlier_px in a
// random direction (turned back inwards on an axis that would leave the
// image).
void DisplaceOutliers(const SceneBuild& b, SceneTruth* t,
                      std::vector<Sample>* samples) {
  const int per_view = static_cast<int>(b.corners.size());
  const int per_sample = per_view * static_cast<int>(t->cameras.size());
  const int total = static_cast<int>(t->views.size()) * per_sample;
  const int num_outliers =
      static_cast<int>(std::lround(b.o.outlier_fraction * total));
  for (SceneView& view : t->views) {
    view.outlier_ids.assign(t->cameras.size(), std::vector<int>());
  }
  for (int flat : SampleWithoutReplacement(total, num_outliers, b.noise)) {
    const int v = flat / per_sample;
    const int c = flat % per_sample / per_view, k = flat % per_view;
    const double direction = b.noise->Uniform(0.0, 2.0 * M_PI);
    Eigen::Vector2d shift =
        b.o.outlier_px *
        Eigen::Vector2d(std::cos(direction), std::sin(direction));
    Eigen::Vector2d& uv = (*samples)[v].views[c].corners[k].uv;
    if (uv.x() + shift.x() < 0.0 || uv.x() + shift.x() > b.camera.width - 1)
      shift.x() = -shift.x();
    if (uv.y() + shift.y() < 0.0 || uv.y() + shift.y() > b.camera.height - 1)
      shift.y() = -shift.y();
    uv += shift;
    t->views[v].outlier_ids[c].push_back(k);
  }
  for (SceneView& view : t->views) {
    for (std::vector<int>& ids : view.outlier_ids) {
      std::sort(ids.begin(), ids.end());
    }
  }
}

// A detector returns nothing outside the image: drop such corners (only
// possible with a tiny image_margin and large noise).
void DropCornersOutside(const CameraModel& camera, SceneTruth* t,
                        std::vector<Sample>* samples) {
  t->num_corners = 0;
  t->num_outliers = 0;
  for (size_t v = 0; v < t->views.size(); ++v) {
    for (size_t c = 0; c < t->cameras.size(); ++c) {
      std::vector<CornerObservation>& observed = (*samples)[v].views[c].corners;
      std::vector<int>& outliers = t->views[v].outlier_ids[c];
      std::vector<CornerObservation> kept;
      kept.reserve(observed.size());
      for (const CornerObservation& o : observed) {
        const bool inside = o.uv.x() >= -0.5 && o.uv.x() < camera.width - 0.5 &&
                            o.uv.y() >= -0.5 && o.uv.y() < camera.height - 0.5;
        if (inside) {
          kept.push_back(o);
        } else {
          outliers.erase(std::remove(outliers.begin(), outliers.end(), o.id),
                         outliers.end());
        }
      }
      observed = std::move(kept);
      t->num_corners += static_cast<int>(observed.size());
      t->num_outliers += static_cast<int>(outliers.size());
    }
  }
}

// The dataset's cameras and ground truth: one camera's `camera` and
// corners in the samples, or a rig's `cameras` and views.
void DescribeCameras(const SceneOptions& o, const SceneTruth& t,
                     Dataset* dataset) {
  GroundTruth ground_truth;
  ground_truth.robot_side = t.robot_side;
  ground_truth.world_side = t.world_side;
  if (o.use_joints) ground_truth.robot = t.robot;
  ground_truth.pixel_noise = o.pixel_noise;
  dataset->cameras.clear();
  if (t.cameras.size() == 1) {
    dataset->camera = t.camera;
    ground_truth.camera = t.camera;
    for (Sample& sample : dataset->samples) {
      sample.corners = std::move(sample.views.front().corners);
      sample.views.clear();
    }
  } else {
    dataset->camera.reset();
    for (size_t c = 0; c < t.cameras.size(); ++c) {
      dataset->cameras.push_back({t.cameras[c].id, t.camera});
      ground_truth.cameras.emplace_back(
          t.cameras[c].id, t.CameraUnknown(static_cast<int>(c)));
    }
  }
  dataset->ground_truth = ground_truth;
}

}  // namespace

// ---------------------------------------------------------------- scene --

Rigid3d SceneTruth::CameraFromTarget(int view, int camera) const {
  const Rigid3d& camera0_from_target = views.at(view).camera_from_target;
  if (camera == 0) return camera0_from_target;
  return cameras.at(camera).camera0_from_camera.Inverse() *
         camera0_from_target;
}

Rigid3d SceneTruth::CameraUnknown(int camera) const {
  const Rigid3d& camera0 =
      setup == Setup::kEyeInHand ? robot_side : world_side;
  if (camera == 0) return camera0;
  return camera0 * cameras.at(camera).camera0_from_camera;
}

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
  SceneRandom noise_stream(options.noise_seed.value_or(0));
  SceneBuild b{options, options.camera, CornersInTarget(options.target),
               Eigen::Vector3d::Zero(), options.home_joints, &rng,
               options.noise_seed.has_value() ? &noise_stream : &rng};
  if (options.distortion && b.camera.distortion.empty()) {
    b.camera.model = CameraModelType::kOpenCv;
    b.camera.distortion = DefaultSceneDistortion();
  }
  b.centre = BoardCentre(b.corners);
  if (b.home.empty()) b.home = DefaultHomeJoints(options.setup, options.robot);

  SceneTruth local;
  SceneTruth& t = truth != nullptr ? *truth : local;
  t = SceneTruth();
  t.setup = options.setup;
  t.camera = b.camera;
  DrawTrueRobot(b, &t);
  LayOutCell(b, &t);
  if (!FindViews(b, &t, error)) return false;
  SpoilBadViews(b, &t);

  dataset->setup = options.setup;
  dataset->target = options.target;
  dataset->robot.reset();
  if (options.use_joints) dataset->robot = options.robot;
  dataset->samples.assign(t.views.size(), Sample());
  ReportRobot(b, &t, &dataset->samples);
  ObserveCorners(b, t, &dataset->samples);
  DisplaceOutliers(b, &t, &dataset->samples);
  DropCornersOutside(b.camera, &t, &dataset->samples);
  DescribeCameras(options, t, dataset);
  return true;
}

}  // namespace handeye
