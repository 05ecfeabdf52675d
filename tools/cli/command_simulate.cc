// handeye simulate --out=DIR: a synthetic dataset with ground truth.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "core/sim/scene_camera.h"
#include "core/sim/synthetic_scene.h"
#include "io/formats/atomic_file.h"
#include "io/formats/dataset_io.h"
#include "io/vision/render.h"
#include "tools/cli/commands.h"
#include "tools/cli/exit_codes.h"
#include "tools/cli/stage.h"
#include "tools/cli/simulate_flags.h"

DECLARE_string(out);
DECLARE_uint64(seed);

DEFINE_string(setup, "eye_in_hand", "eye_in_hand | eye_to_hand");
DEFINE_int32(views, 20, "number of views");
DEFINE_double(pixel_noise, 0.3, "corner noise, pixels (std per image axis)");
DEFINE_bool(render, false,
            "also write PNG images of the board (DIR/images/); the samples "
            "then carry images instead of corners");
DEFINE_string(robot, "paper",
              "simulate: the nominal robot model: 'paper' (the six-joint arm "
              "of the paper's "
              "Table 4), 'panda' (the Franka Panda's seven-joint modified-DH "
              "table, with joint limits), 'positioner' (a two-axis part "
              "positioner; use with --setup=eye_to_hand: the target on its "
              "table), 'scara' (R R P R, every axis vertical: one translation "
              "is then undetermined, see README), or 'none' for samples that carry base_from_flange "
              "poses only; import --from=streams: the robot pose stream CSV "
              "(t,x,y,z,qx,qy,qz,qw), which must then be given");
DEFINE_double(joint_noise_deg, 0.0, "encoder noise on the reported joints, deg");
DEFINE_string(dh_noise, "0",
              "true robot = nominal + N(0, s^2) per DH parameter: 'MM,DEG' "
              "(lengths in mm, angles in deg) or one number for both");
DEFINE_double(pose_noise_deg, 0.0,
              "with --robot=none: rotation noise of the reported poses, deg");
DEFINE_double(pose_noise_mm, 0.0,
              "with --robot=none: translation noise of the reported poses, mm");
DEFINE_bool(distortion, false, "give the camera a mild OpenCV distortion");
DEFINE_double(outliers, 0.0, "fraction of corners displaced by --outlier_px");
DEFINE_double(outlier_px, 20.0, "displacement of an outlier corner, pixels");
DEFINE_int32(bad_views, 0, "views whose reported robot pose is wrong");
DEFINE_string(board, "chessboard",
              "chessboard | circles | asymmetric_circles | charuco");
DEFINE_int32(board_cols, 9, "board columns (inner corners, dots or squares)");
DEFINE_int32(board_rows, 6, "board rows");
DEFINE_double(square_mm, 25.0, "corner / dot spacing, mm");
DEFINE_int32(camera_width, 1600, "image width, pixels");
DEFINE_int32(camera_height, 1200, "image height, pixels");
DEFINE_double(focal_px, 1400.0, "focal length, pixels");
DEFINE_string(camera_model, "",
              "pinhole | opencv | kannala_brandt | double_sphere | eucm | "
              "mei: the camera model, with a typical lens of that model "
              "(README, 'Camera models'); default pinhole (opencv with "
              "--distortion)");
DEFINE_double(fov_deg, 0.0,
              "horizontal field of view, deg: the focal length that gives "
              "it (instead of --focal_px); default 190 for the wide-angle "
              "models");
DEFINE_string(camera_shift_mm, "",
              "x,y,z: a bumped camera, moved by this much in its own frame "
              "(mm) after the cell was laid out, the target staying put "
              "(for handeye verify)");

