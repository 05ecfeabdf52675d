// handeye detect --dataset=D --out=DIR: target corners from the images of
// D (in parallel on all cores) into DIR/dataset.yaml, with the intrinsics
// calibrated from the views when D has none; for a camera rig, every view's
// image with its camera's intrinsics, camera by camera.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "core/rig.h"
#include "io/formats/dataset_io.h"
#include "tools/calib/calibrate_rig.h"
#include "tools/calib/pipeline.h"
#include "tools/cli/commands.h"
#include "tools/cli/exit_codes.h"
#include "tools/cli/intrinsics_flag.h"
#include "tools/cli/stage.h"

DECLARE_string(out);
DECLARE_string(dataset);

namespace handeye {

namespace fs = std::filesystem;

// The image path of a sample, rewritten to be valid next to `out_file`:
// relative to its directory when both are on one tree, else absolute.
std::string RebaseImagePath(const std::string& dataset_path,
                            const std::string& image,
                            const std::filesystem::path& out_dir) {
  if (image.empty()) return image;
  std::error_code ec;
  const fs::path source =
      fs::absolute(ResolveDatasetPath(dataset_path, image), ec)
          .lexically_normal();
  if (ec) return image;
  const fs::path relative = source.lexically_relative(out_dir);
  if (relative.empty()) return source.string();
  return relative.generic_string();
}

namespace {

// Detection, the intrinsics (calibrated from the views when the camera has
// none) and the per-view PnP lines of one camera's dataset, printed as
// `lead` "target found in ..." and the other lines under `indent`. False
// with *error for an image that cannot be read or a dataset without target.
bool DetectOneCamera(const std::string& dataset_path, const std::string& lead,
                     const std::string& indent, Dataset* dataset,
                     std::string* error) {
  std::vector<ViewRecord> records;
  if (!DetectCorners(dataset_path, dataset, &records, true, error)) {
    return false;
  }
  int detected = 0, corners = 0, images = 0;
  for (size_t i = 0; i < records.size(); ++i) {
    const Sample& sample = dataset->samples[i];
    if (!sample.image.empty()) ++images;
    if (records[i].detected) {
      ++detected;
      corners += static_cast<int>(sample.corners.size());
    }
  }
  std::printf("%starget found in %d of %d images, %d corners\n", lead.c_str(),
              detected, images, corners);
  const char* in = indent.c_str();
  for (const ViewRecord& r : records) {
    if (!r.reason.empty()) {
      std::printf("%sno target in \"%s\": %s\n", in, r.id.c_str(),
                  r.reason.c_str());
    }
  }

  IntrinsicsCalibration intrinsics;
  std::string message;
  if (!CalibrateIntrinsicsIfMissing(dataset, records, &intrinsics,
                                    &message)) {
    std::printf("%sintrinsics not calibrated (written without them): %s\n",
                in, message.c_str());
  } else if (intrinsics.performed) {
    std::printf("%sintrinsics calibrated from the views: %.3f px RMS\n", in,
                intrinsics.rms_px);
    for (const IntrinsicUncertainty& p : intrinsics.parameters) {
      std::printf("%s  %-3s %14.6g  std %.3g\n", in, p.name.c_str(),
                  p.value, p.stddev);
    }
  }
  if (dataset->camera.has_value() && dataset->camera->HasIntrinsics()) {
    std::vector<ViewRecord> poses = records;
    ComputeViewPoses(*dataset, &poses);
    for (size_t i = 0; i < poses.size(); ++i) {
      if (dataset->samples[i].corners.empty()) continue;
      if (poses[i].pnp_rms_px > 0.0 || poses[i].used) {
        std::printf("%sview \"%s\": %zu corners, PnP RMS %.3f px\n", in,
                    poses[i].id.c_str(), dataset->samples[i].corners.size(),
                    poses[i].pnp_rms_px);
      } else {
        std::printf("%sview \"%s\": %zu corners, %s\n", in,
                    poses[i].id.c_str(), dataset->samples[i].corners.size(),
                    poses[i].reason.c_str());
      }
    }
  }
  return true;
}

// A camera rig: each camera's views detected as one camera's dataset (ids
// "<sample>/<camera>", that camera's intrinsics), the corners and the
// calibrated intrinsics written back into the rig's views and cameras.
bool DetectRig(const std::string& dataset_path, Dataset* rig,
               std::string* error) {
  if (!ValidateRig(*rig, error)) return false;
  std::printf("handeye detect: %s (a rig of %zu cameras)\n",
              dataset_path.c_str(), rig->cameras.size());
  std::vector<Dataset> views = RigViewDatasets(*rig);
  for (size_t k = 0; k < views.size(); ++k) {
    const std::string& id = rig->cameras[k].id;
    if (!DetectOneCamera(dataset_path, "  camera '" + id + "': ", "    ",
                         &views[k], error)) {
      return false;
    }
  }
  for (size_t k = 0; k < views.size(); ++k) {
    rig->cameras[k].model = *views[k].camera;
    size_t next = 0;
    for (Sample& sample : rig->samples) {
      for (CameraView& view : sample.views) {
        if (view.camera != rig->cameras[k].id) continue;
        view.corners = views[k].samples[next++].corners;
      }
    }
  }
  return true;
}

int RunDetect() {
  if (FLAGS_dataset.empty() || FLAGS_out.empty()) {
    PrintError("detect", "flags --dataset and --out are required");
    return kExitBadInput;
  }
  Dataset dataset;
  std::vector<std::string> warnings;
  std::string error;
  SetStage("reading the dataset");
  if (!ReadDataset(FLAGS_dataset, &dataset, &warnings, &error) ||
      !ApplyIntrinsicsFlag(&dataset, &error)) {
    PrintError("detect", error);
    return kExitBadInput;
  }
  PrintWarnings(warnings);
  SetStage("detecting the target in the images");
  if (IsRig(dataset)) {
    if (!DetectRig(FLAGS_dataset, &dataset, &error)) {
      PrintError("detect", error);
      return kExitBadInput;
    }
  } else {
    std::printf("handeye detect: %s\n", FLAGS_dataset.c_str());
    if (!DetectOneCamera(FLAGS_dataset, "  ", "  ", &dataset, &error)) {
      PrintError("detect", error);
      return kExitBadInput;
    }
  }

  SetStage("writing the dataset");
  std::error_code ec;
  fs::create_directories(FLAGS_out, ec);
  if (ec) {
    PrintError("detect", "cannot create " + FLAGS_out + ": " + ec.message());
    return kExitBadInput;
  }
  const fs::path out_dir = fs::absolute(FLAGS_out, ec).lexically_normal();
  for (Sample& sample : dataset.samples) {
    sample.image = RebaseImagePath(FLAGS_dataset, sample.image, out_dir);
    for (CameraView& view : sample.views) {
      view.image = RebaseImagePath(FLAGS_dataset, view.image, out_dir);
    }
  }
  const std::string path = (fs::path(FLAGS_out) / "dataset.yaml").string();
  if (!WriteDataset(dataset, path, &error)) {
    PrintError("detect", error);
    return kExitBadInput;
  }
  std::printf("wrote %s\n", path.c_str());
  return kExitOk;
}

}  // namespace

const Command& DetectCommand() {
  static const Command command = {
      "detect",
      "target corners from the images into DIR/dataset.yaml (and the "
      "intrinsics, when the dataset has none)",
      {"dataset", "out", "intrinsics"},
      &RunDetect};
  return command;
}

}  // namespace handeye
