#include "tools/calib/pipeline.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <new>
#include <thread>

#include "core/axyb_mapping.h"
#include "core/camera.h"
#include "core/limits.h"
#include "core/rotation.h"
#include "core/sim/synthetic_scene.h"
#include "core/target.h"
#include "core/target_symmetry.h"
#include "io/formats/dataset_io.h"
#include "io/vision/detect.h"
#include "io/vision/image_store.h"
#include "io/vision/intrinsics.h"
#include "io/vision/pnp.h"
#include "tools/calib/progress.h"

namespace handeye {

unsigned ImagesWithinBudget(int width, int height) {
  const std::int64_t bytes = std::int64_t{std::max(width, 1)} *
                             std::max(height, 1) * kImageBytesPerPixel;
  return static_cast<unsigned>(
      std::clamp<std::int64_t>(kImageMemoryBudgetBytes / bytes, 1, 1024));
}

bool DetectCorners(const std::string& dataset_path, Dataset* dataset,
                   std::vector<ViewRecord>* records, bool show_progress,
                   std::string* error, ImageStore* keep) {
  std::vector<size_t> todo;
  for (size_t i = 0; i < dataset->samples.size(); ++i) {
    const Sample& s = dataset->samples[i];
    if (s.corners.empty() && !s.image.empty() && !s.camera_from_target) {
      todo.push_back(i);
    }
  }
  records->assign(dataset->samples.size(), ViewRecord());
  for (size_t i = 0; i < dataset->samples.size(); ++i) {
    (*records)[i].id = dataset->samples[i].id;
  }
  if (todo.empty()) return true;
  if (!dataset->target.has_value()) {
    *error = "samples carry images but the dataset has no 'target'";
    return false;
  }
  const TargetSpec target = *dataset->target;
  const CameraModel* camera =
      dataset->camera.has_value() ? &*dataset->camera : nullptr;
  DetectOptions options;
  std::atomic<size_t> next{0}, done{0};
  // Per image, so that the error reported is that of the first image in
  // the dataset's order whichever thread meets it first.
  std::vector<std::string> errors(todo.size());
  ProgressLine progress("detect", "views", static_cast<int>(todo.size()),
                        show_progress);
  // One image: decoded, its size checked against the camera's, detected.
  // The error for a sample that cannot be used, else "".
  auto one = [&](size_t k) -> std::string {
    Sample& sample = dataset->samples[todo[k]];
    const std::string path = ResolveDatasetPath(dataset_path, sample.image);
    cv::Mat gray;
    std::string message;
    if (!LoadImageGray(path, &gray, &message)) {
      return "sample \"" + sample.id + "\": " + message;
    }
    if (camera != nullptr &&
        (gray.cols != camera->width || gray.rows != camera->height)) {
      return "sample \"" + sample.id + "\": image '" + path + "' is " +
             std::to_string(gray.cols) + "x" + std::to_string(gray.rows) +
             " pixels, the camera is " + std::to_string(camera->width) + "x" +
             std::to_string(camera->height) +
             " (camera.width and camera.height must be the size of every "
             "image)";
    }
    std::vector<CornerObservation> corners;
    ViewRecord& record = (*records)[todo[k]];
    if (DetectTarget(gray, target, options, &corners, &message)) {
      sample.corners = std::move(corners);
      record.detected = true;
      if (keep != nullptr) keep->Put(sample.id, gray);
    } else {
      record.reason = "no " + std::string(TargetTypeName(target.type)) +
                      " found in " + sample.image + ": " + message;
    }
    return "";
  };
  auto worker = [&]() {
    for (size_t k = next++; k < todo.size(); k = next++) {
      // A worker thread must not let an allocation failure escape (that
      // would abort the process): it is this sample's error.
      try {
        errors[k] = one(k);
      } catch (const std::bad_alloc&) {
        errors[k] = "sample \"" + dataset->samples[todo[k]].id +
                    "\": out of memory decoding or detecting its image";
      } catch (const cv::Exception& e) {
        errors[k] = "sample \"" + dataset->samples[todo[k]].id +
                    "\": detection failed: " + e.what();
      }
      progress.Update(static_cast<int>(++done));
    }
  };
  // Images in flight at once: as many as the image memory budget holds at
  // kImageBytesPerPixel for the camera's size (at least one).
  const unsigned threads = std::max(
      1u, std::min<unsigned>(
              {std::thread::hardware_concurrency(),
               static_cast<unsigned>(todo.size()),
               ImagesWithinBudget(camera != nullptr ? camera->width : 0,
                                  camera != nullptr ? camera->height : 0)}));
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  progress.Finish();
  for (const std::string& e : errors) {
    if (!e.empty()) {
      *error = e;
      return false;
    }
  }
  return true;
}

bool CalibrateIntrinsicsIfMissing(Dataset* dataset,
                                  const std::vector<ViewRecord>& records,
                                  IntrinsicsCalibration* out,
                                  std::string* error) {
  *out = IntrinsicsCalibration();
  if (!dataset->camera.has_value() || dataset->camera->HasIntrinsics()) {
    return true;
  }
  if (!dataset->target.has_value()) {
    *error = "the camera has no intrinsics and the dataset no 'target' to "
             "calibrate them from";
    return false;
  }
  std::vector<std::vector<CornerObservation>> views;
  for (size_t i = 0; i < dataset->samples.size(); ++i) {
    const bool set_aside = i < records.size() && !records[i].reason.empty();
    views.push_back(set_aside ? std::vector<CornerObservation>()
                              : dataset->samples[i].corners);
  }
  CameraModel camera = *dataset->camera;
  IntrinsicsSummary summary;
  if (!CalibrateIntrinsics(*dataset->target, views, IntrinsicsOptions(),
                           &camera, &summary, error)) {
    return false;
  }
  dataset->camera = camera;
  out->performed = true;
  out->rms_px = summary.rms_px;
  out->parameters = summary.parameters;
  // The record that goes into a dataset written from this one (detect),
  // so that a later calibration knows the intrinsics came from these views.
  IntrinsicsProvenance provenance;
  provenance.calibrated_from = kCalibratedFromViews;
  if (summary.covariance.rows() ==
      static_cast<int>(summary.parameters.size())) {
    for (const IntrinsicUncertainty& p : summary.parameters) {
      provenance.labels.push_back("camera." + p.name);
    }
    provenance.covariance = summary.covariance;
  }
  dataset->camera_provenance = provenance;
  return true;
}

void ComputeViewPoses(const Dataset& dataset,
                      std::vector<ViewRecord>* records) {
  if (records->size() != dataset.samples.size()) {
    records->assign(dataset.samples.size(), ViewRecord());
  }
  std::vector<double> pnp_rms;
  for (size_t i = 0; i < dataset.samples.size(); ++i) {
    const Sample& sample = dataset.samples[i];
    ViewRecord& record = (*records)[i];
    record.id = sample.id;
    record.corners = static_cast<int>(sample.corners.size());
    record.used = false;
    if (!record.reason.empty()) continue;  // e.g. no detection
    if (!SampleBaseFromFlange(dataset, sample, &record.base_from_flange)) {
      record.reason = "no robot pose";
      continue;
    }
    if (sample.camera_from_target.has_value()) {
      record.camera_from_target = *sample.camera_from_target;
      record.used = true;
      continue;
    }
    if (sample.corners.empty()) {
      record.reason = "no corners and no camera_from_target";
      continue;
    }
    if (!dataset.camera.has_value() || !dataset.camera->HasIntrinsics() ||
        !dataset.target.has_value()) {
      record.reason = "corners without camera intrinsics or target";
      continue;
    }
    std::string message;
    if (!EstimateCameraFromTarget(*dataset.camera, *dataset.target,
                                  sample.corners, &record.camera_from_target,
                                  &record.pnp_rms_px, &message)) {
      record.reason = "PnP failed: " + message;
      continue;
    }
    record.used = true;
    pnp_rms.push_back(record.pnp_rms_px);
  }
  if (pnp_rms.size() >= 3) {
    std::vector<double> sorted = pnp_rms;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2,
                     sorted.end());
    const double median = sorted[sorted.size() / 2];
    const double limit = std::max(1.0, 5.0 * median);
    for (ViewRecord& record : *records) {
      if (record.used && record.pnp_rms_px > limit) {
        record.used = false;
        char buffer[160];
        std::snprintf(buffer, sizeof(buffer),
                      "PnP residual %.2f px is far above the views' median "
                      "%.2f px",
                      record.pnp_rms_px, median);
        record.reason = buffer;
      }
    }
  }
}

