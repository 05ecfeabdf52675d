// One table of (command, fault) -> (exit code, exact stderr line), every
// command of `handeye` (io/formats/FORMATS.md "Command line"): 2 for unusable
// input or flags (and an output that cannot be created: README "Bad input"),
// 3 when the data cannot determine the answer, 4 for a strict QA failure. `{D}` in a row stands for the suite's scratch directory.
#include <sys/types.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/tools/cli/cli_test_util.h"

namespace handeye {
namespace {

using testing::RunHandeye;
using testing::RunResult;

namespace fs = std::filesystem;

struct Row {
  const char* name;
  const char* args;
  int exit_code;
  const char* first_line;  // the exact first line of stderr
  bool one_line;           // and nothing else on stderr
};

std::string Expand(std::string text, const std::string& dir) {
  for (size_t at = text.find("{D}"); at != std::string::npos;
       at = text.find("{D}", at + dir.size())) {
    text.replace(at, 3, dir);
  }
  return text;
}

constexpr const char* kDegenerate =
    "degenerate: all relative rotations are about one common axis; rotation "
    "about and translation along axis [0.00, 0.00, 1.00] undetermined; add "
    "rotations about an axis perpendicular to it (the axis is in the source "
    "frame of B_i: the camera for eye_in_hand)";

const Row kRows[] = {
    // The command itself.
    {"unknown_command", "frobnicate", 2,
     "handeye: unknown command 'frobnicate'", false},
    // calibrate
    {"calibrate_unknown_flag", "calibrate --out={D}/o --no_such_flag=3", 2,
     "handeye calibrate: unknown flag --no_such_flag (see 'handeye calibrate "
     "--help')", true},
    {"calibrate_missing_dataset",
     "calibrate --dataset={D}/absent.yaml --out={D}/o", 2,
     "handeye calibrate: {D}/absent.yaml: cannot read: No such file or "
     "directory", true},
    {"calibrate_loss", "calibrate --out={D}/o --loss=quadratic", 2,
     "handeye calibrate: flag --loss: unknown loss 'quadratic' (none | huber "
     "| cauchy | soft_l1 | tukey)", true},
    {"calibrate_joint_sigma", "calibrate --out={D}/o --joint_sigma_deg=-1", 2,
     "handeye calibrate: flag --joint_sigma_deg: must be >= 0, got -1", true},
    {"calibrate_pose_sigma_deg", "calibrate --out={D}/o --pose_sigma_deg=-1",
     2, "handeye calibrate: flag --pose_sigma_deg: must be >= 0, got -1", true},
    {"calibrate_pose_sigma_mm", "calibrate --out={D}/o --pose_sigma_mm=-1", 2,
     "handeye calibrate: flag --pose_sigma_mm: must be >= 0, got -1", true},
    {"calibrate_refine_robot", "calibrate --out={D}/o --refine_robot=maybe",
     2, "handeye calibrate: invalid value 'maybe' for flag --refine_robot "
        "(bool expected) (see 'handeye calibrate --help')", true},
    {"calibrate_refine_intrinsics",
     "calibrate --out={D}/o --refine_intrinsics=maybe", 2,
     "handeye calibrate: invalid value 'maybe' for flag --refine_intrinsics "
     "(bool expected) (see 'handeye calibrate --help')", true},
    {"calibrate_degenerate",
     "calibrate --dataset={D}/planar.yaml --out={D}/o --norefine", 3,
     "", true},  // first line: see kDegenerate below
    {"calibrate_cannot_create",
     "calibrate --dataset={D}/sim/dataset.yaml --out={D}/afile/o --norefine",
     2, "handeye calibrate: cannot create {D}/afile/o: Not a directory", true},
    {"calibrate_qa_strict",
     "calibrate --dataset={D}/sim/dataset.yaml --out={D}/strict --norefine "
     "--qa_max_rms_px=0.001 --qa_strict",
     4, "", false},  // the verdict line is checked by prefix below
    // simulate
    {"simulate_views", "simulate --out={D}/o --views=many", 2,
     "handeye simulate: invalid value 'many' for flag --views (int32 "
     "expected) (see 'handeye simulate --help')", true},
    {"simulate_no_out", "simulate", 2,
     "handeye simulate: flag --out is required (the output directory)", true},
    {"simulate_cannot_create", "simulate --out={D}/afile/o", 2,
     "handeye simulate: cannot create {D}/afile/o: Not a directory", true},
    // detect
    {"detect_flags", "detect --out={D}/o", 2,
     "handeye detect: flags --dataset and --out are required", true},
    {"detect_missing_dataset", "detect --dataset={D}/absent.yaml --out={D}/o",
     2, "handeye detect: {D}/absent.yaml: cannot read: No such file or "
        "directory", true},
    {"detect_cannot_create",
     "detect --dataset={D}/sim/dataset.yaml --out={D}/afile/o", 2,
     "handeye detect: cannot create {D}/afile/o: Not a directory", true},
    // report
    {"report_no_result", "report", 2,
     "handeye report: flag --result is required (the result.yaml)", true},
    {"report_missing_result", "report --result={D}/absent.yaml --out={D}/o",
     2, "handeye report: {D}/absent.yaml: cannot read: No such file or "
        "directory", true},
    {"report_cannot_write",
     "report --result={D}/cal/result.yaml --out={D}/afile/o", 2,
     "handeye report: cannot write '{D}/afile/o': cannot create a temporary "
     "file in '{D}/afile': Not a directory", true},
    // import
    {"import_flags", "import", 2,
     "handeye import: flags --from, --in and --out are required", true},
    {"import_layout", "import --from=nonsense --in={D}/sim --out={D}/imp", 2,
     "handeye import: flag --from: unknown layout 'nonsense' (visp | "
     "industrial_calibration | tabb | csv | opencv_pairs | detections | "
     "folder | moveit | easy_handeye | streams)", true},
    {"import_tabb_files", "import --from=tabb --in={D}/sim --out={D}/imp", 2,
     "handeye import: {D}/sim: no robot_cali.txt", true},
    // bench
    {"bench_trials", "bench --trials=0", 2,
     "handeye bench: trials must be at least 1", true},
    // plan
    {"plan_no_dataset", "plan --out={D}/o", 2,
     "handeye plan: flag --dataset is required (the views so far)", true},
    {"plan_count", "plan --dataset={D}/sim/dataset.yaml --out={D}/o --count=0",
     2, "handeye plan: flag --count: must be at least 1, got 0", true},
    {"plan_degenerate", "plan --dataset={D}/planar.yaml --out={D}/o", 3, "",
     true},  // first line: see kDegenerate below
    {"plan_cannot_create",
     "plan --dataset={D}/sim/dataset.yaml --out={D}/afile/o", 2,
     "handeye plan: cannot create {D}/afile/o: Not a directory", true},
};

// One test over all rows: ctest runs each test in its own process, and the
// suite's set-up (a simulation and a calibration) is done once.
class CliTable : public ::testing::Test {
 protected:
  static fs::path Root() {
    return fs::temp_directory_path() /
           ("handeye_cli_table_" + std::to_string(::getpid()));
  }
  // One simulated dataset, its result, a planar (degenerate) dataset and a
  // regular file where the rows want a directory, for the whole suite.
  static void SetUpTestSuite() {
    fs::remove_all(Root());
    fs::create_directories(Root());
    const std::string d = Root().string();
    RunHandeye(Root(), "simulate --out=" + d + "/sim --views=8 --seed=3");
    RunHandeye(Root(), "calibrate --dataset=" + d + "/sim/dataset.yaml --out=" +
                           d + "/cal --norefine");
    std::ofstream(Root() / "afile") << "a file, not a directory\n";
    std::ofstream f(Root() / "planar.yaml");
    f << "format: handeye-dataset/1\nsetup: eye_in_hand\nsamples:\n";
    for (int i = 0; i < 6; ++i) {
      const double a = 0.3 * i;
      f << "  - id: \"" << i << "\"\n"
        << "    base_from_flange: {t: [0.5, 0.1, 0.4], rotvec: [0, 0, " << a
        << "]}\n"
        << "    camera_from_target: {t: [0.01, 0.02, 0.5], rotvec: [0, 0, "
        << -a << "]}\n";
    }
  }
  static void TearDownTestSuite() { fs::remove_all(Root()); }
};

void CheckRow(const fs::path& root, const Row& row) {
  const std::string d = root.string();
  const fs::path run_dir = root / row.name;
  fs::create_directories(run_dir);
  const RunResult r = RunHandeye(run_dir, Expand(row.args, d));
  EXPECT_EQ(r.exit_code, row.exit_code) << r.err;
  const std::string first = r.err.substr(0, r.err.find('\n'));
  const std::string name = row.name;
  if (name == "calibrate_degenerate") {
    EXPECT_EQ(first, std::string("handeye calibrate: dq_two_step: ") +
                         kDegenerate);
  } else if (name == "plan_degenerate") {
    // plan calibrates through Calibrate(): calibrate's own message.
    EXPECT_EQ(first, std::string("handeye plan: dq_two_step: ") + kDegenerate);
  } else if (name == "calibrate_qa_strict") {
    EXPECT_EQ(first.rfind("handeye calibrate: QA failed (--qa_strict): FAIL: "
                          "3 of 6 checks pass, 5 n/a (reprojection RMS ",
                          0),
              0u)
        << first;
  } else {
    EXPECT_EQ(first, Expand(row.first_line, d));
  }
  if (row.one_line) {
    EXPECT_EQ(r.err, first + "\n") << "more than one line on stderr";
  }
  // A refused or failed run leaves no output behind.
  EXPECT_FALSE(fs::exists(root / "o")) << "an output was written";
}

TEST_F(CliTable, EveryRowGivesItsExitCodeAndStderrLine) {
  ASSERT_TRUE(fs::exists(Root() / "sim/dataset.yaml"));
  ASSERT_TRUE(fs::exists(Root() / "cal/result.yaml"));
  for (const Row& row : kRows) {
    SCOPED_TRACE(row.name);
    CheckRow(Root(), row);
  }
}

}  // namespace
}  // namespace handeye
