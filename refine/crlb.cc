#include "refine/crlb.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <map>
#include <memory>

#include "core/camera.h"
#include "core/kinematics.h"
#include "core/target.h"
#include "refine/internal/cost_functions.h"
#include "refine/internal/kinematic_corner_cost.h"
#include "refine/pose_manifold.h"

namespace handeye {

namespace {

// Smallest eigenvalue of the column-normalised information, relative to its
// largest, below which the parameters count as not separable (~ the
// identifiability check's 1e-6 on the Jacobian, squared).
constexpr double kMinRelativeEigenvalue = 1e-12;

}  // namespace

bool CrlbOptions::IsValid(std::string* error) const {
  if (!(pixel_sigma > 0.0) || !std::isfinite(pixel_sigma)) {
    *error = "the bound: pixel_sigma must be positive and finite";
    return false;
  }
  if (!(joint_sigma_rad >= 0.0) || !std::isfinite(joint_sigma_rad)) {
    *error = "the bound: joint_sigma_rad must be finite and not negative";
    return false;
  }
  if (dh_free.size() % kDhParametersPerJoint != 0 &&
      dh_free.size() % kUrdfParametersPerJoint != 0) {
    *error = "the bound: dh_free needs 4 entries per joint (7 for a URDF "
             "chain), got " + std::to_string(dh_free.size());
    return false;
  }
  return true;
}

namespace {

// What the bound models, from the options and the truth: the free DH
// offsets (indices into options.dh_free), each sample's true view by id,
// and whether the samples go through the true arm and joints (all have
// joint readings) or through their true base_from_flange.
bool CheckBoundInputs(const Dataset& dataset, const SceneTruth& truth,
                      const CrlbOptions& options, std::vector<int>* free_dh,
                      std::map<std::string, const SceneView*>* views,
                      bool* use_joints, std::string* error) {
  for (size_t i = 0; i < options.dh_free.size(); ++i) {
    if (options.dh_free[i]) free_dh->push_back(static_cast<int>(i));
  }
  for (const SceneView& v : truth.views) (*views)[v.id] = &v;
  // Samples with joint readings are modelled through the true arm and
  // joints; samples with base_from_flange through the true pose.
  *use_joints = !dataset.samples.empty();
  for (const Sample& s : dataset.samples) {
    if (views->count(s.id) == 0) {
      *error = "the bound: sample " + s.id + " has no view in the truth";
      return false;
    }
    if (!s.joints.has_value()) *use_joints = false;
    if ((options.joint_sigma_rad > 0.0 || !free_dh->empty()) &&
        !s.joints.has_value()) {
      *error =
          "the bound: joint noise and DH offsets need joint readings; "
          "sample " +
          s.id + " has none";
      return false;
    }
  }
  const int num_joints = truth.robot.NumJoints();
  const int num_offsets =
      KinematicParametersPerJoint(truth.robot) * num_joints;
  if (!options.dh_free.empty() &&
      options.dh_free.size() != static_cast<size_t>(num_offsets)) {
    *error = "the bound: dh_free has " +
             std::to_string(options.dh_free.size()) +
             " entries; the robot needs " + std::to_string(num_offsets);
    return false;
  }
  if (*use_joints && num_joints < 1) {
    *error = "the bound: joint readings need a robot with joints";
    return false;
  }
  return true;
}

// The parameter blocks of the bound's problem, at the truth (the problem
// points into them).
struct BoundBlocks {
  double robot_side[kPoseParameterSize];
  double world_side[kPoseParameterSize];
  double intrinsics[kIntrinsicsSize];
  Eigen::Matrix<double, kDistortionSize, 1> distortion;
  std::vector<double> dh;                         // the DH offsets, zero
  std::vector<std::vector<double>> corrections;  // per sample, zero
};

// The blocks into `problem` with the unknowns of the bound into
// evaluate->parameter_blocks: the two unknowns; with joints also the
// (constant) camera, the DH offsets (free ones only) and, per sample
// (AddViewResiduals), the joint corrections.
void AddUnknowns(const CrlbOptions& options, const std::vector<int>& free_dh,
                 bool use_joints, BoundBlocks* blocks, ceres::Problem* problem,
                 ceres::Problem::EvaluateOptions* evaluate) {
  problem->AddParameterBlock(
      blocks->robot_side, kPoseParameterSize, new RigidRightManifold);
  problem->AddParameterBlock(
      blocks->world_side, kPoseParameterSize, new RigidRightManifold);
  evaluate->parameter_blocks = {blocks->robot_side, blocks->world_side};
  if (!use_joints) return;
  std::vector<double>& dh = blocks->dh;
  problem->AddParameterBlock(blocks->intrinsics, kIntrinsicsSize);
  problem->AddParameterBlock(blocks->distortion.data(), kDistortionSize);
  problem->AddParameterBlock(dh.data(), static_cast<int>(dh.size()));
  problem->SetParameterBlockConstant(blocks->intrinsics);
  problem->SetParameterBlockConstant(blocks->distortion.data());
  if (free_dh.empty()) {
    problem->SetParameterBlockConstant(dh.data());
  } else {
    std::vector<int> fixed;
    for (int i = 0; i < static_cast<int>(dh.size()); ++i) {
      if (!options.dh_free[i]) fixed.push_back(i);
    }
    if (!fixed.empty()) {
      problem->SetManifold(
          dh.data(),
          new ceres::SubsetManifold(static_cast<int>(dh.size()), fixed));
    }
    evaluate->parameter_blocks.push_back(dh.data());
  }
}

// The corner residuals of sample `v` (through its true joints and the arm,
// with the joint-noise prior on its correction; else through its true
// base_from_flange), whitened by options.pixel_sigma. Its corners are
// counted into *num_corners.
bool AddViewResiduals(const Dataset& dataset, size_t v, const SceneView& view,
                      const std::shared_ptr<const RobotModel>& robot,
                      const std::vector<Eigen::Vector3d>& corners,
                      const CrlbOptions& options, bool use_joints,
                      BoundBlocks* blocks, ceres::Problem* problem,
                      ceres::Problem::EvaluateOptions* evaluate,
                      int* num_corners, std::string* error) {
  const Sample& sample = dataset.samples[v];
  const int num_joints = robot->NumJoints();
  std::shared_ptr<const ViewKinematics> kinematics;
  double* correction = blocks->corrections[v].data();
  if (use_joints) {
    if (view.true_joints.size() != static_cast<size_t>(num_joints)) {
      *error = "the bound: sample " + sample.id +
               " has no true joints in the truth";
      return false;
    }
    kinematics = std::make_shared<const ViewKinematics>(robot,
                                                        view.true_joints);
    problem->AddParameterBlock(correction, num_joints);
    if (options.joint_sigma_rad > 0.0) {
      // The reported reading is the true joint plus N(0, sigma^2): a prior
      // of that width on the correction at zero.
      problem->AddResidualBlock(
          new JointCorrectionPriorN(
              std::vector<double>(num_joints, options.joint_sigma_rad)),
          nullptr,
          correction);
      evaluate->parameter_blocks.push_back(correction);
    } else {
      problem->SetParameterBlockConstant(correction);
    }
  }
  for (const CornerObservation& c : sample.corners) {
    if (c.id < 0 || c.id >= static_cast<int>(corners.size())) {
      *error = "the bound: sample " + sample.id + ": corner id " +
               std::to_string(c.id) + " is not on the target";
      return false;
    }
    ++*num_corners;
    if (use_joints) {
      problem->AddResidualBlock(
          new KinematicCornerCost(dataset.setup, kinematics, true,
                                  corners[c.id], c.uv, options.pixel_sigma,
                                  dataset.camera->model),
          nullptr,
          {blocks->robot_side,
           blocks->world_side,
           blocks->intrinsics,
           blocks->distortion.data(),
           blocks->dh.data(),
           correction});
    } else {
      problem->AddResidualBlock(
          FixedCameraCornerCost::Create(dataset.setup,
                                        view.base_from_flange,
                                        blocks->intrinsics,
                                        blocks->distortion.data(),
                                        corners[c.id],
                                        c.uv,
                                        options.pixel_sigma,
                                        dataset.camera->model),
          nullptr,
          blocks->robot_side,
          blocks->world_side);
    }
  }
  return true;
}

// The inverse of the Fisher information J^T J of the whitened residuals
// (`crs`, the Jacobian at the truth), its leading 12 x 12 block (the two
// unknowns) into *bound; false when a parameter does not affect the
// residuals or the information is rank deficient.
bool BoundFromJacobian(const ceres::CRSMatrix& crs,
                       Eigen::Matrix<double, 12, 12>* bound,
                       std::string* error) {
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) {
      j(r, crs.cols[k]) = crs.values[k];
    }
  }
  // The Fisher information of the whitened residuals, column-normalised so
  // that the rank test does not depend on units (radians against metres
  // against pixels).
  const Eigen::MatrixXd information = j.transpose() * j;
  const Eigen::VectorXd diagonal = information.diagonal();
  for (int i = 0; i < diagonal.size(); ++i) {
    if (!(diagonal[i] > 0.0)) {
      *error = "the bound: parameter " + std::to_string(i) +
               " does not affect the residuals";
      return false;
    }
  }
  const Eigen::VectorXd scale = diagonal.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd normalised =
      scale.asDiagonal() * information * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(normalised);
  if (eigen.info() != Eigen::Success) {
    *error = "the bound: eigen-decomposition of the information failed";
    return false;
  }
  const Eigen::VectorXd& values = eigen.eigenvalues();  // ascending
  if (!(values[0] > kMinRelativeEigenvalue * values[values.size() - 1])) {
    *error =
        "the bound: the information is rank deficient (smallest "
        "relative eigenvalue " +
        std::to_string(values[0] / values[values.size() - 1]) +
        "): these views do not separate the parameters";
    return false;
  }
  const Eigen::MatrixXd inverse_normalised =
      eigen.eigenvectors() * values.cwiseInverse().asDiagonal() *
      eigen.eigenvectors().transpose();
  const Eigen::MatrixXd covariance =
      scale.asDiagonal() * inverse_normalised * scale.asDiagonal();
  *bound = covariance.topLeftCorner<12, 12>();
  // Symmetric to round-off.
  *bound = 0.5 * (*bound + bound->transpose()).eval();
  return true;
}

}  // namespace