bool UnifyTargetLabels(Dataset* dataset, std::vector<ViewRecord>* records,
                       int* relabelled, std::string* error) {
  *relabelled = 0;
  if (!dataset->target.has_value()) return true;
  const std::vector<TargetSymmetry> symmetries =
      TargetSymmetries(*dataset->target);
  if (symmetries.size() < 2) return true;
  std::vector<size_t> views;
  std::vector<Rigid3d> a, b;
  for (size_t i = 0; i < records->size(); ++i) {
    const ViewRecord& r = (*records)[i];
    if (!r.used || dataset->samples[i].corners.empty()) continue;
    views.push_back(i);
    a.push_back(AxybA(dataset->setup, r.base_from_flange));
    b.push_back(AxybB(r.camera_from_target));
  }
  const TargetLabelDecision decision = DecideTargetLabels(a, b, symmetries);
  if (decision.implausible) {
    *error = std::to_string(decision.proposed) + " of " +
             std::to_string(views.size()) +
             " views disagree with the robot motion the way a turned " +
             TargetTypeName(dataset->target->type) +
             " would; more than a third is not a symmetric board: the robot "
             "model (DH parameters, joint order or units) or the pose "
             "directions (base_from_flange inverted?) are the likelier cause";
    return false;
  }
  for (size_t k = 0; k < views.size(); ++k) {
    if (decision.choice[k] == 0) continue;
    const TargetSymmetry& sym = symmetries[decision.choice[k]];
    ViewRecord& record = (*records)[views[k]];
    for (CornerObservation& corner : dataset->samples[views[k]].corners) {
      corner.id = sym.id_map[corner.id];
    }
    std::sort(dataset->samples[views[k]].corners.begin(),
              dataset->samples[views[k]].corners.end(),
              [](const CornerObservation& x, const CornerObservation& y) {
                return x.id < y.id;
              });
    record.camera_from_target =
        record.camera_from_target * sym.new_from_old.Inverse();
    record.relabel_quarter_turns = sym.quarter_turns;
    ++*relabelled;
  }
  return true;
}

