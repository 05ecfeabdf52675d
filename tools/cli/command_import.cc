// handeye import --from=KIND --in=PATH --out=DIR: a public layout as
// DIR/dataset.yaml; --from=streams reads two time-stamped pose streams
// (--robot=R.csv --camera=C.csv) instead of --in.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "core/camera.h"
#include "core/limits.h"
#include "core/target.h"
#include "io/formats/camera_file.h"
#include "io/formats/dataset_io.h"
#include "io/import/import_streams.h"
#include "io/import/importers.h"
#include "io/vision/aruco.h"
#include "io/vision/image_file.h"
#include "tools/cli/commands.h"
#include "tools/cli/exit_codes.h"
#include "tools/cli/stage.h"

DECLARE_string(out);
DECLARE_string(setup);
DECLARE_string(robot);  // simulate's robot model; the robot stream here
// The target and camera size flags of simulate (and calibrate's built-in
// dataset), here the target and camera a layout without them lacks.
DECLARE_string(board);
DECLARE_int32(board_cols);
DECLARE_int32(board_rows);
DECLARE_double(square_mm);
DECLARE_int32(camera_width);
DECLARE_int32(camera_height);

DEFINE_string(from, "",
              "input layout: visp | industrial_calibration | tabb | csv | "
              "opencv_pairs | detections | folder | moveit | easy_handeye | "
              "streams");
DEFINE_string(in, "",
              "input folder (or file, for industrial_calibration, csv, "
              "opencv_pairs, detections)");
DEFINE_double(metres_per_unit, 0.0,
              "> 0: override the length unit of the input (tabb: 0.001, "
              "csv, streams, opencv_pairs: 1)");
DEFINE_int32(marker_id, -1,
             ">= 0: visp with an AprilTag: the tag's id (ViSP's files do not "
             "record it)");
DEFINE_string(camera, "",
              "streams: the camera pose stream CSV (t,x,y,z,qx,qy,qz,qw); "
              "opencv_pairs: the direction of the camera matrices, target2cam "
              "(default) | cam2target");
DEFINE_string(hand, "gripper2base",
              "opencv_pairs: the direction of the hand matrices, "
              "gripper2base | base2gripper");
DEFINE_string(camera_pose, "camera_from_target",
              "streams: the camera stream's poses, camera_from_target | "
              "target_from_camera");
DEFINE_string(robot_pose, "base_from_flange",
              "streams, folder, moveit, easy_handeye: the robot poses in the "
              "input, base_from_flange | flange_from_base (folder: decided "
              "from the poses unless given)");
DEFINE_string(poses, "",
              "folder: the pose file (one pose per line) or a folder of one "
              "pose file per image, relative to --in (default: found there)");
DEFINE_string(images, "",
              "folder: a glob of the images relative to --in, e.g. "
              "'cam0/*.bmp' (default: the images in --in or --in/images)");
DEFINE_string(quaternion_order, "",
              "folder, 7 numbers per pose: xyzw | wxyz (default: xyzw after "
              "the position, wxyz before it)");
DEFINE_string(rotation, "",
              "folder, 6 numbers per pose: rotvec | euler_xyz | euler_ZYX | "
              "... (SciPy's axis names; default: decided from the angles)");
DEFINE_string(angle_unit, "",
              "folder, 6 numbers per pose: rad | deg (default: deg when an "
              "angle exceeds 2 pi)");
DEFINE_double(time_offset_s, 0.0,
              "streams: when given, fixes the clock offset (a camera stamp t "
              "pairs with robot time t + offset) instead of estimating it");
DEFINE_double(max_time_offset_s, 1.0,
              "streams: the clock offset is searched in +-this, seconds");
DEFINE_double(max_gap_s, 0.1,
              "streams: a robot interval longer than this is a gap (no "
              "camera sample is paired inside it), seconds");
DEFINE_string(intrinsics, "",
              "fx,fy,cx,cy in pixels, or a camera file (Kalibr camchain.yaml, "
              "ROS camera_info YAML, OpenCV FileStorage calibration): the "
              "camera, replacing the layout's or dataset's (a csv has none); "
              "image size from the file, the images or --camera_width and "
              "--camera_height");
DEFINE_string(distortion_coeffs, "",
              "with --intrinsics: OpenCV distortion k1,k2,p1,p2[,k3[,k4,k5,"
              "k6]] (none: pinhole)");