bool CramerRaoBound(const Dataset& dataset,
                    const SceneTruth& truth,
                    const CrlbOptions& options,
                    Eigen::Matrix<double, 12, 12>* bound,
                    std::string* error) {
  if (!options.IsValid(error)) return false;
  if (!dataset.camera.has_value() || !dataset.target.has_value()) {
    *error = "the bound: the dataset needs a camera and a target";
    return false;
  }
  std::vector<int> free_dh;
  std::map<std::string, const SceneView*> views;
  bool use_joints = false;
  if (!CheckBoundInputs(dataset, truth, options, &free_dh, &views,
                        &use_joints, error)) {
    return false;
  }
  const int num_joints = truth.robot.NumJoints();
  const int num_offsets =
      KinematicParametersPerJoint(truth.robot) * num_joints;
  BoundBlocks blocks;
  Rigid3ToParameters(truth.robot_side, blocks.robot_side);
  Rigid3ToParameters(truth.world_side, blocks.world_side);
  blocks.intrinsics[0] = dataset.camera->fx;
  blocks.intrinsics[1] = dataset.camera->fy;
  blocks.intrinsics[2] = dataset.camera->cx;
  blocks.intrinsics[3] = dataset.camera->cy;
  blocks.distortion = PaddedDistortion(*dataset.camera);
  blocks.dh.assign(num_offsets, 0.0);
  blocks.corrections.assign(dataset.samples.size(),
                            std::vector<double>(num_joints, 0.0));
  const auto robot = std::make_shared<const RobotModel>(truth.robot);
  const std::vector<Eigen::Vector3d> corners = CornersInTarget(*dataset.target);

  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::Problem::EvaluateOptions evaluate;
  AddUnknowns(options, free_dh, use_joints, &blocks, &problem, &evaluate);
  int num_corners = 0;
  for (size_t v = 0; v < dataset.samples.size(); ++v) {
    const SceneView& view = *views.at(dataset.samples[v].id);
    if (!AddViewResiduals(dataset, v, view, robot, corners, options,
                          use_joints, &blocks, &problem, &evaluate,
                          &num_corners, error)) {
      return false;
    }
  }
  if (num_corners == 0) {
    *error = "the bound: the dataset has no corners";
    return false;
  }
  ceres::CRSMatrix crs;
  double cost = 0.0;
  if (!problem.Evaluate(evaluate, &cost, nullptr, nullptr, &crs)) {
    *error =
        "the bound: the Jacobian at the truth cannot be evaluated (a "
        "corner behind the camera?)";
    return false;
  }
  return BoundFromJacobian(crs, bound, error);
}

}  // namespace handeye
