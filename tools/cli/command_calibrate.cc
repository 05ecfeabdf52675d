// handeye calibrate --dataset=D --out=DIR: detection (when needed), every
// closed form, the refinement and its covariance (Calibrate(),
// tools/calib/calibrate.h); writes DIR/result.yaml
// with its `report:` section, the QA page DIR/report.html and, with
// --overlays, DIR/overlays/<id>.png per view with an image (a camera rig:
// <sample id>_<camera id>.png).
// Without --dataset it runs on a built-in simulated dataset.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "core/closed_form.h"
#include "core/rig.h"
#include "core/sim/synthetic_scene.h"
#include "io/formats/dataset_io.h"
#include "io/formats/urdf_chain.h"
#include "refine/refinement.h"
#include "io/vision/image_store.h"
#include "tools/calib/calibrate.h"
#include "tools/calib/calibrate_outputs.h"
#include "tools/calib/calibrate_rig.h"
#include "tools/calib/calibrate_settings.h"
#include "tools/calib/progress.h"
#include "tools/calib/result_files.h"
#include "tools/cli/commands.h"
#include "tools/cli/exit_codes.h"
#include "tools/cli/intrinsics_flag.h"
#include "tools/cli/point_flags.h"
#include "tools/cli/stage.h"
#include "tools/cli/simulate_flags.h"

DECLARE_string(out);
DECLARE_string(dataset);
DECLARE_uint64(seed);

DEFINE_string(method, "dq_two_step",
              "closed form that seeds the refinement: dq_two_step | "
              "quat_two_step | dq_one_step | li | shah (all five are "
              "computed and reported)");
DEFINE_bool(refine, true, "refine on the corner reprojection error");
DEFINE_bool(refine_robot, false, "also refine the robot's DH offsets");
DEFINE_bool(refine_intrinsics, false,
            "also refine the camera intrinsics (default: refined when they "
            "were calibrated from the same views, by detect or by this run; "
            "--refine_intrinsics=false holds them)");
DEFINE_string(export_urdf, "",
              "with --refine_robot and a URDF robot: also write the refined "
              "chain to this file as a URDF (its joint origins carry the "
              "calibration)");
DEFINE_string(loss, "huber",
              "robust loss of the first solve: none | huber | cauchy | "
              "soft_l1 | tukey");
DEFINE_double(loss_scale_px, 1.0, "scale of the robust loss, pixels");
DEFINE_double(joint_sigma_deg, 0.0,
              "> 0: estimate a per-view joint correction with this prior "
              "(robot measurement noise), degrees");

DEFINE_double(pose_sigma_deg, 0.0,
              "> 0 (with --pose_sigma_mm): estimate a per-view correction of "
              "the measured base_from_flange with this rotation prior, "
              "degrees (robot measurement noise)");
DEFINE_double(pose_sigma_mm, 0.0,
              "> 0: translation prior of the per-view pose correction, mm");
DEFINE_string(robot_noise, "auto",
              "the robot's error: auto (a likelihood-ratio test decides "
              "whether the data show one) | none (the robot poses are exact) "
              "| joints (estimate one joint sigma) | pose (estimate a "
              "rotation and a translation sigma of base_from_flange); "
              "--joint_sigma_deg or --pose_sigma_* fix it instead");
DEFINE_double(pose_loss_scale_deg, 1.0,
              "scale of the robust loss on the rotation residual of a "
              "pose-only sample, degrees");
DEFINE_double(pose_loss_scale_mm, 5.0,
              "scale of the robust loss on the translation residual of a "
              "pose-only sample, mm");

DEFINE_double(qa_max_rms_px, 1.0,
              "QA: largest acceptable reprojection RMS of the final "
              "estimate, pixels");
DEFINE_double(qa_max_rotation_std_deg, 0.1,
              "QA: largest acceptable rotation standard deviation of any "
              "component of the two unknowns, degrees");
DEFINE_double(qa_max_translation_std_mm, 1.0,
              "QA: largest acceptable translation standard deviation of any "
              "component of the two unknowns, mm");
DEFINE_double(qa_min_sigma_ratio, 0.5,
              "QA: smallest acceptable ratio of a reported std to the "
              "leave-one-view-out (jackknife) scatter of the same component "
              "of the two unknowns (0.5: fail when a sigma is more than 2x "
              "too small)");
DEFINE_double(qa_max_pose_rotation_deg, 0.5,
              "QA: largest acceptable RMS rotation residual of the pose-only "
              "samples, degrees");