int UnifyTargetLabels(Dataset* dataset, std::vector<ViewRecord>* records) {
  int relabelled = 0;
  std::string ignored;
  UnifyTargetLabels(dataset, records, &relabelled, &ignored);
  return relabelled;
}

bool PrepareCameraViews(const std::string& dataset_path, bool show_progress,
                        ImageStore* keep, Dataset* dataset,
                        std::vector<ViewRecord>* records,
                        IntrinsicsCalibration* intrinsics, int* relabelled,
                        bool* undetermined, std::string* error) {
  *undetermined = false;
  if (!DetectCorners(dataset_path, dataset, records, show_progress, error,
                     keep)) {
    return false;
  }
  if (!CalibrateIntrinsicsIfMissing(dataset, *records, intrinsics, error)) {
    *undetermined = true;
    return false;
  }
  ComputeViewPoses(*dataset, records);
  return UnifyTargetLabels(dataset, records, relabelled, error);
}

std::vector<ClosedFormRun> RunClosedForms(Setup setup,
                                          const std::vector<ViewRecord>& records,
                                          ClosedFormMethod chosen) {
  std::vector<Rigid3d> a, b;
  for (const ViewRecord& record : records) {
    if (!record.used) continue;
    a.push_back(AxybA(setup, record.base_from_flange));
    b.push_back(AxybB(record.camera_from_target));
  }
  std::vector<ClosedFormMethod> methods = {chosen};
  for (ClosedFormMethod m : AllClosedFormMethods()) {
    if (m != chosen) methods.push_back(m);
  }
  std::vector<ClosedFormRun> runs;
  for (ClosedFormMethod method : methods) {
    ClosedFormRun run;
    run.method = method;
    ClosedFormOptions options;
    options.method = method;
    // One rotation axis: hold the robot side's translation along it (Y is
    // flange_from_target for eye_to_hand, core/axyb_mapping.h).
    options.one_axis_hold_y = setup == Setup::kEyeToHand;
    Rigid3d x, y;
    run.ok = SolveAxyb(a, b, options, &x, &y, &run.summary);
    if (run.ok) AxybToNamed(setup, x, y, &run.robot_side, &run.world_side);
    runs.push_back(run);
  }
  return runs;
}

