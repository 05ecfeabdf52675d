// `--intrinsics=FILE` on calibrate and detect: a camera file
// (io/formats/camera_file.h) replacing the dataset's camera or cameras.
#ifndef HANDEYE_TOOLS_CLI_INTRINSICS_FLAG_H_
#define HANDEYE_TOOLS_CLI_INTRINSICS_FLAG_H_

#include <string>

#include "core/dataset.h"

namespace handeye {

// Nothing when --intrinsics is not given. Otherwise reads the file and
// puts its cameras into *dataset (ApplyCameraFile), printing one line
// naming what was read; false with *error for an unusable file.
bool ApplyIntrinsicsFlag(Dataset* dataset, std::string* error);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CLI_INTRINSICS_FLAG_H_