DEFINE_double(qa_max_pose_translation_mm, 5.0,
              "QA: largest acceptable RMS translation residual of the "
              "pose-only samples, mm");
DEFINE_double(qa_max_robot_rotation_deg, 0.5,
              "QA: largest acceptable estimated rotation error of the robot "
              "poses (per axis), degrees");
DEFINE_double(qa_max_robot_translation_mm, 5.0,
              "QA: largest acceptable estimated translation error of the "
              "robot poses (per axis), mm");
DEFINE_double(qa_max_robot_joint_deg, 0.1,
              "QA: largest acceptable estimated joint error of the robot, "
              "degrees");
DEFINE_double(qa_max_robot_deg, 1.0,
              "QA plausibility: an estimated robot rotation (or joint) noise "
              "above this, degrees, is more than any robot has: the data's "
              "conventions are the likelier cause");
DEFINE_double(qa_max_robot_mm, 10.0,
              "QA plausibility: an estimated robot translation noise above "
              "this, mm, is more than any robot has");
DEFINE_bool(qa_strict, false,
            "exit with code 4 when the QA verdict fails (after writing "
            "result.yaml and report.html)");
DEFINE_bool(overlays, false,
            "write DIR/overlays/<id>.png for every view with an image: "
            "detected and reprojected corners, residuals magnified");
DEFINE_string(fix, "",
              "hold parameters at measured values: NAME=VALUE[,NAME=VALUE...] "
              "with the names of result.yaml's uncertainty.parameters and "
              "the console's units (mm, deg, px), e.g. "
              "--fix=flange_from_camera.tz=71.2 (a SCARA's camera height)");
DEFINE_bool(loo, true,
            "leave-one-view-out: solve without each used view (on a camera "
            "rig: each robot pose, with all its views) in turn and report "
            "its reprojection RMS");

