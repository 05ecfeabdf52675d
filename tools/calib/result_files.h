// result.yaml and report.html of `handeye calibrate` written as one unit:
// both are complete, or neither was changed.
#ifndef HANDEYE_TOOLS_CALIB_RESULT_FILES_H_
#define HANDEYE_TOOLS_CALIB_RESULT_FILES_H_

#include <string>

#include "io/formats/result_io.h"

namespace handeye {

// Writes DIR/result.yaml (io/formats/result_io.h) and DIR/report.html
// (io/report/report_html.h) of `result`, creating DIR when missing. Both
// contents are written to temporary files in DIR first (each one fsynced,
// io/formats/atomic_file.h); only when both are complete are they renamed
// over the two names. When a rename fails the first one is undone (an
// existing file is restored from a hard link made before, a new one is
// removed). On failure (false, *error one line naming the path and the
// reason) no temporary file is left and an existing pair is untouched.
// *result_path and *html_path (optional) get the two paths.
bool WriteResultFiles(const CalibrationResult& result, const std::string& dir,
                      std::string* result_path, std::string* html_path,
                      std::string* error);

namespace internal {

// Test hook: makes one step fail as if the system call had failed.
enum class ResultFilesFault {
  kNone,
  kWriteResult,   // the temporary result.yaml
  kWriteReport,   // the temporary report.html
  kRenameResult,  // result.yaml into place
  kRenameReport,  // report.html into place (after result.yaml)
};

bool WriteResultFilesWithFault(const CalibrationResult& result,
                               const std::string& dir, ResultFilesFault fault,
                               std::string* result_path,
                               std::string* html_path, std::string* error);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_RESULT_FILES_H_
