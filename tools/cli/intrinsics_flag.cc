#include "tools/cli/intrinsics_flag.h"

#include <cstdio>

#include <gflags/gflags.h>

#include "io/formats/camera_file.h"

DECLARE_string(intrinsics);

namespace handeye {

bool ApplyIntrinsicsFlag(Dataset* dataset, std::string* error) {
  if (FLAGS_intrinsics.empty()) return true;
  CameraFile file;
  if (!ReadCameraFile(FLAGS_intrinsics, &file, error)) {
    *error = "flag --intrinsics: " + *error;
    return false;
  }
  if (!ApplyCameraFile(file, FLAGS_intrinsics, dataset, error)) {
    *error = "flag --intrinsics: " + *error;
    return false;
  }
  std::printf("  intrinsics: %s (%s, %zu camera%s)\n",
              FLAGS_intrinsics.c_str(), file.kind.c_str(),
              file.cameras.size(), file.cameras.size() == 1 ? "" : "s");
  return true;
}

}  // namespace handeye