namespace handeye {

namespace {

bool LoadOrSimulate(Dataset* dataset, std::string* source, std::string* error,
                    int* exit_code) {
  if (!FLAGS_dataset.empty()) {
    std::vector<std::string> warnings;
    if (!ReadDataset(FLAGS_dataset, dataset, &warnings, error) ||
        !ApplyIntrinsicsFlag(dataset, error)) {
      *exit_code = kExitBadInput;
      return false;
    }
    PrintWarnings(warnings);
    if (dataset->time_offset.has_value()) {
      std::printf("  time offset (camera stamp t = robot time t + offset): "
                  "%s\n", TimeOffsetText(*dataset->time_offset).c_str());
    }
    *source = FLAGS_dataset;
    return true;
  }
  if (RigCamerasFlag() > 1) {
    RigSceneOptions rig;
    if (!RigSceneOptionsFromFlags(&rig, error)) {
      *exit_code = kExitBadInput;
      return false;
    }
    *dataset = MakeRigScene(rig);
    *source = "built-in simulated rig (seed " + std::to_string(FLAGS_seed) +
              ", " + std::to_string(rig.num_cameras) + " cameras, " +
              std::to_string(dataset->samples.size()) + " views, " +
              SetupName(rig.setup) + ")";
    return true;
  }
  SceneOptions options;
  if (!SceneOptionsFromFlags(&options, error)) {
    *exit_code = kExitBadInput;
    return false;
  }
  if (!SynthesizeScene(options, dataset, nullptr, error)) {
    *exit_code = kExitFailure;
    return false;
  }
  *source = "built-in simulated dataset (seed " + std::to_string(FLAGS_seed) +
            ", " + std::to_string(options.views) + " views, " +
            SetupName(options.setup) + ")";
  return true;
}

// The calibrate flags as the settings CalibrateOptionsFromSettings checks
// (tools/calib/calibrate_settings.h; the Python module builds the same).
CalibrateSettings SettingsFromFlags() {
  CalibrateSettings s;
  s.method = FLAGS_method;
  s.refine = FLAGS_refine;
  s.refine_robot = FLAGS_refine_robot;
  s.refine_intrinsics = FLAGS_refine_intrinsics;
  s.refine_intrinsics_given =
      !gflags::GetCommandLineFlagInfoOrDie("refine_intrinsics").is_default;
  s.loss = FLAGS_loss;
  s.loss_scale_px = FLAGS_loss_scale_px;
  s.joint_sigma_deg = FLAGS_joint_sigma_deg;
  s.pose_sigma_deg = FLAGS_pose_sigma_deg;
  s.pose_sigma_mm = FLAGS_pose_sigma_mm;
  s.robot_noise = FLAGS_robot_noise;
  s.pose_loss_scale_deg = FLAGS_pose_loss_scale_deg;
  s.pose_loss_scale_mm = FLAGS_pose_loss_scale_mm;
  s.qa_max_rms_px = FLAGS_qa_max_rms_px;
  s.qa_max_rotation_std_deg = FLAGS_qa_max_rotation_std_deg;
  s.qa_max_translation_std_mm = FLAGS_qa_max_translation_std_mm;
  s.qa_min_sigma_ratio = FLAGS_qa_min_sigma_ratio;
  s.qa_max_pose_rotation_deg = FLAGS_qa_max_pose_rotation_deg;
  s.qa_max_pose_translation_mm = FLAGS_qa_max_pose_translation_mm;
  s.qa_max_robot_rotation_deg = FLAGS_qa_max_robot_rotation_deg;
  s.qa_max_robot_translation_mm = FLAGS_qa_max_robot_translation_mm;
  s.qa_max_robot_joint_deg = FLAGS_qa_max_robot_joint_deg;
  s.qa_max_robot_deg = FLAGS_qa_max_robot_deg;
  s.qa_max_robot_mm = FLAGS_qa_max_robot_mm;
  s.loo = FLAGS_loo;
  s.fix = FLAGS_fix;
  return s;
}

int ExitCodeOf(CalibrateStatus status) {
  switch (status) {
    case CalibrateStatus::kOk:
      return kExitOk;
    case CalibrateStatus::kBadInput:
      return kExitBadInput;
    case CalibrateStatus::kUndetermined:
      return kExitUndetermined;
    case CalibrateStatus::kFailed:
      break;
  }
  return kExitFailure;
}

void PrintLines(const std::vector<std::string>& lines) {
  for (const std::string& line : lines) std::printf("%s\n", line.c_str());
}

// --export_urdf: the refined robot as a URDF file (kExitOk when the flag
// is not given).
int ExportRefinedUrdf(const CalibrateOutput& out) {
  if (FLAGS_export_urdf.empty()) return kExitOk;
  if (!out.refined || !out.refine_result.robot.has_value()) {
    PrintError("calibrate", "--export_urdf: the robot was not refined");
    return kExitFailure;
  }
  std::string error;
  if (!ExportUrdf(*out.refine_result.robot, FLAGS_export_urdf, &error)) {
    PrintError("calibrate", error);
    return kExitBadInput;
  }
  std::printf("  wrote %s\n", FLAGS_export_urdf.c_str());
  return kExitOk;
}

// --overlays: the residuals drawn on the views' images, from the images
// detection kept (`images`).
void WriteOverlayImages(const CalibrateOutput& out, const ReportData& report,
                        ImageStore* images) {
  SetStage("writing the overlays");
  std::vector<std::string> warnings;
  std::string dir;
  // A camera rig: every camera's views, "<sample>_<camera>.png". The
  // kept images are keyed by sample id alone, so a rig's cameras decode
  // their own images again.
  const bool rig = IsRig(out.dataset);
  const std::vector<Dataset> views =
      rig ? RigViewDatasets(out.dataset) : std::vector<Dataset>{out.dataset};
  int written = 0;
  for (const Dataset& d : views) {
    written += WriteOverlays(d, FLAGS_dataset, report, FLAGS_out, &warnings,
                             &dir, rig ? nullptr : images);
  }
  PrintWarnings(warnings);
  if (written > 0) {
    std::printf("  wrote %d overlays in %s (residuals magnified, the factor "
                "is printed in each image)\n", written, dir.c_str());
  }
}

int RunCalibrate() {
  if (FLAGS_out.empty()) {
    PrintError("calibrate", "flag --out is required (the output directory)");
    return kExitBadInput;
  }
  CalibrateOptions options;
  std::string error;
  if (!CalibrateOptionsFromSettings(SettingsFromFlags(), OptionStyle(),
                                    &options, &error)) {
    PrintError("calibrate", error);
    return kExitBadInput;
  }
  options.dataset_path = FLAGS_dataset;
  options.show_detection_progress = true;
  // With --overlays, the images detection decodes are drawn on afterwards
  // instead of being decoded a second time.
  ImageStore images;
  if (FLAGS_overlays) options.keep_images = &images;
  // The leave-one-out line, shown once the stage has run for 2 s.
  // A rig holds out robot poses (every view of a sample), one camera views.
  auto loo_line = std::make_shared<std::unique_ptr<ProgressLine>>();
  auto loo_unit = std::make_shared<std::string>("views");
  options.leave_one_out_progress = [loo_line, loo_unit](int done, int total,
                                                        double) {
    if (!*loo_line) {
      *loo_line = std::make_unique<ProgressLine>("leave-one-out", *loo_unit,
                                                 total);
    }
    (*loo_line)->Update(done);
  };

  if (!FLAGS_export_urdf.empty() && !(FLAGS_refine && FLAGS_refine_robot)) {
    PrintError("calibrate",
               "flag --export_urdf needs --refine_robot (and --refine)");
    return kExitBadInput;
  }

  Dataset dataset;
  int exit_code = kExitFailure;
  SetStage("reading the dataset");
  if (!LoadOrSimulate(&dataset, &options.source_description, &error,
                      &exit_code)) {
    PrintError("calibrate", error);
    return exit_code;
  }
  if (!FLAGS_export_urdf.empty() &&
      !(dataset.robot.has_value() && dataset.robot->IsUrdf())) {
    PrintError("calibrate",
               "flag --export_urdf needs a URDF robot (robot: {urdf: ...}) "
               "in the dataset");
    return kExitBadInput;
  }
  std::string prior_sha256;
  if (!ApplyPriorFlag(&dataset, &options, &prior_sha256, &error)) {
    PrintError("calibrate", error);
    return kExitBadInput;
  }

  CalibrateOutput out;
  if (IsRig(dataset)) *loo_unit = "robot poses";
  SetStage("calibrating (detection, closed forms, refinement)");
  const bool ok = Calibrate(options, dataset, &out, &error);
  PrintLines(out.lines);
  if (!ok) {
    PrintError("calibrate", error);
    return ExitCodeOf(out.status);
  }

  if (!AddPriorAndPoints(prior_sha256, &out, &exit_code, &error)) {
    PrintError("calibrate", error);
    return exit_code;
  }
  std::string path, html;
  SetStage("writing result.yaml and report.html");
  if (!WriteResultFiles(out.result, FLAGS_out, &path, &html, &error)) {
    PrintError("calibrate", error);
    return kExitBadInput;
  }
  std::printf("\n  wrote %s\n  wrote %s\n", path.c_str(), html.c_str());
  exit_code = ExportRefinedUrdf(out);
  if (exit_code != kExitOk) return exit_code;
  if (!out.result.report.has_value()) return kExitOk;
  const ReportData& report = *out.result.report;
  if (FLAGS_overlays) WriteOverlayImages(out, report, &images);
  if (!out.conventions_fix.empty()) {
    PrintError("calibrate", "refused: the answer is implausible, the data's "
                            "conventions are the likelier cause: " +
                                out.conventions_fix);
    return kExitUndetermined;
  }
  if (FLAGS_qa_strict && !report.qa.pass) {
    PrintError("calibrate", "QA failed (--qa_strict): " + report.qa.summary);
    return kExitQaFailed;
  }
  return kExitOk;
}

}  // namespace

const Command& CalibrateCommand() {
  static const Command command = {
      "calibrate",
      "closed form, refinement, covariance and the QA report: "
      "DIR/result.yaml and DIR/report.html (without "
      "--dataset: a built-in simulated dataset, configured by the simulate "
      "flags)",
      {"dataset", "intrinsics", "out", "method", "refine", "refine_robot", "export_urdf",
       "refine_intrinsics", "loss", "loss_scale_px", "seed",
       "joint_sigma_deg", "pose_sigma_deg", "pose_sigma_mm", "robot_noise",
       "pose_loss_scale_deg", "pose_loss_scale_mm",
       // The built-in simulated dataset: the simulate flags but --render.
       "setup", "views", "pixel_noise", "robot", "joint_noise_deg",
       "dh_noise", "pose_noise_deg", "pose_noise_mm", "distortion",
       "outliers", "outlier_px", "bad_views", "board", "board_cols",
       "board_rows", "square_mm", "camera_width", "camera_height", "focal_px",
       "qa_max_rms_px", "qa_max_rotation_std_deg", "qa_max_translation_std_mm",
       "qa_min_sigma_ratio", "qa_max_pose_rotation_deg",
       "qa_max_pose_translation_mm", "qa_max_robot_rotation_deg",
       "qa_max_robot_translation_mm", "qa_max_robot_joint_deg", "qa_strict",
       "qa_max_robot_deg", "qa_max_robot_mm",
       "overlays", "loo", "cameras", "baseline_mm", "prior", "point_mm",
       "points", "fix"},
      &RunCalibrate};
  return command;
}

}  // namespace handeye
