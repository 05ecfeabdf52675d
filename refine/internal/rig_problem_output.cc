// The rig refinement's problem (refine/internal/rig_problem.h): outlier
// rejection, labels and the results.
#include "refine/internal/rig_problem.h"

#include <cmath>

#include "core/rig.h"
#include "core/rotation.h"
#include "core/statistics.h"
#include "refine/analytic_corner_cost.h"
#include "refine/cost_functions.h"
#include "refine/internal/outlier_thresholds.h"
#include "refine/internal/refinement_problem.h"
#include "refine/pose_costs.h"

namespace handeye {
namespace internal {

void RigProblem::RejectOutliers(RigRefineSummary* summary) {
  const double k = options_.outlier_k;
  if (k <= 0.0) return;
  std::vector<double> all, view_medians;
  std::vector<std::vector<double>> per_view(views_.size());
  for (size_t v = 0; v < views_.size(); ++v) {
    const RigView& view = views_[v];
    if (!view.kept || view.pose_only) continue;
    for (const RigCorner& c : view.corners) {
      if (c.kept) per_view[v].push_back(CornerResidualPx(view, c));
    }
    all.insert(all.end(), per_view[v].begin(), per_view[v].end());
    if (!per_view[v].empty()) view_medians.push_back(Median(per_view[v]));
  }
  if (all.empty()) return;
  const CornerThreshold corner =
      CornerOutlierThreshold(all, k, options_.min_rejection_px);
  const ViewThreshold view_threshold =
      ViewOutlierThreshold(view_medians, k,
                                     options_.min_rejection_px);
  for (size_t v = 0; v < views_.size(); ++v) {
    RigView& view = views_[v];
    if (!view.kept || view.pose_only || per_view[v].empty()) continue;
    const std::string id =
        view.sample_id + "/" + dataset_.cameras[view.camera].id;
    const double median = Median(per_view[v]);
    if (median > view_threshold.threshold) {
      view.kept = false;
      view.reason = ViewOutlierReason(median, k, view_threshold);
      summary->rejected_views.push_back({id, view.reason});
      continue;
    }
    int kept = 0;
    size_t i = 0;
    for (RigCorner& c : view.corners) {
      if (!c.kept) continue;
      const double r = per_view[v][i++];
      if (r > corner.threshold) {
        c.kept = false;
        summary->rejected_corners.push_back(
            {id, c.id, r, CornerOutlierReason(r, k, corner)});
      } else {
        ++kept;
      }
    }
    if (kept < options_.min_corners_per_view) {
      view.kept = false;
      view.reason = "fewer than " +
                    std::to_string(options_.min_corners_per_view) +
                    " corners left after outlier rejection";
      summary->rejected_views.push_back({id, view.reason});
    }
  }
}

std::vector<LabeledBlock> RigProblem::Labels() {
  std::vector<LabeledBlock> blocks;
  for (size_t c = 0; c < cameras_.size(); ++c) {
    blocks.push_back(PoseLabels(
        RigCameraUnknownName(dataset_.setup, dataset_.cameras[c].id),
        cameras_[c].data()));
  }
  blocks.push_back(
      PoseLabels(RigSharedUnknownName(dataset_.setup), shared_.data()));
  if (fixed_cameras()) return blocks;
  static const char* const kIntrinsics[4] = {"fx", "fy", "cx", "cy"};
  for (size_t c = 0; c < cameras_.size(); ++c) {
    const std::string& id = dataset_.cameras[c].id;
    LabeledBlock intrinsics, distortion;
    intrinsics.values_ptr = intrinsics_[c].data();
    distortion.values_ptr = distortion_[c].data();
    intrinsics.block_name = distortion.block_name = id;
    for (int i = 0; i < 4; ++i) {
      intrinsics.names.push_back(id + "." + kIntrinsics[i]);
      intrinsics.units.push_back("px");
      intrinsics.to_human.push_back(1.0);
      intrinsics.values.push_back(intrinsics_[c][i]);
      intrinsics.free.push_back(intrinsics_free_[c][i]);
    }
    std::vector<std::string> names = DistortionNames(CameraType(c), 8);
    for (int i = static_cast<int>(names.size()); i < 8; ++i) {
      names.push_back("d" + std::to_string(i));
    }
    for (int i = 0; i < 8; ++i) {
      distortion.names.push_back(id + "." + names[i]);
      distortion.units.push_back("");
      distortion.to_human.push_back(1.0);
      distortion.values.push_back(distortion_[c][i]);
      distortion.free.push_back(distortion_free_[c][i]);
    }
    blocks.push_back(intrinsics);
    blocks.push_back(distortion);
  }
  return blocks;
}

void RigProblem::Fill(RigRefineResult* result,
                      RigRefineSummary* summary) const {
  result->cameras.clear();
  for (const auto& block : cameras_) {
    result->cameras.push_back(ParametersToRigid3(block.data()));
  }
  result->shared = ParametersToRigid3(shared_.data());
  result->camera_models.clear();
  for (size_t c = 0; c < cameras_.size(); ++c) {
    CameraModel model = dataset_.cameras[c].model;
    model.fx = intrinsics_[c][0];
    model.fy = intrinsics_[c][1];
    model.cx = intrinsics_[c][2];
    model.cy = intrinsics_[c][3];
    for (size_t i = 0; i < model.distortion.size() && i < 8; ++i) {
      model.distortion[i] = distortion_[c][i];
    }
    result->camera_models.push_back(model);
  }
  result->corrected_base_from_flange.clear();
  if (corrections()) {
    for (size_t i = 0; i < dataset_.samples.size(); ++i) {
      result->corrected_base_from_flange[dataset_.samples[i].id] =
          SamplePose(static_cast<int>(i));
    }
  }
  summary->views.clear();
  for (const RigView& view : views_) {
    RigViewResidual r;
    r.sample_id = view.sample_id;
    r.camera = dataset_.cameras[view.camera].id;
    r.pose = view.pose_only;
    if (!view.kept) {
      // A rejected view: its residual at the final estimate, all corners.
      r.used = false;
      r.reason = view.reason;
      std::vector<double> norms;
      for (const RigCorner& c : view.corners) {
        norms.push_back(CornerResidualPx(view, c));
      }
      r.corners = 0;
      r.rms_px = norms.empty() ? 0.0 : Rms(norms);
    } else if (view.pose_only) {
      double rot = 0.0, trans = 0.0;
      PoseResidual(view, &rot, &trans);
      r.rot_deg = rot * kRadToDeg;
      r.trans_mm = trans * 1e3;
    } else {
      std::vector<double> norms;
      for (const RigCorner& c : view.corners) {
        if (c.kept) norms.push_back(CornerResidualPx(view, c));
      }
      r.corners = static_cast<int>(norms.size());
      r.rms_px = norms.empty() ? 0.0 : Rms(norms);
      if (norms.empty()) {
        r.used = false;
        r.reason = "fewer than " +
                   std::to_string(options_.min_corners_per_view) +
                   " corners left after outlier rejection";
      }
    }
    summary->views.push_back(r);
  }
}

}  // namespace internal
}  // namespace handeye
