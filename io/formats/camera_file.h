// The camera calibration files people already have, for `--intrinsics=FILE`
// (formats.md, "Camera models"):
//   * a Kalibr camchain.yaml (cam0 .. camN: camera_model pinhole | omni | ds
//     | eucm, distortion_model radtan | equidistant | none, intrinsics,
//     distortion_coeffs, resolution, T_cn_cnm1 from cam1 on);
//   * a ROS camera_info YAML (image_width, image_height, camera_matrix,
//     distortion_model plumb_bob | rational_polynomial | equidistant,
//     distortion_coefficients);
//   * an OpenCV FileStorage calibration (%YAML:1.0, camera_matrix and
//     distortion_coefficients as !!opencv-matrix; image_width and
//     image_height when present).
// Kalibr's models map to ours as pinhole-radtan -> opencv, pinhole-equi ->
// kannala_brandt, pinhole-none -> pinhole, omni-radtan / omni-none -> mei,
// ds-none -> double_sphere, eucm-none -> eucm.
#ifndef HANDEYE_IO_FORMATS_CAMERA_FILE_H_
#define HANDEYE_IO_FORMATS_CAMERA_FILE_H_

#include <optional>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/dataset.h"
#include "core/rigid3.h"

namespace handeye {

struct CameraFileCamera {
  std::string id;  // Kalibr: cam0, cam1, ...; otherwise "camera"
  CameraModel model;  // width and height 0 when the file gives no size
  // Kalibr's T_cn_cnm1 (this camera from the previous one), cam1 on.
  std::optional<Rigid3d> this_from_previous;
};

struct CameraFile {
  std::string kind;  // "Kalibr camchain" | "ROS camera_info" | "OpenCV FileStorage"
  std::vector<CameraFileCamera> cameras;
};

// Reads and checks `path`. Fails (false, *error = "<path>: <key>: what is
// wrong", one line) for a file that is none of the three, a model Kalibr or
// ROS names that handeye has not, a matrix of the wrong shape, or a
// non-positive focal length.
bool ReadCameraFile(const std::string& path, CameraFile* file,
                    std::string* error);

// Puts the file's cameras into `dataset`: its `camera` (a file of one
// camera) or, in order, each entry of its `cameras` (a rig with as many
// cameras as the file; ids kept). A camera's image size is the file's when
// it gives one, else the dataset's. Fails (false, *error) when the counts
// differ or the file's size disagrees with the dataset's images.
bool ApplyCameraFile(const CameraFile& file, const std::string& path,
                     Dataset* dataset, std::string* error);

}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_CAMERA_FILE_H_
