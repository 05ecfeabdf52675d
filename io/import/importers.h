// Importers of public hand-eye data layouts into the in-memory Dataset
// (core/dataset.h), behind `handeye import --from=KIND --in=PATH --out=DIR`.
//
// Every importer converts its input to the project's conventions:
// base_from_flange robot poses, camera_from_target measured target poses, SI
// units (metres, radians), io/formats/FORMATS.md's target types. Image paths are stored
// as absolute paths (the writer makes them relative to the output
// dataset.yaml) and every image named by the input must exist.
//
// `notes` receives one line per convention the importer applied: which
// direction its input poses have and what it converted, the units it assumed,
// and whatever it read but could not map into a Dataset (initial guesses,
// extra cameras, ...). On failure `error` is one line naming the file (and the
// line, where there is one) and what is wrong; the dataset is then left in an
// unspecified state.
//
// Kinds:
//  * "visp": ViSP's hand-eye apps (apps/calibration/hand-eye). A folder with
//    [prefix]pose_rPe_N.yaml (or the older pose_fPe_N.yaml) robot poses,
//    vpPoseVector [tx ty tz tux tuy tuz] in metres and theta-u radians, of
//    rMe = base_from_flange (taken as is); [prefix]image-N.<ext> images; an
//    optional [prefix]pose_cPo_N.yaml camera_from_target; a ViSP camera .xml
//    (vpXmlParserCamera); a target description (chessboard-data.txt style
//    "9 x 6 / square size: 0.0236 m", an AprilTag "36h11 ... size: 0.048 m"
//    that becomes a `marker` target of DICT_APRILTAG_36h11, or
//    visp-calibrate-camera's .cfg).
//  * "industrial_calibration": ROS-Industrial industrial_calibration /
//    robot_cal_tools: cal_data.yaml (or the folder holding it) with `data:`
//    [{image, pose}], pose files {x, y, z, qx, qy, qz, qw} of base_from_flange
//    (the robot's tool0 in its base; taken as is), `intrinsics`,
//    `static_camera` and `target_finder` (ChArUco or modified circle grid).
//    Separate camera_intr.yaml / target_finder.yaml / target.yaml are accepted
//    too.
//  * "tabb": Amy Tabb's RWHE-Calib layout: robot_cali.txt (a count, then
//    4x4 row-major matrices as four rows of four, or one pose of 16 numbers
//    per line) of flange_from_base in millimetres (inverted here),
//    calibration_object.txt (chess_mm_height, chess_mm_width, chess_height,
//    chess_width: inner corners, mm) and images/camera0/*.
//  * "csv": `id,x,y,z,qx,qy,qz,qw` lines (header optional, '#' comments) of
//    base_from_flange in metres (quaternion Hamilton, w last); images
//    images/<id>.<ext> next to the file when that folder exists. A folder
//    with several CSVs is refused, listing them (two time-stamped streams
//    are --from=streams, import_streams.h).
//  * "opencv_pairs": pose pairs in OpenCV FileStorage YAML (T1_i / T2_i 4x4
//    matrices, e.g. handeye_calib_camodocal's TransformPairsInput.yml), read
//    through yaml-cpp; directions ImportOptions::opencv_hand / opencv_camera
//    (import_opencv_pairs.cc).
//  * "detections": one YAML/JSON file of object points, per-view image
//    points and hand poses, intrinsics and distortion -> a `points` target
//    with corners (import_detections.cc; keys in README.md).
#ifndef HANDEYE_IO_IMPORT_IMPORTERS_H_
#define HANDEYE_IO_IMPORT_IMPORTERS_H_

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/dataset.h"

namespace handeye {

struct ImportOptions {
  // Overrides the setup the importer infers (ViSP: from the folder name or
  // the target; industrial_calibration: static_camera; tabb, csv: eye_in_hand).
  std::optional<Setup> setup;
  // Overrides the length unit of the input poses and target sizes, metres per
  // input unit (tabb: 0.001; csv: 1). Not used by visp and
  // industrial_calibration, whose formats fix metres.
  std::optional<double> metres_per_unit;
  // visp, AprilTag target: the tag's id in its dictionary. ViSP's files do
  // not record it (its apps use the first tag they detect); without it the
  // importer takes an "id: N" line of the tag description, else 0.
  std::optional<int> marker_id;
  // Replace whatever the importer found (or did not find: a CSV has neither),
  // SI units (`handeye import --board* --square_mm`, `--intrinsics`). A
  // camera with width or height 0 keeps the image size the importer read
  // from the images.
  std::optional<TargetSpec> target;
  std::optional<CameraModel> camera;
  // opencv_pairs: the direction of the hand matrices, OpenCV's names:
  // "gripper2base" (= base_from_flange) or "base2gripper"; of the camera
  // matrices: "target2cam" (= camera_from_target) or "cam2target".
  std::string opencv_hand = "gripper2base";
  std::string opencv_camera = "target2cam";
  // folder: the pose file, or a folder of one pose file per image, and a
  // glob of the images, both relative to the input folder ("" = found in
  // the folder, import_folder.cc).
  std::string poses;
  std::string images;
  // folder (robot_pose also moveit and easy_handeye): the conventions the
  // numbers cannot state; "" = decided from the data. robot_pose:
  // base_from_flange | flange_from_base; quaternion_order: xyzw | wxyz;
  // rotation: rotvec | euler_<axes> (SciPy's names: lower case about the
  // fixed axes, upper case about the moving ones); angle_unit: rad | deg.
  std::string robot_pose;
  std::string quaternion_order;
  std::string rotation;
  std::string angle_unit;
  // visp, AprilTag target without an id in its files nor marker_id: the
  // ids of `dictionary` seen in an image, for the importer to take the one
  // tag the images show (the command sets it to io/vision's detector;
  // unset, id 0 is assumed). False with `error` when the image cannot be
  // read.
  std::function<bool(const std::string& image, const std::string& dictionary,
                     std::vector<int>* ids, std::string* error)>
      marker_ids_in_image;

