#include "tools/calib/verify.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "core/chi_square.h"
#include "core/rotation.h"
#include "io/formats/sha256.h"
#include "refine/unknowns_prior.h"
#include "tools/calib/internal/verify_views.h"
#include "tools/calib/pipeline.h"
#include "tools/calib/working_points.h"

namespace handeye {
namespace {

std::string Format(const char* format, ...)
    __attribute__((format(printf, 1, 2)));
std::string Format(const char* format, ...) {
  char buffer[600];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  return buffer;
}

bool Fail(CalibrateStatus status, const std::string& message,
          VerifyOutput* out, std::string* error) {
  out->status = status;
  *error = message;
  return false;
}

// The std of `delta`'s block along its own direction (the largest std
// when it is zero).
double StdAlong(const Eigen::Vector3d& delta, const Eigen::Matrix3d& c) {
  if (delta.norm() > 0.0) {
    const Eigen::Vector3d u = delta.normalized();
    return std::sqrt(u.dot(c * u));
  }
  return std::sqrt(
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c).eigenvalues()[2]);
}

VerifyDisplacement Displacement(const std::string& name,
                                const Eigen::Matrix<double, 6, 1>& d,
                                const Eigen::Matrix<double, 6, 6>& c) {
  VerifyDisplacement v;
  v.name = name;
  v.delta = d;
  v.std = c.diagonal().cwiseSqrt();
  v.rotation_deg = d.head<3>().norm() * kRadToDeg;
  v.rotation_std_deg = StdAlong(d.head<3>(), c.block<3, 3>(0, 0)) * kRadToDeg;
  v.translation_mm = d.tail<3>().norm() * 1e3;
  v.translation_std_mm = StdAlong(d.tail<3>(), c.block<3, 3>(3, 3)) * 1e3;
  v.chi2 = d.dot(c.ldlt().solve(d));
  v.p_value = ChiSquareSurvival(v.chi2, 6);
  return v;
}

// The 12 x 12 covariance of the two unknowns from a refinement's report.
bool UnknownsCovariance(Setup setup, const CovarianceReport& report,
                        Matrix12d* covariance) {
  if (!report.ok()) return false;
  const std::string names[2] = {RobotSideName(setup), WorldSideName(setup)};
  const char* axes[6] = {"rx", "ry", "rz", "tx", "ty", "tz"};
  int index[12];
  for (int k = 0; k < 12; ++k) {
    index[k] = -1;
    for (size_t i = 0; i < report.labels.size(); ++i) {
      if (report.labels[i] == names[k / 6] + "." + axes[k % 6]) {
        index[k] = static_cast<int>(i);
      }
    }
    if (index[k] < 0) return false;
  }
  for (int r = 0; r < 12; ++r) {
    for (int c = 0; c < 12; ++c) {
      (*covariance)(r, c) = report.covariance(index[r], index[c]);
    }
  }
  return true;
}

// The per-view rows and the residual test.
void TestViews(const StoredCalibration& stored, const Dataset& used,
               const RefineSummary& summary,
               const std::vector<ViewRecord>& records, VerifyFile* file) {
  double s = 0.0;
  Vector12d a = Vector12d::Zero();
  Matrix12d m = Matrix12d::Zero();
  for (const Sample& sample : used.samples) {
    VerifyViewRow row;
    row.id = sample.id;
    for (const SampleResidual& r : summary.samples) {
      if (r.sample_id == sample.id && !r.used) {
        row.status = "rejected";
        row.reason = r.reason;
      }
    }
    internal::ViewTest test;
    std::string reason;
    if (!internal::TestView(stored, used, sample, &test, &reason)) {
      row.status = "rejected";
      row.reason = reason;
    } else {
      row.pose = test.pose;
      row.rms_px = test.rms_px;
      row.corners = test.corners;
      row.rot_deg = test.rot_deg;
      row.trans_mm = test.trans_mm;
      row.chi2 = test.chi2;
      row.dof = test.dof;
      row.p_value = ChiSquareSurvival(test.chi2, test.dof);
      if (row.status == "used") {
        s += test.s;
        a += test.a;
        m += test.m;
        file->residual_dof += test.dof;
      }
    }
    file->views.push_back(row);
  }
  for (const ViewRecord& r : records) {
    if (!r.used) {
      VerifyViewRow row;
      row.id = r.id;
      row.status = "set_aside";
      row.reason = r.reason;
      file->views.push_back(row);
    }
  }
  if (file->residual_dof > 0) {
    file->residual_chi2 = internal::ResidualChi2(stored.covariance, s, a, m);
    file->residual_p_value =
        ChiSquareSurvival(file->residual_chi2, file->residual_dof);
  }
}

void ConsoleLines(const VerifyOutput& out, std::vector<std::string>* lines) {
  const VerifyFile& f = out.file;
  lines->push_back(Format("  %d views against the stored answer (noise model "
                          "%s, pixel sigma %.3f px)",
                          f.views_used, f.noise_model.c_str(), f.sigma_px));
  lines->push_back(Format("\n  %-20s %12s %12s %12s %12s %10s", "unknown",
                          "rot deg", "+- std", "trans mm", "+- std",
                          "p-value"));
  for (const VerifyDisplacement& d : f.displacements) {
    lines->push_back(Format("  %-20s %12.5f %12.5f %12.4f %12.4f %10.3g",
                            d.name.c_str(), d.rotation_deg,
                            d.rotation_std_deg, d.translation_mm,
                            d.translation_std_mm, d.p_value));
  }
  lines->push_back(Format("\n  %-10s %9s %7s %9s", "view", "rms px", "dof",
                          "p-value"));
  for (const VerifyViewRow& v : f.views) {
    if (v.status != "used") {
      lines->push_back(Format("  %-10s %s: %s", v.id.c_str(),
                              v.status.c_str(), v.reason.c_str()));
    } else if (v.pose) {
      lines->push_back(Format("  %-10s %5.3f deg %6.3f mm %5d %9.3g",
                              v.id.c_str(), v.rot_deg, v.trans_mm, v.dof,
                              v.p_value));
    } else {
      lines->push_back(Format("  %-10s %9.3f %7d %9.3g", v.id.c_str(),
                              v.rms_px, v.dof, v.p_value));
    }
  }
  lines->push_back(Format("  all views: chi2 %.1f on %d dof, p %.3g (the "
                          "residuals' scatter; not the verdict)",
                          f.residual_chi2, f.residual_dof,
                          f.residual_p_value));
  for (const std::string& l : WorkingPointLines(f.points)) lines->push_back(l);
  lines->push_back(Format(
      "\n  verdict: %s (displacement chi2 %.2f on %d dof, p = %.3g, "
      "threshold %.3g)%s",
      f.moved ? "MOVED" : "consistent", f.chi2, f.dof, f.p_value,
      f.threshold,
      f.moved ? Format(": %s by %.4f deg, %.4f mm", f.moved_transform.name.c_str(),
                       f.moved_transform.rotation_deg,
                       f.moved_transform.translation_mm)
                    .c_str()
              : ""));
}

}  // namespace

