// Candidates for the plan when none are given: joint configurations within
// the robot's limits, or the neighbourhood of the dataset's own views.
#include <cmath>
#include <cstdio>
#include <set>

#include "core/rotation.h"
#include "core/sim/synthetic_scene.h"
#include "tools/calib/plan.h"

namespace handeye {

namespace {

bool CheckSampling(const PlanProblem& problem,
                   const CandidateSampling& sampling, std::string* error) {
  if (sampling.samples < 1) {
    *error = "samples: must be at least 1, got " +
             std::to_string(sampling.samples);
    return false;
  }
  if (sampling.max_attempts_per_sample < 1) {
    *error = "max_attempts_per_sample: must be at least 1";
    return false;
  }
  if (!(sampling.joint_step_deg >= 0.0) ||
      !(sampling.rotation_step_deg >= 0.0) ||
      !(sampling.translation_step_mm >= 0.0)) {
    *error = "the sampling steps must not be negative";
    return false;
  }
  if (!sampling.joint_limits.empty()) {
    if (!problem.robot.has_value() ||
        static_cast<int>(sampling.joint_limits.size()) !=
            problem.robot->NumJoints()) {
      *error = "joint limits: one [lower, upper] per joint of the robot "
               "model is needed";
      return false;
    }
    for (const auto& [lower, upper] : sampling.joint_limits) {
      if (!(lower <= upper) || !std::isfinite(lower) ||
          !std::isfinite(upper)) {
        *error = "joint limits: every lower limit must be finite and not "
                 "above its upper limit";
        return false;
      }
    }
  } else if (problem.views.empty()) {
    *error = "no views to sample the neighbourhood of";
    return false;
  }
  return true;
}

// A random rotation about a uniformly random axis by an angle uniform in
// [0, max_angle].
Eigen::Matrix3d RandomTurn(double max_angle, SceneRandom* random) {
  Eigen::Vector3d axis = random->GaussianVector(1.0);
  if (axis.norm() < 1e-12) axis = Eigen::Vector3d::UnitZ();
  return ExpSO3(axis.normalized() * random->Uniform(0.0, max_angle));
}

// The neighbour of a pose-only view: the camera (eye_in_hand) or the target
// (eye_to_hand), i.e. the frame that moves with the flange, turned about
// the target's centre and shifted; returned as base_from_flange.
Rigid3d NeighbourPose(const PlanProblem& problem,
                      const Rigid3d& base_from_flange,
                      const Eigen::Vector3d& centre_in_target,
                      const CandidateSampling& sampling, SceneRandom* random) {
  const Rigid3d& x = problem.robot_side;
  // The moving frame (camera or target) in the base.
  const Rigid3d moving = base_from_flange * x;
  const Eigen::Vector3d centre =
      problem.setup == Setup::kEyeInHand
          ? problem.world_side * centre_in_target
          : moving * centre_in_target;
  const Eigen::Matrix3d turn =
      RandomTurn(sampling.rotation_step_deg * kDegToRad, random);
  const double step = sampling.translation_step_mm * 1e-3;
  const Eigen::Vector3d shift(random->Uniform(-step, step),
                              random->Uniform(-step, step),
                              random->Uniform(-step, step));
  Rigid3d moved;
  moved.rotation = Eigen::Quaterniond(turn * moving.RotationMatrix());
  moved.rotation.normalize();
  moved.translation = centre + turn * (moving.translation - centre) + shift;
  return moved * x.Inverse();
}

}  // namespace

bool SampleCandidates(const PlanProblem& problem,
                      const CandidateSampling& sampling,
                      const PlanOptions& options,
                      std::vector<Sample>* candidates, std::string* how,
                      std::string* error) {
  if (!options.IsValid(error) || !CheckSampling(problem, sampling, error)) {
    return false;
  }
  std::set<std::string> taken;
  for (const Sample& s : problem.views) taken.insert(s.id);
  const std::vector<Eigen::Vector3d> points = CornersInTarget(problem.target);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) centre += p;
  if (!points.empty()) centre /= static_cast<double>(points.size());