namespace handeye {

namespace {

bool ParseDhNoise(const std::string& text, double* mm, double* deg,
                  std::string* error) {
  std::stringstream in(text);
  std::string a, b;
  std::getline(in, a, ',');
  const bool two = static_cast<bool>(std::getline(in, b, ','));
  try {
    size_t used = 0;
    *mm = std::stod(a, &used);
    if (used != a.size()) throw std::invalid_argument(a);
    *deg = *mm;
    if (two) {
      *deg = std::stod(b, &used);
      if (used != b.size()) throw std::invalid_argument(b);
    }
  } catch (const std::exception&) {
    *error = "flag --dh_noise: expected 'MM,DEG' or one number, got '" +
             text + "'";
    return false;
  }
  if (!(*mm >= 0.0) || !(*deg >= 0.0)) {
    *error = "flag --dh_noise: must not be negative";
    return false;
  }
  return true;
}

// --camera_model, --fov_deg, --focal_px, --distortion and the image size.
bool SceneCameraFromFlags(CameraModel* camera, std::string* error) {
  CameraModelType model = FLAGS_distortion ? CameraModelType::kOpenCv
                                           : CameraModelType::kPinhole;
  if (!FLAGS_camera_model.empty()) {
    if (!ParseCameraModelName(FLAGS_camera_model, &model)) {
      *error = "flag --camera_model: unknown model '" + FLAGS_camera_model +
               "' (pinhole | opencv | kannala_brandt | double_sphere | eucm "
               "| mei)";
      return false;
    }
    if (FLAGS_distortion && model != CameraModelType::kOpenCv) {
      *error = "flag --distortion goes with --camera_model=opencv only";
      return false;
    }
  }
  const double fov = FLAGS_fov_deg > 0.0     ? FLAGS_fov_deg
                     : IsWideAngle(model) ? 190.0
                                          : 0.0;
  if (fov > 0.0) {
    gflags::CommandLineFlagInfo info;
    if (gflags::GetCommandLineFlagInfo("focal_px", &info) &&
        !info.is_default) {
      *error = "flags --focal_px and --fov_deg (or a wide-angle "
               "--camera_model) both set the focal length; give one";
      return false;
    }
    if (!SceneCameraForFov(model, fov, FLAGS_camera_width,
                           FLAGS_camera_height, camera, error)) {
      *error = "flag --fov_deg: " + *error;
      return false;
    }
    return true;
  }
  *camera = DefaultSceneCamera(model == CameraModelType::kOpenCv);
  camera->width = FLAGS_camera_width;
  camera->height = FLAGS_camera_height;
  camera->fx = camera->fy = FLAGS_focal_px;
  camera->cx = 0.5 * (FLAGS_camera_width - 1);
  camera->cy = 0.5 * (FLAGS_camera_height - 1);
  return true;
}

}  // namespace

bool SceneOptionsFromFlags(SceneOptions* options, std::string* error) {
  if (!ParseSetup(FLAGS_setup, &options->setup)) {
    *error = "flag --setup: unknown setup '" + FLAGS_setup +
             "' (eye_in_hand | eye_to_hand)";
    return false;
  }
  options->views = FLAGS_views;
  options->pixel_noise = FLAGS_pixel_noise;
  options->seed = FLAGS_seed;
  if (FLAGS_robot == "none") {
    options->use_joints = false;
    options->pose_noise_rotation = FLAGS_pose_noise_deg * M_PI / 180.0;
    options->pose_noise_translation = FLAGS_pose_noise_mm * 1e-3;
  } else if (!BuiltinRobot(FLAGS_robot, &options->robot)) {
    *error = "flag --robot: unknown robot model '" + FLAGS_robot +
             "' (paper | panda | positioner | scara | none)";
    return false;
  }
  options->joint_noise = FLAGS_joint_noise_deg * M_PI / 180.0;
  double dh_mm = 0.0, dh_deg = 0.0;
  if (!ParseDhNoise(FLAGS_dh_noise, &dh_mm, &dh_deg, error)) return false;
  options->dh_noise_length = dh_mm * 1e-3;
  options->dh_noise_angle = dh_deg * M_PI / 180.0;
  options->distortion = FLAGS_distortion;
  options->outlier_fraction = FLAGS_outliers;
  options->outlier_px = FLAGS_outlier_px;
  options->bad_views = FLAGS_bad_views;
  options->cameras = RigCamerasFlag();
  options->baseline = RigBaselineFlag();
  if (!FLAGS_camera_shift_mm.empty()) {
    double v[3];
    char tail = 0;
    if (std::sscanf(FLAGS_camera_shift_mm.c_str(), "%lf,%lf,%lf%c", &v[0],
                    &v[1], &v[2], &tail) != 3 ||
        !std::isfinite(v[0]) || !std::isfinite(v[1]) ||
        !std::isfinite(v[2])) {
      *error = "flag --camera_shift_mm: expected x,y,z in mm, got '" +
               FLAGS_camera_shift_mm + "'";
      return false;
    }
    options->camera_shift = Eigen::Vector3d(v[0], v[1], v[2]) * 1e-3;
  }

  TargetSpec target;
  if (!ParseTargetType(FLAGS_board, &target.type) ||
      target.type == TargetType::kPoints ||
      target.type == TargetType::kMarker) {
    *error = "flag --board: unknown board '" + FLAGS_board +
             "' (chessboard | circles | asymmetric_circles | charuco)";
    return false;
  }
  target.cols = FLAGS_board_cols;
  target.rows = FLAGS_board_rows;
  target.square = FLAGS_square_mm * 1e-3;
  if (target.type == TargetType::kCharuco) target.marker = 0.75 * target.square;
  options->target = target;

  if (!SceneCameraFromFlags(&options->camera, error)) return false;
  return options->IsValid(error);
}

namespace {

// Renders every camera's view of every sample into DIR/images/<id>.png
// (one camera; the sample then names its image) or
// DIR/images/<id>_<camera>.png (a rig; the sample's view of that camera
// names it); the corners are dropped: detection finds them in the images.
bool RenderImages(const SceneTruth& truth, const std::string& out_dir,
                  Dataset* dataset, std::string* error) {
  const std::filesystem::path images = std::filesystem::path(out_dir) / "images";
  std::error_code ec;
  std::filesystem::create_directories(images, ec);
  if (ec) {
    *error = "cannot create " + images.string() + ": " + ec.message();
    return false;
  }
  RenderOptions render;
  render.blur_sigma_px = 0.8;
  render.noise_sigma = 2.0;
  render.light_gradient = 0.2;
  render.light_gradient_angle = 0.7;
  render.vignette = 0.2;
  const size_t num_cameras = truth.cameras.size();
  for (size_t i = 0; i < dataset->samples.size(); ++i) {
    Sample& sample = dataset->samples[i];
    for (size_t k = 0; k < num_cameras; ++k) {
      render.seed = FLAGS_seed * 1000003u + i * num_cameras + k;
      const std::string name =
          num_cameras == 1 ? sample.id : sample.id + "_" + truth.cameras[k].id;
      std::string png;
      if (!RenderTargetPng(truth.camera, *dataset->target,
                           truth.CameraFromTarget(static_cast<int>(i),
                                                  static_cast<int>(k)),
                           render, &png, error)) {
        *error = "sample \"" + sample.id + "\"" +
                 (num_cameras == 1 ? "" : " camera '" + truth.cameras[k].id +
                                              "'") +
                 ": " + *error;
        return false;
      }
      if (!WriteFileAtomically((images / (name + ".png")).string(), png,
                               error)) {
        return false;
      }
      const std::string relative = "images/" + name + ".png";
      if (num_cameras == 1) {
        sample.image = relative;
        sample.corners.clear();
      } else {
        sample.views[k].image = relative;
        sample.views[k].corners.clear();
      }
    }
  }
  return true;
}

int RunSimulate() {
  if (FLAGS_out.empty()) {
    PrintError("simulate", "flag --out is required (the output directory)");
    return kExitBadInput;
  }
  SceneOptions options;
  std::string error;
  if (!SceneOptionsFromFlags(&options, &error)) {
    PrintError("simulate", error);
    return kExitBadInput;
  }
  Dataset dataset;
  SceneTruth truth;
  SetStage("simulating the scene");
  if (!SynthesizeScene(options, &dataset, &truth, &error)) {
    PrintError("simulate", error);
    return kExitUndetermined;
  }
  std::error_code ec;
  std::filesystem::create_directories(FLAGS_out, ec);
  if (ec) {
    PrintError("simulate", "cannot create " + FLAGS_out + ": " + ec.message());
    return kExitBadInput;
  }
  if (FLAGS_render && !RenderImages(truth, FLAGS_out, &dataset, &error)) {
    PrintError("simulate", error);
    return kExitBadInput;
  }
  const std::string path =
      (std::filesystem::path(FLAGS_out) / "dataset.yaml").string();
  if (!WriteDataset(dataset, path, &error)) {
    PrintError("simulate", error);
    return kExitBadInput;
  }
  std::string rig;
  if (options.cameras > 1) {
    char text[64];
    std::snprintf(text, sizeof(text), "a rig of %d cameras %.0f mm apart, ",
                  options.cameras, options.baseline * 1e3);
    rig = text;
  }
  std::printf("wrote %s: %s, %s%zu views (%d candidates tried), %s\n",
              path.c_str(), SetupName(dataset.setup), rig.c_str(),
              dataset.samples.size(), truth.attempts,
              FLAGS_render ? "with rendered images" : "with corners");
  return kExitOk;
}

}  // namespace

const Command& SimulateCommand() {
  static const Command command = {
      "simulate",
      "a synthetic dataset with ground truth: DIR/dataset.yaml (+ DIR/images/ "
      "with --render)",
      {"out", "setup", "views", "pixel_noise", "seed", "render", "robot",
       "joint_noise_deg", "dh_noise", "pose_noise_deg", "pose_noise_mm",
       "distortion", "outliers", "outlier_px", "bad_views", "board",
       "board_cols", "board_rows", "square_mm", "camera_width",
       "camera_height", "focal_px", "camera_model", "fov_deg", "cameras",
       "baseline_mm", "camera_shift_mm"},
      &RunSimulate};
  return command;
}

}  // namespace handeye