bool VerifyOptions::IsValid(std::string* error) const {
  if (!(threshold > 0.0 && threshold < 1.0)) {
    *error = "the threshold must be in (0, 1)";
    return false;
  }
  return true;
}

bool Verify(const VerifyOptions& options, const CalibrationResult& result,
            const Dataset& input, VerifyOutput* out, std::string* error) {
  *out = VerifyOutput();
  if (!options.IsValid(error)) return Fail(CalibrateStatus::kBadInput, *error, out, error);
  if (input.setup != result.setup) {
    return Fail(CalibrateStatus::kBadInput,
                std::string("setup: the result is ") +
                    SetupName(result.setup) + ", the dataset " +
                    SetupName(input.setup),
                out, error);
  }
  StoredCalibration stored;
  if (!StoredCalibrationOf(result, &stored, error)) {
    return Fail(CalibrateStatus::kBadInput, "result: " + *error, out, error);
  }
  if (!input.cameras.empty()) {
    return Fail(CalibrateStatus::kBadInput,
                "the dataset is a camera rig; verify takes one camera", out,
                error);
  }
  Dataset dataset = input;
  if (!UseStoredModels(stored, &dataset, error)) {
    return Fail(CalibrateStatus::kBadInput, *error, out, error);
  }
  std::vector<ViewRecord> records;
  IntrinsicsCalibration intrinsics;
  int relabelled = 0;
  bool undetermined = false;
  if (!PrepareCameraViews(options.dataset_path, options.show_detection_progress,
                          nullptr, &dataset, &records, &intrinsics,
                          &relabelled, &undetermined, error)) {
    return Fail(undetermined ? CalibrateStatus::kUndetermined
                             : CalibrateStatus::kBadInput,
                *error, out, error);
  }
  const Dataset used = UsedSamples(dataset, records);
  if (used.samples.size() < 3) {
    const std::string why = TooFewViewsMessage(records);
    return Fail(CalibrateStatus::kUndetermined,
                "verify needs at least 3 usable views" +
                    (why.empty() ? std::string() : ": " + why),
                out, error);
  }
  RefineOptions refine;
  ApplyStoredNoiseModel(stored, /*known_pixel_sigma=*/true, &refine);
  refine.refine_robot = false;
  refine.refine_intrinsics = false;
  RefineResult fit;
  RefineSummary summary;
  if (!Refine(used, RefineInput{stored.robot_side, stored.world_side}, refine,
              &fit, &summary)) {
    return Fail(summary.status == RefineStatus::kInvalidInput
                    ? CalibrateStatus::kBadInput
                    : summary.status == RefineStatus::kDegenerate
                          ? CalibrateStatus::kUndetermined
                          : CalibrateStatus::kFailed,
                "the new views' fit: " + summary.message, out, error);
  }
  Matrix12d p_new;
  if (!UnknownsCovariance(result.setup, fit.covariance, &p_new)) {
    return Fail(CalibrateStatus::kUndetermined,
                "the new views do not determine both unknowns: " +
                    fit.covariance.message,
                out, error);
  }
  out->new_robot_side = fit.robot_side;
  out->new_world_side = fit.world_side;
  out->displacement = UnknownsDisplacement(stored.robot_side, stored.world_side,
                                           fit.robot_side, fit.world_side);
  out->displacement_covariance = stored.covariance + p_new;

  VerifyFile& f = out->file;
  f.result_path = options.result_path;
  f.dataset_path = options.dataset_path;
  std::string ignored;
  if (!options.result_path.empty()) {
    Sha256OfFile(options.result_path, &f.result_sha256, &ignored);
  }
  if (!options.dataset_path.empty()) {
    Sha256OfFile(options.dataset_path, &f.dataset_sha256, &ignored);
  }
  f.threshold = options.threshold;
  f.sigma_px = stored.sigma_px;
  f.noise_model = RobotNoiseName(stored.robot_noise);
  f.dof = 12;
  const Vector12d& d = out->displacement;
  f.chi2 = d.dot(out->displacement_covariance.ldlt().solve(d));
  f.p_value = ChiSquareSurvival(f.chi2, f.dof);
  f.moved = f.p_value < options.threshold;
  f.displacements = {
      Displacement(RobotSideName(result.setup), d.head<6>(),
                   out->displacement_covariance.block<6, 6>(0, 0)),
      Displacement(WorldSideName(result.setup), d.tail<6>(),
                   out->displacement_covariance.block<6, 6>(6, 6))};
  f.moved_transform = f.displacements[0].chi2 >= f.displacements[1].chi2
                          ? f.displacements[0]
                          : f.displacements[1];
  for (const SampleResidual& s : summary.samples) f.views_used += s.used;
  TestViews(stored, used, summary, records, &f);
  if (stored.camera_refined || stored.robot.has_value()) {
    f.notes.push_back("the stored result refined the camera or the robot: "
                      "the new views use its refined model, whose own "
                      "uncertainty is not propagated");
  }
  if (!options.points.empty()) {
    if (!ComputeWorkingPoints(stored, used, options.points, &f.points,
                              error)) {
      return Fail(CalibrateStatus::kBadInput, *error, out, error);
    }
    AddPointDisplacements(stored, fit.robot_side, fit.world_side,
                          out->displacement_covariance, used, &f.points);
  }
  ConsoleLines(*out, &out->lines);
  out->status = CalibrateStatus::kOk;
  return true;
}

}  // namespace handeye
