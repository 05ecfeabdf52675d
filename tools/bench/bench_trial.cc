#include "tools/bench/bench_trial.h"

#include <algorithm>
#include <vector>

#include <Eigen/Dense>

#include "core/axyb_mapping.h"
#include "core/closed_form.h"
#include "core/pose_error.h"
#include "core/rotation.h"
#include "refine/refinement.h"
#include "tools/bench/bench_opencv.h"
#include "tools/calib/pipeline.h"

namespace handeye {

std::string BenchEstimatorName(int index) {
  if (index < kBenchNumClosedForms) {
    return std::string("closed_form/") +
           ClosedFormMethodName(AllClosedFormMethods()[index]);
  }
  if (index < kBenchRefined) {
    return std::string("opencv/") +
           OpenCvMethodName(AllOpenCvMethods()[index - kBenchNumClosedForms]);
  }
  if (index == kBenchRefined) return "refined";
  return index == kBenchRefinedJoints ? "refined_joints" : "refined_dh";
}

namespace {

// The paper's per-pose residuals of A_i X = Y B_i, means over poses.
void AxybResiduals(const std::vector<Rigid3d>& a, const std::vector<Rigid3d>& b,
                   const Rigid3d& x, const Rigid3d& y, double* rot,
                   double* trans) {
  *rot = 0.0;
  *trans = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    const Rigid3d ax = a[i] * x;
    const Rigid3d yb = y * b[i];
    *rot += RotationDistance(ax.RotationMatrix(), yb.RotationMatrix());
    *trans += (ax.translation - yb.translation).norm();
  }
  if (!a.empty()) {
    *rot /= static_cast<double>(a.size());
    *trans /= static_cast<double>(a.size());
  }
}

}  // namespace

void FillBenchOutcome(Setup setup, const SceneTruth& truth,
                      const std::vector<Rigid3d>& a,
                      const std::vector<Rigid3d>& b, const Rigid3d& robot_side,
                      const Rigid3d& world_side, BenchOutcome* out) {
  out->ok = true;
  out->error << PoseTangentError(robot_side, truth.robot_side),
      PoseTangentError(world_side, truth.world_side);
  Rigid3d x, y;
  if (setup == Setup::kEyeInHand) {
    x = robot_side;
    y = world_side;
  } else {
    x = world_side;
    y = robot_side;
  }
  AxybResiduals(a, b, x, y, &out->residual_rot, &out->residual_trans);
}

namespace {

void RefineTrial(const Dataset& used, const ClosedFormRun& start,
                 bool refine_robot, double joint_prior, bool with_noise,
                 const BenchScene& scene,
                 const std::vector<Rigid3d>& a, const std::vector<Rigid3d>& b,
                 BenchOutcome* out) {
  out->ran = true;
  if (!start.ok) return;
  RefineOptions options;
  options.refine_robot = refine_robot;
  options.joint_correction_sigma_rad = joint_prior;
  RefineResult result;
  RefineSummary summary;
  if (!Refine(used, {start.robot_side, start.world_side}, options, &result,
              &summary)) {
    return;
  }
  FillBenchOutcome(used.setup, scene.truth, a, b, result.robot_side, result.world_side,
       out);
  if (refine_robot && scene.has_identifiable) {
    out->error_identifiable
        << PoseTangentError(result.robot_side, scene.identifiable_robot_side),
        PoseTangentError(result.world_side, scene.identifiable_world_side);
  }
  const CovarianceReport& c = result.covariance;
  if (with_noise && c.ok() && c.covariance.rows() >= 12) {
    const Eigen::MatrixXd p = c.covariance.topLeftCorner(12, 12);
    out->nees = out->error.dot(p.ldlt().solve(out->error));
    if (refine_robot && scene.has_identifiable) {
      out->nees_identifiable =
          out->error_identifiable.dot(p.ldlt().solve(out->error_identifiable));
    }
  }
}

}  // namespace

void RunBenchTrial(const BenchScene& scene, double pixel_noise,
                   bool robot_error, const AccuracyOptions& options,
                   uint64_t seed,
                   std::array<BenchOutcome, kBenchNumEstimators>* outcomes) {
  Dataset d = scene.dataset;
  SceneRandom random(seed);
  for (Sample& s : d.samples) {
    if (robot_error && s.joints.has_value()) {
      for (double& q : *s.joints) q += random.Gaussian(options.joint_noise);
    }
    if (pixel_noise > 0.0) {
      for (CornerObservation& c : s.corners) {
        c.uv.x() += random.Gaussian(pixel_noise);
        c.uv.y() += random.Gaussian(pixel_noise);
      }
    }
  }
  const Setup setup = d.setup;
  std::vector<ViewRecord> records;
  ComputeViewPoses(d, &records);
  std::vector<Rigid3d> a, b, b_cv;
  bool cv_pnp_ok = true;
  for (size_t i = 0; i < records.size(); ++i) {
    if (!records[i].used) continue;
    a.push_back(AxybA(setup, records[i].base_from_flange));
    b.push_back(AxybB(records[i].camera_from_target));
    Rigid3d camera_from_target;
    cv_pnp_ok = cv_pnp_ok &&
                OpenCvCameraFromTarget(*d.camera, *d.target,
                                       d.samples[i].corners,
                                       &camera_from_target);
    b_cv.push_back(AxybB(camera_from_target));
  }

  const std::vector<ClosedFormRun> runs =
      RunClosedForms(setup, records, ClosedFormMethod::kDqTwoStep);
  const std::vector<ClosedFormMethod> methods = AllClosedFormMethods();
  ClosedFormRun seed_run;
  for (const ClosedFormRun& run : runs) {
    const int index = static_cast<int>(
        std::find(methods.begin(), methods.end(), run.method) - methods.begin());
    BenchOutcome& out = (*outcomes)[index];
    out.ran = true;
    if (run.ok) {
      FillBenchOutcome(setup, scene.truth, a, b, run.robot_side, run.world_side, &out);
    }
    if (run.method == ClosedFormMethod::kDqTwoStep) seed_run = run;
  }

  const OpenCvAxybInput cv_input = ToOpenCv(a, b_cv);
  for (int k = 0; k < kBenchNumOpenCv; ++k) {
    BenchOutcome& out = (*outcomes)[kBenchNumClosedForms + k];
    out.ran = true;
    if (!cv_pnp_ok) continue;
    Rigid3d x, y, robot_side, world_side;
    std::string error;
    if (!SolveAxybOpenCv(cv_input, AllOpenCvMethods()[k], &x, &y, &error)) {
      continue;
    }
    AxybToNamed(setup, x, y, &robot_side, &world_side);
    // The paper's metric on OpenCV's own measurements.
    FillBenchOutcome(setup, scene.truth, a, b_cv, robot_side, world_side, &out);
  }

  const Dataset used = UsedSamples(d, records);
  const bool with_noise = pixel_noise > 0.0;
  RefineTrial(used, seed_run, false, 0.0, with_noise, scene, a, b,
              &(*outcomes)[kBenchRefined]);
  if (robot_error && options.joint_noise > 0.0) {
    RefineTrial(used, seed_run, false, options.joint_noise, with_noise, scene,
                a, b, &(*outcomes)[kBenchRefinedJoints]);
  }
  if (robot_error) {
    RefineTrial(used, seed_run, true,
                options.dh_joint_prior ? options.joint_noise : 0.0, with_noise,
                scene, a, b,
                &(*outcomes)[kBenchRefinedDh]);
  }
}
}  // namespace handeye