double ChainReprojectionRms(const Dataset& dataset, const Rigid3d& robot_side,
                            const Rigid3d& world_side,
                            std::vector<double>* per_sample) {
  if (per_sample != nullptr) per_sample->assign(dataset.samples.size(), 0.0);
  if (!dataset.camera.has_value() || !dataset.target.has_value()) return 0.0;
  const std::vector<Eigen::Vector3d> points = CornersInTarget(*dataset.target);
  double total = 0.0;
  int count = 0;
  for (size_t i = 0; i < dataset.samples.size(); ++i) {
    const Sample& sample = dataset.samples[i];
    Rigid3d base_from_flange;
    if (sample.corners.empty() ||
        !SampleBaseFromFlange(dataset, sample, &base_from_flange)) {
      continue;
    }
    const Rigid3d camera_from_target = SceneCameraFromTarget(
        dataset.setup, robot_side, world_side, base_from_flange);
    double sum = 0.0;
    int n = 0;
    for (const CornerObservation& corner : sample.corners) {
      if (corner.id < 0 || corner.id >= static_cast<int>(points.size())) continue;
      Eigen::Vector2d uv;
      if (!Project(*dataset.camera, camera_from_target * points[corner.id], &uv)) {
        continue;
      }
      sum += (uv - corner.uv).squaredNorm();
      ++n;
    }
    if (n > 0 && per_sample != nullptr) (*per_sample)[i] = std::sqrt(sum / n);
    total += sum;
    count += n;
  }
  return count > 0 ? std::sqrt(total / count) : 0.0;
}

Dataset UsedSamples(const Dataset& dataset,
                    const std::vector<ViewRecord>& records) {
  Dataset out = dataset;
  out.samples.clear();
  for (size_t i = 0; i < dataset.samples.size(); ++i) {
    if (records[i].used) out.samples.push_back(dataset.samples[i]);
  }
  return out;
}

ClosedFormSolution ToSolution(const ClosedFormRun& run) {
  ClosedFormSolution solution;
  solution.method = ClosedFormMethodName(run.method);
  solution.robot_side = run.robot_side;
  solution.world_side = run.world_side;
  const ClosedFormSummary& s = run.summary;
  ClosedFormDiagnostics& d = solution.diagnostics;
  d.singular_values = s.singular_values;
  d.status = ClosedFormStatusName(s.status);
  d.message = s.message;
  d.num_poses = s.num_poses;
  d.gap = s.gap;
  d.rho = s.rho;
  d.phi_rms_deg = s.rotation_noise_rms * 180.0 / M_PI;
  d.predicted_rotation_error_deg = s.predicted_rotation_error * 180.0 / M_PI;
  d.mean_rotation_residual_deg = s.mean_rotation_residual * 180.0 / M_PI;
  d.mean_translation_residual_m = s.mean_translation_residual;
  d.undetermined_axis = s.undetermined_axis;
  return solution;
}

std::string TooFewViewsMessage(const std::vector<ViewRecord>& records) {
  int usable = 0;
  const ViewRecord* first_aside = nullptr;
  for (const ViewRecord& r : records) {
    usable += r.used;
    if (!r.used && first_aside == nullptr) first_aside = &r;
  }
  if (usable >= 3 || first_aside == nullptr) return "";
  return std::to_string(usable) + " of " + std::to_string(records.size()) +
         " views usable, at least 3 are needed; " +
         std::to_string(records.size() - usable) +
         " set aside, the first (\"" + first_aside->id +
         "\") because: " + first_aside->reason;
}

}  // namespace handeye
