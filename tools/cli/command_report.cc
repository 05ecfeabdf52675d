// handeye report --result=R --out=F: the QA report (one self-contained HTML
// page, io/report/report_html.h) of an existing result.yaml. A result without a
// `report:` section (written by hand, or by an older version) still gives a
// page of what it has.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "io/formats/result_io.h"
#include "io/report/report_html.h"
#include "tools/cli/commands.h"
#include "tools/cli/exit_codes.h"
#include "tools/cli/stage.h"

DECLARE_string(out);

DEFINE_string(result, "", "path of a result.yaml written by handeye calibrate");

namespace handeye {
namespace {

int RunReport() {
  if (FLAGS_result.empty()) {
    PrintError("report", "flag --result is required (the result.yaml)");
    return kExitBadInput;
  }
  CalibrationResult result;
  std::vector<std::string> warnings;
  std::string error;
  SetStage("reading the result");
  if (!ReadResult(FLAGS_result, &result, &warnings, &error)) {
    PrintError("report", error);
    return kExitBadInput;
  }
  for (const std::string& w : warnings) {
    std::fprintf(stderr, "warning: %s\n", w.c_str());
  }
  const std::string out =
      !FLAGS_out.empty()
          ? FLAGS_out
          : (std::filesystem::path(FLAGS_result).parent_path() / "report.html")
                .string();
  SetStage("writing the report");
  if (!WriteReportHtml(result, out, &error)) {
    PrintError("report", error);
    return kExitBadInput;
  }
  std::printf("handeye report: %s%s\n  wrote %s\n", FLAGS_result.c_str(),
              result.report.has_value()
                  ? ""
                  : " (no 'report' section: the page shows the result's "
                    "core keys only)",
              out.c_str());
  return kExitOk;
}

}  // namespace

const Command& ReportCommand() {
  static const Command command = {
      "report",
      "the QA report of a result.yaml as one self-contained HTML page: "
      "--result=R --out=F (default: report.html next to R)",
      {"result", "out"},
      &RunReport};
  return command;
}

}  // namespace handeye
