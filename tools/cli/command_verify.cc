// handeye verify --result=R --dataset=D --out=DIR: D's views tested against
// R's answer, covariance and noise model (tools/calib/verify.h);
// DIR/verify.yaml and DIR/verify.html; exit 0 consistent, 4 moved.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "io/formats/dataset_io.h"
#include "io/formats/result_io.h"
#include "io/formats/verify_io.h"
#include "io/report/verify_html.h"
#include "tools/calib/verify.h"
#include "tools/cli/commands.h"
#include "tools/cli/exit_codes.h"
#include "tools/cli/point_flags.h"
#include "tools/cli/stage.h"

DECLARE_string(out);
DECLARE_string(dataset);
DECLARE_string(result);

DEFINE_double(threshold, handeye::kVerifyDefaultThreshold,
              "verify: the verdict is 'moved' (exit 4) when the p-value of "
              "the displacement test is below this");

namespace handeye {
namespace {

int ExitCodeOf(CalibrateStatus status) {
  switch (status) {
    case CalibrateStatus::kOk: return kExitOk;
    case CalibrateStatus::kBadInput: return kExitBadInput;
    case CalibrateStatus::kUndetermined: return kExitUndetermined;
    case CalibrateStatus::kFailed: break;
  }
  return kExitFailure;
}

int RunVerify() {
  for (const auto& [flag, value] :
       {std::make_pair("--result", &FLAGS_result),
        std::make_pair("--dataset", &FLAGS_dataset),
        std::make_pair("--out", &FLAGS_out)}) {
    if (value->empty()) {
      PrintError("verify", std::string("flag ") + flag + " is required");
      return kExitBadInput;
    }
  }
  VerifyOptions options;
  options.result_path = FLAGS_result;
  options.dataset_path = FLAGS_dataset;
  options.threshold = FLAGS_threshold;
  options.show_detection_progress = true;
  std::string error;
  if (!options.IsValid(&error)) {
    PrintError("verify", "flag --threshold: " + error);
    return kExitBadInput;
  }
  if (!WorkingPointSpecsFromFlags(&options.points, &error)) {
    PrintError("verify", error);
    return kExitBadInput;
  }
  SetStage("reading the result and the dataset");
  CalibrationResult result;
  std::vector<std::string> warnings;
  if (!ReadResult(FLAGS_result, &result, &warnings, &error)) {
    PrintError("verify", error);
    return kExitBadInput;
  }
  Dataset dataset;
  if (!ReadDataset(FLAGS_dataset, &dataset, &warnings, &error)) {
    PrintError("verify", error);
    return kExitBadInput;
  }
  PrintWarnings(warnings);
  SetStage("testing the views against the stored result");
  VerifyOutput out;
  if (!Verify(options, result, dataset, &out, &error)) {
    PrintError("verify", error);
    return ExitCodeOf(out.status);
  }
  for (const std::string& line : out.lines) std::printf("%s\n", line.c_str());
  SetStage("writing verify.yaml and verify.html");
  std::error_code ec;
  std::filesystem::create_directories(FLAGS_out, ec);
  const std::string yaml = (std::filesystem::path(FLAGS_out) / "verify.yaml").string();
  const std::string html = (std::filesystem::path(FLAGS_out) / "verify.html").string();
  if (!WriteVerify(out.file, yaml, &error) ||
      !WriteVerifyHtml(out.file, html, &error)) {
    PrintError("verify", error);
    return kExitBadInput;
  }
  std::printf("\n  wrote %s\n  wrote %s\n", yaml.c_str(), html.c_str());
  return out.file.moved ? kExitMoved : kExitOk;
}

}  // namespace

const Command& VerifyCommand() {
  static const Command command = {
      "verify",
      "has the camera moved? new views tested against a stored result.yaml "
      "(its answer, covariance and noise model): DIR/verify.yaml and "
      "DIR/verify.html; exit 0 consistent, 4 moved",
      {"result", "dataset", "out", "threshold", "point_mm", "points"},
      &RunVerify};
  return command;
}

}  // namespace handeye
