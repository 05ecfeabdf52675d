// The rig refinement: the refinement of refine/refinement.h on a rig
// dataset (one problem, one sequence, one noise-model choice for one
// camera and a rig), read out per camera with the derived transforms.
#include "refine/rig_refinement.h"

#include <utility>

#include "core/kinematics.h"
#include "core/rig.h"
#include "refine/internal/rig_derived.h"

namespace handeye {
namespace {

// Each sample's base_from_flange at its joint corrections (the refined
// robot's when it was refined).
void CorrectedPosesOfJoints(const Dataset& dataset, const RefineResult& r,
                            std::map<std::string, Rigid3d>* poses) {
  if (r.joint_corrections.empty() || !dataset.robot.has_value()) return;
  const RobotModel& robot = r.robot.has_value() ? *r.robot : *dataset.robot;
  for (const Sample& s : dataset.samples) {
    const auto dq = r.joint_corrections.find(s.id);
    if (dq == r.joint_corrections.end() || !s.joints.has_value()) continue;
    std::vector<double> q = *s.joints;
    for (size_t i = 0; i < q.size() && i < dq->second.size(); ++i) {
      q[i] += dq->second[i];
    }
    (*poses)[s.id] = ForwardKinematics(robot, q);
  }
}

void CopySummary(RefineSummary&& s, RigRefineSummary* summary) {
  summary->status = s.status;
  summary->message = std::move(s.message);
  summary->termination = std::move(s.termination);
  summary->iterations = s.iterations;
  summary->seconds = s.seconds;
  summary->initial_rms_px = s.initial_rms_px;
  summary->final_rms_px = s.final_rms_px;
  summary->median_px = s.median_px;
  summary->p95_px = s.p95_px;
  summary->sigma_px = s.sigma_px;
  summary->num_residuals = s.num_residuals;
  summary->num_parameters = s.num_parameters;
  summary->rejected_corners = std::move(s.rejected_corners);
  summary->rejected_views = std::move(s.rejected_views);
  summary->fixed = std::move(s.fixed);
  summary->noise_model = s.noise_model;
  summary->pixel_answer = s.pixel_answer;
  summary->variance_iterations = s.variance_iterations;
  summary->noise = std::move(s.noise);
  summary->noise_reason = std::move(s.noise_reason);
  summary->robot_noise_score = s.robot_noise_score;
  summary->robot_noise_lr = s.robot_noise_lr;
  for (SampleResidual& r : s.samples) {
    RigViewResidual v;
    v.sample_id = std::move(r.sample_id);
    v.camera = std::move(r.camera);
    v.pose = r.pose;
    v.rms_px = r.rms_px;
    v.corners = r.corners;
    v.rot_deg = r.rot_deg;
    v.trans_mm = r.trans_mm;
    v.used = r.used;
    v.reason = std::move(r.reason);
    summary->views.push_back(std::move(v));
  }
}

}  // namespace

bool RefineRig(const Dataset& dataset, const RigRefineInput& initial,
               const RefineOptions& options, RigRefineResult* result,
               RigRefineSummary* summary) {
  *summary = RigRefineSummary();
  *result = RigRefineResult();
  const bool in_hand = dataset.setup == Setup::kEyeInHand;
  RefineInput input;
  input.cameras = initial.cameras;
  (in_hand ? input.world_side : input.robot_side) = initial.shared;
  RefineResult r;
  RefineSummary s;
  const bool ok = Refine(dataset, input, options, &r, &s);
  CopySummary(std::move(s), summary);
  if (!ok) return false;
  result->cameras = std::move(r.cameras);
  result->shared = in_hand ? r.world_side : r.robot_side;
  result->camera_models = std::move(r.camera_models);
  result->corrected_base_from_flange = std::move(r.corrected_base_from_flange);
  CorrectedPosesOfJoints(dataset, r, &result->corrected_base_from_flange);
  result->robot = std::move(r.robot);
  result->dh_offsets = std::move(r.dh_offsets);
  for (size_t a = 0; a < dataset.cameras.size(); ++a) {
    for (size_t b = a + 1; b < dataset.cameras.size(); ++b) {
      RigDerived d;
      d.name = dataset.cameras[a].id + "_from_" + dataset.cameras[b].id;
      d.a = static_cast<int>(a);
      d.b = static_cast<int>(b);
      d.pose = CameraFromCamera(result->cameras[a], result->cameras[b]);
      result->derived.push_back(d);
    }
  }
  result->covariance = std::move(r.covariance);
  if (result->covariance.ok()) {
    internal::PropagateDerived(result->derived, result->cameras,
                               &result->covariance);
  }
  return true;
}

}  // namespace handeye