  const bool within_limits = !sampling.joint_limits.empty();
  SceneRandom random(sampling.seed);
  candidates->clear();
  int next_id = 1;
  const long max_attempts = static_cast<long>(sampling.samples) *
                            sampling.max_attempts_per_sample;
  long attempts = 0;
  while (static_cast<int>(candidates->size()) < sampling.samples &&
         attempts < max_attempts) {
    ++attempts;
    Sample c;
    if (within_limits) {
      std::vector<double> q;
      for (const auto& [lower, upper] : sampling.joint_limits) {
        q.push_back(random.Uniform(lower, upper));
      }
      c.joints = q;
    } else {
      const Sample& view = problem.views[random.UniformInt(
          problem.views.size())];
      if (view.joints.has_value() && problem.robot.has_value()) {
        // A revolute joint steps by joint_step_deg, a prismatic one (a
        // SCARA's quill) by translation_step_mm; a step beyond the joint's
        // limits is drawn again.
        std::vector<double> q = *view.joints;
        const double step = sampling.joint_step_deg * kDegToRad;
        const double length = sampling.translation_step_mm * 1e-3;
        bool inside = static_cast<int>(q.size()) ==
                      problem.robot->NumJoints();
        for (size_t i = 0; inside && i < q.size(); ++i) {
          const DhJoint& joint = problem.robot->joints[i];
          const double s =
              joint.type == JointType::kPrismatic ? length : step;
          q[i] += random.Uniform(-s, s);
          inside = JointReadingInRange(joint, q[i]);
        }
        if (!inside) continue;
        c.joints = q;
      } else if (view.base_from_flange.has_value()) {
        c.base_from_flange = NeighbourPose(problem, *view.base_from_flange,
                                           centre, sampling, &random);
      } else {
        continue;
      }
    }
    const Rigid3d pose = c.joints.has_value()
                             ? ForwardKinematics(*problem.robot, *c.joints)
                             : *c.base_from_flange;
    std::vector<Eigen::Vector3d> seen;
    std::string reason;
    if (!PredictCorners(problem, pose, options, &seen, &reason)) continue;
    do {
      char id[16];
      std::snprintf(id, sizeof(id), "p%03d", next_id++);
      c.id = id;
    } while (taken.count(c.id) != 0);
    candidates->push_back(std::move(c));
  }
  char text[200];
  if (within_limits) {
    std::snprintf(text, sizeof(text),
                  "%zu random joint configurations within the "
                  "robot's limits that see the target (%ld drawn, seed %llu)",
                  candidates->size(), attempts,
                  static_cast<unsigned long long>(sampling.seed));
  } else {
    std::snprintf(text, sizeof(text),
                  "%zu from the neighbourhood of the dataset's "
                  "views (joints +-%g deg, or poses turned +-%g deg about "
                  "the target and shifted +-%g mm; %ld drawn, seed %llu)",
                  candidates->size(), sampling.joint_step_deg,
                  sampling.rotation_step_deg, sampling.translation_step_mm,
                  attempts, static_cast<unsigned long long>(sampling.seed));
  }
  *how = text;
  return true;
}

bool SuggestNextViews(const PlanProblem& problem, const PlanOptions& options,
                      uint64_t seed, PlanResult* result, std::string* error) {
  CandidateSampling sampling;
  sampling.seed = seed;
  std::vector<Sample> candidates;
  std::string how;
  if (!SampleCandidates(problem, sampling, options, &candidates, &how,
                        error) ||
      !PlanNextViews(problem, candidates, options, result, error)) {
    return false;
  }
  result->notes.insert(result->notes.begin(), "candidates: " + how);
  // Sampled candidates that miss the target were never kept: nothing to list.
  result->skipped.clear();
  return true;
}

}  // namespace handeye