  bool IsValid(std::string* error) const;
};

// The kinds ImportDataset accepts, in the order of the list above.
std::vector<std::string> ImportKinds();

// Imports `in_path` (a folder, or for industrial_calibration and csv also the
// file itself) of the given kind. Returns false with `error` set for an
// unknown kind, a missing or malformed file, a pose that is not a rotation
// (see io/formats/FORMATS.md's tolerances), an image that does not exist, or input with
// no samples.
bool ImportDataset(const std::string& kind,
                   const std::string& in_path,
                   Dataset* dataset,
                   std::vector<std::string>* notes,
                   std::string* error);
bool ImportDataset(const std::string& kind,
                   const std::string& in_path,
                   const ImportOptions& options,
                   Dataset* dataset,
                   std::vector<std::string>* notes,
                   std::string* error);

// Imports as above and writes `out_dir`/dataset.yaml (io/formats/dataset_io.h,
// atomically; `out_dir` is created if needed), with image paths made relative
// to `out_dir`. The converted dataset is validated by reading its text back
// before anything is written; the reader's warnings are appended to `notes`.
// Returns false, writing nothing, when the import fails, the result does not
// validate (e.g. images but no target: give ImportOptions::target), or the
// file cannot be written.
bool ImportAndWrite(const std::string& kind,
                    const std::string& in_path,
                    const std::string& out_dir,
                    std::vector<std::string>* notes,
                    std::string* error);
bool ImportAndWrite(const std::string& kind,
                    const std::string& in_path,
                    const ImportOptions& options,
                    const std::string& out_dir,
                    std::vector<std::string>* notes,
                    std::string* error);

// The second half of ImportAndWrite, for importers with their own inputs
// (import_streams.h): validates `dataset` and writes `out_dir`/dataset.yaml.
// A validation error names `in_path` (the converted input), never the
// output file, which is not written.
bool WriteImportedDataset(const Dataset& dataset,
                          const std::string& kind,
                          const std::string& in_path,
                          const std::string& out_dir,
                          std::vector<std::string>* notes,
                          std::string* error);

// The individual importers (same contract as ImportDataset; they do not
// apply ImportOptions::target / camera, ImportDataset does).
bool ImportVisp(const std::string& in_path,
                const ImportOptions& options,
                Dataset* dataset,
                std::vector<std::string>* notes,
                std::string* error);
bool ImportIndustrialCalibration(const std::string& in_path,
                                 const ImportOptions& options,
                                 Dataset* dataset,
                                 std::vector<std::string>* notes,
                                 std::string* error);
bool ImportTabb(const std::string& in_path,
                const ImportOptions& options,
                Dataset* dataset,
                std::vector<std::string>* notes,
                std::string* error);
bool ImportCsv(const std::string& in_path,
               const ImportOptions& options,
               Dataset* dataset,
               std::vector<std::string>* notes,
               std::string* error);
bool ImportOpenCvPairs(const std::string& in_path,
                       const ImportOptions& options,
                       Dataset* dataset,
                       std::vector<std::string>* notes,
                       std::string* error);
bool ImportDetections(const std::string& in_path,
                      const ImportOptions& options,
                      Dataset* dataset,
                      std::vector<std::string>* notes,
                      std::string* error);
bool ImportFolder(const std::string& in_path, const ImportOptions& options,
                  Dataset* dataset, std::vector<std::string>* notes,
                  std::string* error);
bool ImportMoveit(const std::string& in_path, const ImportOptions& options,
                  Dataset* dataset, std::vector<std::string>* notes,
                  std::string* error);
bool ImportEasyHandeye(const std::string& in_path,
                       const ImportOptions& options, Dataset* dataset,
                       std::vector<std::string>* notes, std::string* error);

}  // namespace handeye

#endif  // HANDEYE_IO_IMPORT_IMPORTERS_H_