DEFINE_int32(max_samples, 300,
             "streams: at most this many samples, spread over the robot "
             "poses");

namespace handeye {

namespace {

bool IsGiven(const char* flag) {
  return !gflags::GetCommandLineFlagInfoOrDie(flag).is_default;
}

int RunStreams(Setup setup, bool setup_given) {
  if (!IsGiven("robot") || FLAGS_camera.empty() || FLAGS_out.empty()) {
    PrintError("import", "--from=streams needs --robot=R.csv, --camera=C.csv "
                         "and --out=DIR");
    return kExitBadInput;
  }
  StreamImportOptions options;
  options.setup = setup;
  if (!ParseCameraPose(FLAGS_camera_pose, &options.camera_pose)) {
    PrintError("import", "flag --camera_pose: unknown '" + FLAGS_camera_pose +
                             "' (camera_from_target | target_from_camera)");
    return kExitBadInput;
  }
  if (!ParseRobotPose(FLAGS_robot_pose, &options.robot_pose)) {
    PrintError("import", "flag --robot_pose: unknown '" + FLAGS_robot_pose +
                             "' (base_from_flange | flange_from_base)");
    return kExitBadInput;
  }
  if (IsGiven("time_offset_s")) options.time_offset_s = FLAGS_time_offset_s;
  options.max_time_offset_s = FLAGS_max_time_offset_s;
  options.max_gap_s = FLAGS_max_gap_s;
  options.max_samples = FLAGS_max_samples;
  if (FLAGS_metres_per_unit > 0.0) {
    options.metres_per_unit = FLAGS_metres_per_unit;
  }
  std::string error;
  if (!options.IsValid(&error)) {
    PrintError("import", error);
    return kExitBadInput;
  }
  StreamImportSummary summary;
  std::vector<std::string> notes;
  SetStage("importing the streams");
  if (!ImportStreamsAndWrite(FLAGS_robot, FLAGS_camera, options, FLAGS_out,
                             &summary, &notes, &error)) {
    PrintError("import", error);
    return summary.undetermined ? kExitUndetermined : kExitBadInput;
  }
  for (const std::string& note : notes) {
    // The importer names the setup; whether it was given is known here.
    const bool setup_note = note.rfind("setup: ", 0) == 0;
    std::printf("note: %s%s\n", note.c_str(),
                !setup_note ? ""
                : setup_given ? " (given)"
                              : " (assumed; override with --setup)");
  }
  if (FLAGS_metres_per_unit > 0.0) {
    std::printf("note: units: stream translations scaled by %g m per unit "
                "(given)\n", FLAGS_metres_per_unit);
  } else {
    std::printf("note: units: stream translations in metres (assumed; "
                "override with --metres_per_unit)\n");
  }
  std::printf("time offset: %s\n", TimeOffsetText(summary.time_offset).c_str());
  std::printf("wrote %s/dataset.yaml\n", FLAGS_out.c_str());
  return kExitOk;
}

// Comma-separated finite numbers; false when a field is not one.
bool ParseNumbers(const std::string& text, std::vector<double>* values) {
  values->clear();
  size_t start = 0;
  while (true) {
    const size_t end = text.find(',', start);
    const std::string field = text.substr(
        start, end == std::string::npos ? std::string::npos : end - start);
    char* rest = nullptr;
    const double v = std::strtod(field.c_str(), &rest);
    if (field.empty() || rest == field.c_str() || *rest != '\0' ||
        !std::isfinite(v)) {
      return false;
    }
    values->push_back(v);
    if (end == std::string::npos) return true;
    start = end + 1;
  }
}

// --board, --board_cols, --board_rows, --square_mm: the target, when one of
// them is given (the others then keep their defaults, a 9 x 6 chessboard of
// 25 mm).
bool TargetFromFlags(std::optional<TargetSpec>* target, std::string* error) {
  if (!IsGiven("board") && !IsGiven("board_cols") && !IsGiven("board_rows") &&
      !IsGiven("square_mm")) {
    return true;
  }
  TargetSpec spec;
  if (!ParseTargetType(FLAGS_board, &spec.type) ||
      (spec.type != TargetType::kChessboard &&
       spec.type != TargetType::kCircles &&
       spec.type != TargetType::kAsymmetricCircles)) {
    *error = "flag --board: '" + FLAGS_board +
             "' cannot be given by flags (chessboard | circles | "
             "asymmetric_circles; other targets: write `target:` into the "
             "dataset)";
    return false;
  }
  if (FLAGS_board_cols < 2 || FLAGS_board_rows < 2 ||
      FLAGS_board_cols > kMaxTargetSide || FLAGS_board_rows > kMaxTargetSide) {
    *error = "flags --board_cols and --board_rows: must be in [2, " +
             std::to_string(kMaxTargetSide) + "]";
    return false;
  }
  if (!(std::isfinite(FLAGS_square_mm) && FLAGS_square_mm > 0.0)) {
    *error = "flag --square_mm: must be > 0";
    return false;
  }
  spec.cols = FLAGS_board_cols;
  spec.rows = FLAGS_board_rows;
  spec.square = FLAGS_square_mm * 1e-3;
  *target = spec;
  return true;
}

// The image size of --camera_width and --camera_height, both or neither.
bool CameraSizeFromFlags(CameraModel* model, std::string* error) {
  if (FLAGS_camera_width <= 0 || FLAGS_camera_height <= 0) {
    *error = "flags --camera_width and --camera_height: both must be > 0";
    return false;
  }
  model->width = FLAGS_camera_width;
  model->height = FLAGS_camera_height;
  return true;
}

// --intrinsics, --distortion_coeffs, --camera_width, --camera_height: the
// camera. Without a size the importer's (from the images) is kept; a size
// without --intrinsics replaces only the importer's image size.
bool CameraFromFlags(std::optional<CameraModel>* camera, std::string* error) {
  const bool size_given = IsGiven("camera_width") || IsGiven("camera_height");
  if (FLAGS_intrinsics.empty()) {
    if (!FLAGS_distortion_coeffs.empty()) {
      *error = "flag --distortion_coeffs goes with --intrinsics";
      return false;
    }
    if (size_given) {
      CameraModel size_only;
      if (!CameraSizeFromFlags(&size_only, error)) return false;
      *camera = size_only;
    }
    return true;
  }
  std::vector<double> k;
  if (!ParseNumbers(FLAGS_intrinsics, &k)) {
    // Not numbers: a camera file (io/formats/camera_file.h).
    if (!FLAGS_distortion_coeffs.empty()) {
      *error = "flag --distortion_coeffs goes with --intrinsics=fx,fy,cx,cy, "
               "not with a camera file";
      return false;
    }
    CameraFile file;
    if (!ReadCameraFile(FLAGS_intrinsics, &file, error)) return false;
    if (file.cameras.size() != 1) {
      *error = FLAGS_intrinsics + ": import takes a file of one camera; this " +
               file.kind + " has " + std::to_string(file.cameras.size());
      return false;
    }
    CameraModel model = file.cameras[0].model;
    if (size_given && !CameraSizeFromFlags(&model, error)) return false;
    *camera = model;
    return true;
  }
  if (k.size() != 4 || k[0] <= 0.0 || k[1] <= 0.0) {
    *error = "flag --intrinsics: expected fx,fy,cx,cy in pixels (fx, fy > 0), "
             "got '" + FLAGS_intrinsics + "'";
    return false;
  }
  CameraModel model;
  model.fx = k[0];
  model.fy = k[1];
  model.cx = k[2];
  model.cy = k[3];
  if (!FLAGS_distortion_coeffs.empty()) {
    if (!ParseNumbers(FLAGS_distortion_coeffs, &model.distortion) ||
        (model.distortion.size() != 4 && model.distortion.size() != 5 &&
         model.distortion.size() != 8)) {
      *error = "flag --distortion_coeffs: expected 4, 5 or 8 numbers "
               "(k1,k2,p1,p2[,k3[,k4,k5,k6]]), got '" +
               FLAGS_distortion_coeffs + "'";
      return false;
    }
    model.model = CameraModelType::kOpenCv;
  }
  if (size_given && !CameraSizeFromFlags(&model, error)) return false;
  *camera = model;
  return true;
}

int RunImport() {
  Setup setup = Setup::kEyeInHand;
  const bool setup_given = IsGiven("setup");
  if (setup_given && !ParseSetup(FLAGS_setup, &setup)) {
    PrintError("import", "flag --setup: unknown setup '" + FLAGS_setup +
                             "' (eye_in_hand | eye_to_hand)");
    return kExitBadInput;
  }
  ImportOptions options;
  std::string error;
  if (!TargetFromFlags(&options.target, &error) ||
      !CameraFromFlags(&options.camera, &error)) {
    PrintError("import", error);
    return kExitBadInput;
  }
  if (FLAGS_from == "streams") {
    if (options.target || options.camera) {
      PrintError("import", "flags --board* / --square_mm and --intrinsics do "
                           "not apply to --from=streams (poses, no images)");
      return kExitBadInput;
    }
    return RunStreams(setup, setup_given);
  }
  if (FLAGS_from.empty() || FLAGS_in.empty() || FLAGS_out.empty()) {
    PrintError("import", "flags --from, --in and --out are required");
    return kExitBadInput;
  }
  if (setup_given) options.setup = setup;
  if (FLAGS_metres_per_unit > 0.0) options.metres_per_unit = FLAGS_metres_per_unit;
  if (FLAGS_marker_id >= 0) options.marker_id = FLAGS_marker_id;
  if (FLAGS_from != "folder" &&
      (IsGiven("poses") || IsGiven("images") || IsGiven("quaternion_order") ||
       IsGiven("rotation") || IsGiven("angle_unit"))) {
    PrintError("import", "flags --poses, --images, --quaternion_order, "
                         "--rotation and --angle_unit go with --from=folder");
    return kExitBadInput;
  }
  options.poses = FLAGS_poses;
  options.images = FLAGS_images;
  options.quaternion_order = FLAGS_quaternion_order;
  options.rotation = FLAGS_rotation;
  options.angle_unit = FLAGS_angle_unit;
  if (IsGiven("robot_pose")) {
    if (FLAGS_from != "folder" && FLAGS_from != "moveit" &&
        FLAGS_from != "easy_handeye") {
      PrintError("import", "flag --robot_pose goes with --from=streams, "
                           "folder, moveit or easy_handeye");
      return kExitBadInput;
    }
    options.robot_pose = FLAGS_robot_pose;
  }
  // ViSP's AprilTag folders do not record the tag's id: the importer asks
  // the images.
  options.marker_ids_in_image = [](const std::string& image,
                                   const std::string& dictionary,
                                   std::vector<int>* ids, std::string* why) {
    cv::Mat gray;
    return ReadImageFile(image, ImageChannels::kGray, &gray, why) &&
           MarkerIdsInImage(gray, dictionary, ids, why);
  };
  if (FLAGS_from == "opencv_pairs") {
    options.opencv_hand = FLAGS_hand;
    if (!FLAGS_camera.empty()) options.opencv_camera = FLAGS_camera;
  }
  if (!options.IsValid(&error)) {
    PrintError("import", error);
    return kExitBadInput;
  }
  bool known = false;
  for (const std::string& kind : ImportKinds()) known |= kind == FLAGS_from;
  if (!known) {
    std::string kinds;
    for (const std::string& kind : ImportKinds()) {
      kinds += (kinds.empty() ? "" : " | ") + kind;
    }
    PrintError("import", "flag --from: unknown layout '" + FLAGS_from + "' (" +
                             kinds + " | streams)");
    return kExitBadInput;
  }
  std::vector<std::string> notes;
  SetStage("importing");
  if (!ImportAndWrite(FLAGS_from, FLAGS_in, options, FLAGS_out, &notes,
                      &error)) {
    PrintError("import", error);
    return kExitBadInput;
  }
  for (const std::string& note : notes) std::printf("note: %s\n", note.c_str());
  std::printf("wrote %s/dataset.yaml\n", FLAGS_out.c_str());
  return kExitOk;
}

}  // namespace

const Command& ImportCommand() {
  static const Command command = {
      "import",
      "convert a public layout (visp, industrial_calibration, tabb, csv, "
      "opencv_pairs, detections, folder, moveit, easy_handeye) or two "
      "time-stamped pose streams "
      "(--from=streams --robot=R.csv --camera=C.csv) to DIR/dataset.yaml",
      {"from", "in", "out", "setup", "metres_per_unit", "marker_id", "robot",
       "camera", "hand", "camera_pose", "robot_pose", "time_offset_s",
       "max_time_offset_s", "max_gap_s", "max_samples", "board", "board_cols",
       "board_rows", "square_mm", "intrinsics", "distortion_coeffs",
       "camera_width", "camera_height", "poses", "images",
       "quaternion_order", "rotation", "angle_unit"},
      &RunImport};
  return command;
}

}  // namespace handeye
