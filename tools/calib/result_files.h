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
//
// Interrupted: SIGINT, SIGTERM or SIGHUP leave the old pair (the temporary
// files removed by a handler) or the new pair (a signal that arrives
// during the renames is held back until both are done), nothing else.
// Killed outright (SIGKILL, power loss) after the pair was committed to a
// journal (DIR/.result-pair.journal) and before both renames ended: the
// next write into DIR, or RecoverResultFiles(DIR), completes the new pair;
// killed before the journal: the old pair, with hidden temporaries that
// the next write removes.
// Every write first calls RecoverResultFiles(dir).
bool WriteResultFiles(const CalibrationResult& result, const std::string& dir,
                      std::string* result_path, std::string* html_path,
                      std::string* error);

// Finishes what a writer killed in DIR left: a committed journal of a
// process no longer running is rolled forward (its temporaries renamed
// into place), and the hidden temporaries and backups of such processes
// are removed. Nothing happens for a running writer's files.
void RecoverResultFiles(const std::string& dir);

namespace internal {

// Test hook: called after each step of a write (a test stops the process
// there, e.g. with _exit or a signal, and checks what DIR holds).
enum class ResultFilesStep {
  kResultTemp,     // the temporary result.yaml complete
  kReportTemp,     // the temporary report.html complete
  kJournal,        // the pair committed (journal written)
  kResultRenamed,  // result.yaml in place
  kReportRenamed,  // report.html in place (journal not yet removed)
  kDone,           // journal and backups removed
};
void SetResultFilesStepHook(void (*hook)(ResultFilesStep));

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
