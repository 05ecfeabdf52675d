#include "tools/calib/internal/rig_leave_one_out.h"

#include <chrono>
#include <cmath>

#include "core/rig.h"
#include "tools/calib/pipeline.h"
#include "tools/calib/chain_evaluation.h"

namespace handeye {
namespace {

// Camera k's chain in a fold's answer: robot_side, world_side, and its
// refined model when the fold refined the intrinsics.
ChainEstimate CameraChain(Setup setup, const RigRefineResult& fold, int k,
                          bool intrinsics) {
  const Rigid3d& camera = fold.cameras[k];
  ChainEstimate e = setup == Setup::kEyeInHand
                        ? EstimateOf(camera, fold.shared)
                        : EstimateOf(fold.shared, camera);
  if (intrinsics) e.camera = fold.camera_models[k];
  return e;
}

// JackknifeStd's rows of one transform under `name`: the transform is
// passed as an eye_in_hand robot side, whose rows it names
// RobotSideName(kEyeInHand).
void AddJackknife(const std::string& name, const Rigid3d& full,
                  const std::vector<Rigid3d>& folds,
                  std::map<std::string, double>* out) {
  std::vector<ChainEstimate> estimates;
  for (const Rigid3d& f : folds) estimates.push_back(EstimateOf(f, f));
  const std::map<std::string, double> rows =
      JackknifeStd(Setup::kEyeInHand, EstimateOf(full, full), estimates);
  const std::string prefix =
      std::string(RobotSideName(Setup::kEyeInHand)) + ".";
  for (const auto& [key, value] : rows) {
    if (key.rfind(prefix, 0) != 0) continue;
    (*out)[name + "." + key.substr(prefix.size())] = value;
  }
}

bool EveryCameraHasEnoughSamples(const Dataset& fold) {
  for (const RigCamera& camera : fold.cameras) {
    int samples = 0;
    for (const Sample& s : fold.samples) {
      for (const CameraView& v : s.views) samples += v.camera == camera.id;
    }
    if (samples < kMinRigSamplesPerCamera) return false;
  }
  return true;
}

// The jackknife scatter of every camera's unknown, the shared one and the
// derived transforms from their folds.
void RigJackknife(const Dataset& rig, const RigRefineResult& full,
                  const std::vector<std::vector<Rigid3d>>& camera_folds,
                  const std::vector<Rigid3d>& shared_folds,
                  const std::vector<std::vector<Rigid3d>>& derived_folds,
                  std::map<std::string, double>* jackknife_std) {
  for (size_t k = 0; k < rig.cameras.size(); ++k) {
    AddJackknife(RigCameraUnknownName(rig.setup, rig.cameras[k].id),
                 full.cameras[k], camera_folds[k], jackknife_std);
  }
  AddJackknife(RigSharedUnknownName(rig.setup), full.shared, shared_folds,
               jackknife_std);
  for (size_t d = 0; d < full.derived.size(); ++d) {
    AddJackknife(full.derived[d].name, full.derived[d].pose, derived_folds[d],
                 jackknife_std);
  }
}

}  // namespace

RigLeaveOneOut RigLeaveOneSampleOut(const Dataset& rig,
                                    ClosedFormMethod method,
                                    const RigRefineResult& full,
                                    const RefineOptions& options,
                                    const LeaveOneOutProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  RigLeaveOneOut out;
  const Setup setup = rig.setup;
  const size_t n = rig.cameras.size();
  // Each camera's views with their PnP poses, for its closed-form folds.
  std::vector<std::vector<ViewRecord>> records(n);
  for (size_t k = 0; k < n; ++k) {
    ComputeViewPoses(RigCameraDataset(rig, static_cast<int>(k)), &records[k]);
  }
  RefineOptions fold_options = options;
  fold_options.compute_covariance = false;
  RigRefineInput seed;
  seed.cameras = full.cameras;
  seed.shared = full.shared;

  std::vector<std::vector<Rigid3d>> camera_folds(n);
  std::vector<Rigid3d> shared_folds;
  std::vector<std::vector<Rigid3d>> derived_folds(full.derived.size());
  double sum_refined = 0.0, sum_closed = 0.0;
  int corners_refined = 0, corners_closed = 0;
  int total = 0;
  for (const Sample& s : rig.samples) total += s.views.empty() ? 0 : 1;
  for (size_t i = 0; i < rig.samples.size(); ++i) {
    const Sample& held = rig.samples[i];
    if (held.views.empty()) continue;
    ++out.folds;
    Dataset fold = rig;
    fold.samples.erase(fold.samples.begin() + i);
    RigRefineResult refined;
    RigRefineSummary summary;
    const bool ok = EveryCameraHasEnoughSamples(fold) &&
                    RefineRig(fold, seed, fold_options, &refined, &summary);
    if (ok) {
      for (size_t k = 0; k < n; ++k) {
        camera_folds[k].push_back(refined.cameras[k]);
      }
      shared_folds.push_back(refined.shared);
      for (size_t d = 0; d < refined.derived.size(); ++d) {
        derived_folds[d].push_back(refined.derived[d].pose);
      }
    } else {
      ++out.failed;
    }
    Dataset only = rig;
    only.samples = {held};
    for (const CameraView& view : held.views) {
      const int k = RigCameraIndex(rig, view.camera);
      if (k < 0) continue;
      const Dataset one = RigCameraDataset(only, k);
      if (one.samples.empty()) continue;
      std::vector<ViewRecord> fold_records = records[k];
      for (ViewRecord& r : fold_records) {
        if (r.id == held.id) r.used = false;
      }
      const ClosedFormRun closed =
          RunClosedForms(setup, fold_records, method).front();
      LeaveOneOutRow row;
      row.id = held.id + "/" + view.camera;
      row.pose = view.corners.empty();
      if (row.pose) {
        if (closed.ok) {
          HeldOutPoseResidual(one, one.samples[0],
                              EstimateOf(closed.robot_side,
                                         closed.world_side),
                              &row.closed_form_rot_deg,
                              &row.closed_form_trans_mm);
        }
        if (ok) {
          HeldOutPoseResidual(
              one, one.samples[0],
              CameraChain(setup, refined, k, options.refine_intrinsics),
              &row.refined_rot_deg, &row.refined_trans_mm);
        }
      } else {
        row.closed_form_rms_px =
            closed.ok ? HeldOutRms(one,
                                   EstimateOf(closed.robot_side,
                                              closed.world_side),
                                   &sum_closed, &corners_closed)
                      : -1.0;
        row.refined_rms_px =
            ok ? HeldOutRms(one,
                            CameraChain(setup, refined, k,
                                        options.refine_intrinsics),
                            &sum_refined, &corners_refined)
               : -1.0;
      }
      out.rows.push_back(row);
    }
    if (progress) {
      progress(out.folds, total,
               std::chrono::duration<double>(
                   std::chrono::steady_clock::now() - start)
                   .count());
    }
  }
  if (corners_refined > 0) {
    out.pooled_refined_px = std::sqrt(sum_refined / corners_refined);
  }
  if (corners_closed > 0) {
    out.pooled_closed_form_px = std::sqrt(sum_closed / corners_closed);
  }
  if (out.failed == 0 && out.folds >= 2) {
    RigJackknife(rig, full, camera_folds, shared_folds, derived_folds,
                 &out.jackknife_std);
  }
  return out;
}

}  // namespace handeye
