// handeye diagnose --dataset=D --out=DIR [--write_fixed=DIR2]: the closed
// form under every interpretation of D's conventions (tools/calib/
// diagnose.h), ranked; DIR/diagnose.yaml, the table and one sentence with
// the fix; with --write_fixed, D with the best interpretation applied.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "core/rotation.h"
#include "io/formats/atomic_file.h"
#include "io/formats/dataset_angle_unit.h"
#include "io/formats/dataset_io.h"
#include "tools/calib/diagnose.h"
#include "tools/cli/commands.h"
#include "tools/cli/exit_codes.h"

DECLARE_string(out);
DECLARE_string(dataset);

DEFINE_string(write_fixed, "",
              "diagnose: a directory for DIR/dataset.yaml, the dataset with "
              "the best interpretation applied");

namespace handeye {
namespace {

namespace fs = std::filesystem;

const char* Scale(double s) {
  return s == 1000.0 ? "x1000" : s == 0.001 ? "x0.001" : "x1";
}

void PrintRow(int rank, const InterpretationFit& f, bool as_given) {
  const Interpretation& in = f.interpretation;
  std::printf("  %4d %-8s %-8s %-11s %-7s %-7s %-10s", rank,
              in.robot_inverted ? "inverted" : "as_given",
              in.camera_inverted ? "inverted" : "as_given",
              SetupName(in.setup), Scale(in.robot_length_scale),
              Scale(in.camera_length_scale),
              in.angles_other_unit ? "deg_as_rad" : "as_given");
  if (f.solved) {
    std::printf(" %9.3f %10.3f %-3s", f.rotation_rms * kRadToDeg,
                f.translation_rms * 1e3, f.consistent ? "yes" : "no");
  } else {
    std::printf(" %9s %10s %-3s", "-", "-", "no");
  }
  std::printf(" %3zu%s%s\n", f.equivalent.size(),
              as_given ? "  <- as given" : "",
              f.implausible.empty() ? "" : ("  (" + f.implausible + ")").c_str());
}

void PrintTable(const Diagnosis& d) {
  std::printf("\n  %4s %-8s %-8s %-11s %-7s %-7s %-10s %9s %10s %-3s %3s\n",
              "rank", "robot", "camera", "setup", "robot", "camera", "angles",
              "rot deg", "trans mm", "ok", "eq");
  const int shown = std::min<int>(8, static_cast<int>(d.ranked.size()));
  for (int i = 0; i < shown; ++i) {
    PrintRow(i + 1, d.ranked[i], i == d.as_given_index);
  }
  if (d.as_given_index >= shown) {
    std::printf("  ...\n");
    PrintRow(d.as_given_index + 1, d.ranked[d.as_given_index], true);
  }
  std::printf("  (%zu interpretations; eq: how many others fit equally)\n",
              d.ranked.size());
}

// D with the best interpretation applied, in DIR2/dataset.yaml with a
// header saying so; image paths rewritten to stay valid from there.
int WriteFixed(const DatasetDiagnosis& diagnosis, const Dataset& as_read) {
  const Interpretation& best = diagnosis.file.diagnosis.Best().interpretation;
  Dataset source = as_read;
  std::string error;
  if (best.angles_other_unit) {
    OtherAngleUnitReading other;
    if (!ReadDatasetWithOtherAngleUnit(FLAGS_dataset, &other, &error) ||
        !other.read) {
      PrintError("diagnose", "--write_fixed: " +
                                 (error.empty() ? other.note : error));
      return kExitFailure;
    }
    source = other.dataset;
  }
  Dataset fixed = ApplyInterpretationToDataset(source, best);
  std::error_code ec;
  fs::create_directories(FLAGS_write_fixed, ec);
  const fs::path out_dir =
      fs::absolute(FLAGS_write_fixed, ec).lexically_normal();
  if (ec) {
    PrintError("diagnose", "cannot create " + FLAGS_write_fixed + ": " +
                               ec.message());
    return kExitFailure;
  }
  for (Sample& sample : fixed.samples) {
    sample.image = RebaseImagePath(FLAGS_dataset, sample.image, out_dir);
    for (CameraView& view : sample.views) {
      view.image = RebaseImagePath(FLAGS_dataset, view.image, out_dir);
    }
  }
  const std::string header =
      "# written by handeye diagnose from " + FLAGS_dataset +
      "\n# with its best interpretation applied: " +
      InterpretationFlow(best) + "\n# fix: " + diagnosis.file.fix + "\n";
  const std::string path = (fs::path(FLAGS_write_fixed) / "dataset.yaml").string();
  if (!WriteFileAtomically(path, header + DatasetToYaml(fixed), &error)) {
    PrintError("diagnose", error);
    return kExitFailure;
  }
  std::printf("  wrote %s (the best interpretation applied)\n", path.c_str());
  return kExitOk;
}

int RunDiagnose() {
  if (FLAGS_dataset.empty() || FLAGS_out.empty()) {
    PrintError("diagnose", "flags --dataset and --out are required");
    return kExitBadInput;
  }
  Dataset dataset;
  std::vector<std::string> warnings;
  std::string error;
  if (!ReadDataset(FLAGS_dataset, &dataset, &warnings, &error)) {
    PrintError("diagnose", error);
    return kExitBadInput;
  }
  for (const std::string& w : warnings) {
    std::fprintf(stderr, "warning: %s\n", w.c_str());
  }
  DiagnoseOptions options;
  options.dataset_path = FLAGS_dataset;
  options.show_progress = true;
  DatasetDiagnosis diagnosis;
  bool undetermined = false;
  if (!DiagnoseDataset(options, dataset, &diagnosis, &error, &undetermined)) {
    PrintError("diagnose", error);
    return undetermined ? kExitUndetermined : kExitBadInput;
  }
  const DiagnoseFile& file = diagnosis.file;
  std::printf("handeye diagnose: %s\n  %s as declared, %d views%s%s\n",
              FLAGS_dataset.c_str(), SetupName(dataset.setup), file.views,
              diagnosis.images ? ", camera poses from PnP" : "",
              file.camera.empty() ? "" : (", camera " + file.camera).c_str());
  for (const std::string& n : file.notes) std::printf("  note: %s\n", n.c_str());
  PrintTable(file.diagnosis);
  std::error_code ec;
  fs::create_directories(FLAGS_out, ec);
  if (ec) {
    PrintError("diagnose", "cannot create " + FLAGS_out + ": " + ec.message());
    return kExitFailure;
  }
  const std::string path = (fs::path(FLAGS_out) / "diagnose.yaml").string();
  if (!WriteDiagnose(file, path, &error)) {
    PrintError("diagnose", error);
    return kExitFailure;
  }
  std::printf("\n  fix: %s\n  wrote %s\n", file.fix.c_str(), path.c_str());
  if (!FLAGS_write_fixed.empty()) return WriteFixed(diagnosis, dataset);
  return kExitOk;
}

}  // namespace

const Command& DiagnoseCommand() {
  static const Command command = {
      "diagnose",
      "which convention mistake (inverted poses, the other setup, mm for m, "
      "degrees for radians) the data fit best: --dataset=D --out=DIR "
      "(DIR/diagnose.yaml) [--write_fixed=DIR2]",
      {"dataset", "out", "write_fixed"},
      &RunDiagnose};
  return command;
}

}  // namespace handeye
