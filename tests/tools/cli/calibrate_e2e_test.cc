// End to end, as a user runs it: `handeye simulate --render` writes PNG
// images of the board, `handeye calibrate` detects the corners, solves and
// writes result.yaml (with its report section), report.html and the residual
// overlays; the answer must match the simulated truth within what its own
// covariance says.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/rotation.h"
#include "io/formats/dataset_io.h"
#include "core/sim/synthetic_scene.h"
#include "io/formats/result_io.h"
#include "refine/crlb.h"
#include "tests/test_util.h"
#include "tests/tools/cli/cli_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::ReadAll;
using testing::RunHandeye;
using testing::RunResult;

// One rendered dataset and one calibration shared by the tests (rendering
// and detection are the slow part).
class CalibrateEndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(
        std::filesystem::temp_directory_path() /
        ("handeye_e2e_" + std::to_string(::getpid())));
    std::filesystem::remove_all(*dir_);
    std::filesystem::create_directories(*dir_);
    simulate_ = new RunResult(
        RunHandeye(*dir_,
            "simulate --out=" + Path("sim") +
                " --render --views=8 --seed=5 --camera_width=640"
                " --camera_height=480 --focal_px=560"));
    if (simulate_->exit_code != 0) return;
    calibrate_ = new RunResult(RunHandeye(*dir_,
                                   "calibrate --dataset=" +
                                       Path("sim/dataset.yaml") + " --out=" +
                                       Path("cal") + " --overlays"));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
    delete simulate_;
    delete calibrate_;
  }
  void SetUp() override {
    ASSERT_EQ(simulate_->exit_code, 0) << simulate_->err;
    ASSERT_NE(calibrate_, nullptr);
    ASSERT_EQ(calibrate_->exit_code, 0) << calibrate_->out << calibrate_->err;
  }

  static std::string Path(const std::string& name) {
    return (*dir_ / name).string();
  }

  static std::filesystem::path* dir_;
  static RunResult* simulate_;
  static RunResult* calibrate_;
};

std::filesystem::path* CalibrateEndToEnd::dir_ = nullptr;
RunResult* CalibrateEndToEnd::simulate_ = nullptr;
RunResult* CalibrateEndToEnd::calibrate_ = nullptr;

// The std of uncertainty row `name`; fails the test when it is missing.
double StdOf(const CalibrationResult& result, const std::string& name) {
  for (const ResultParameter& p : result.uncertainty->parameters) {
    if (p.name == name) return p.stddev;
  }
  ADD_FAILURE() << "no uncertainty row " << name;
  return 0.0;
}

// Each component of the error (right-perturbation rotation vector in deg,
// translation in mm) within 5 of its reported standard deviations.
void ExpectWithinReportedStd(const CalibrationResult& result,
                             const std::string& name,
                             const Rigid3d& estimate,
                             const Rigid3d& truth) {
  SCOPED_TRACE(name);
  const Eigen::Vector3d rotation_error_deg =
      LogSO3(estimate.RotationMatrix().transpose() * truth.RotationMatrix()) *
      180.0 / M_PI;
  const Eigen::Vector3d translation_error_mm =
      1e3 * (truth.translation - estimate.translation);
  const char* const axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const double rotation_std = StdOf(result, name + ".r" + axes[i]);
    const double translation_std = StdOf(result, name + ".t" + axes[i]);
    EXPECT_GT(rotation_std, 0.0);
    EXPECT_GT(translation_std, 0.0);
    EXPECT_LE(std::abs(rotation_error_deg[i]), 5.0 * rotation_std)
        << "r" << axes[i] << " error " << rotation_error_deg[i] << " deg";
    EXPECT_LE(std::abs(translation_error_mm[i]), 5.0 * translation_std)
        << "t" << axes[i] << " error " << translation_error_mm[i] << " mm";
  }
}

TEST_F(CalibrateEndToEnd, RecoversTheSimulatedTruthWithinItsCovariance) {
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(ReadDataset(Path("sim/dataset.yaml"), &dataset, nullptr, &error))
      << error;
  ASSERT_TRUE(dataset.ground_truth.has_value());
  // The samples carry images, not corners: calibrate had to detect them.
  for (const Sample& s : dataset.samples) {
    EXPECT_FALSE(s.image.empty());
    EXPECT_TRUE(s.corners.empty());
  }
  CalibrationResult result;
  ASSERT_TRUE(ReadResult(Path("cal/result.yaml"), &result, nullptr, &error))
      << error;
  ASSERT_TRUE(result.refined.has_value());
  ASSERT_TRUE(result.uncertainty.has_value());
  // Detection on rendered images is good to a few tenths of a pixel.
  EXPECT_LT(result.residuals.rms_px, 0.5);
  ExpectWithinReportedStd(result, "flange_from_camera", result.RobotSide(),
                          dataset.ground_truth->robot_side);
  ExpectWithinReportedStd(result, "base_from_target", result.WorldSide(),
                          dataset.ground_truth->world_side);
}

// The within-5-sigma check above passes any inflated sigma; here the
// sigmas are pinned to the Cramer-Rao bound of the simulated views. The
// seed re-creates the scene the command simulated (its ground truth must
// equal the file's), and the bound is evaluated at that truth with the
// pixel sigma the calibration reported (detection noise is not a known
// input): what is left between the two is the information at the estimate
// against the one at the truth (measured: every ratio in 1.000-1.007), so
// +-5 % fails on a covariance scaled by 2 (sigma x 1.41), on a wrong noise
// model or on a wrong unit conversion of the rows.
TEST_F(CalibrateEndToEnd, ReportedSigmasAreTheCramerRaoSigmasOfTheViews) {
  SceneOptions scene;  // the command's flags above, the rest its defaults
  scene.views = 8;
  scene.seed = 5;
  scene.camera = DefaultSceneCamera(false);
  scene.camera.width = 640;
  scene.camera.height = 480;
  scene.camera.fx = scene.camera.fy = 560.0;
  scene.camera.cx = 0.5 * (640 - 1);
  scene.camera.cy = 0.5 * (480 - 1);
  Dataset recreated;
  SceneTruth truth;
  std::string error;
  ASSERT_TRUE(SynthesizeScene(scene, &recreated, &truth, &error)) << error;
  Dataset written;
  ASSERT_TRUE(ReadDataset(Path("sim/dataset.yaml"), &written, nullptr, &error))
      << error;
  ASSERT_TRUE(written.ground_truth.has_value());
  EXPECT_THAT(written.ground_truth->robot_side,
              testing::Rigid3Near(truth.robot_side, 1e-9, 1e-9));
  EXPECT_THAT(written.ground_truth->world_side,
              testing::Rigid3Near(truth.world_side, 1e-9, 1e-9));

  CalibrationResult result;
  ASSERT_TRUE(ReadResult(Path("cal/result.yaml"), &result, nullptr, &error))
      << error;
  ASSERT_TRUE(result.uncertainty.has_value());
  CrlbOptions options;
  options.pixel_sigma = result.uncertainty->sigma_px;
  Eigen::Matrix<double, 12, 12> bound;
  ASSERT_TRUE(CramerRaoBound(recreated, truth, options, &bound, &error))
      << error;
  const char* const rows[12] = {
      "flange_from_camera.rx", "flange_from_camera.ry", "flange_from_camera.rz",
      "flange_from_camera.tx", "flange_from_camera.ty", "flange_from_camera.tz",
      "base_from_target.rx",   "base_from_target.ry",   "base_from_target.rz",
      "base_from_target.tx",   "base_from_target.ty",   "base_from_target.tz"};
  for (int k = 0; k < 12; ++k) {
    SCOPED_TRACE(rows[k]);
    // The rows are in deg and mm.
    const double bound_std =
        std::sqrt(bound(k, k)) * (k % 6 < 3 ? 180.0 / M_PI : 1e3);
    const double ratio = StdOf(result, rows[k]) / bound_std;
    EXPECT_GT(ratio, 0.95);
    EXPECT_LT(ratio, 1.05);
  }
}

TEST_F(CalibrateEndToEnd, ResultCarriesTheReportSection) {
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(ReadResult(Path("cal/result.yaml"), &result, nullptr, &error))
      << error;
  ASSERT_TRUE(result.report.has_value());
  const ReportData& report = *result.report;
  EXPECT_EQ(report.views_total, 8);
  EXPECT_EQ(report.target_description, "chessboard 9x6, 25 mm");
  EXPECT_EQ(report.camera.source, "dataset");
  // Five closed forms and the refinement, each with truth errors and a
  // leave-one-out RMS.
  ASSERT_EQ(report.methods.size(), 6u);
  EXPECT_EQ(report.methods.back().method, "refined");
  // Each method's truth errors, recomputed from its transforms in the file
  // and the simulated truth of the dataset.
  Dataset dataset;
  ASSERT_TRUE(ReadDataset(Path("sim/dataset.yaml"), &dataset, nullptr, &error))
      << error;
  ASSERT_TRUE(dataset.ground_truth.has_value());
  std::map<std::string, std::pair<Rigid3d, Rigid3d>> answers;
  answers[result.closed_form.method] = {result.closed_form.robot_side,
                                        result.closed_form.world_side};
  for (const ClosedFormSolution& a : result.alternatives) {
    answers[a.method] = {a.robot_side, a.world_side};
  }
  answers["refined"] = {result.refined->robot_side,
                        result.refined->world_side};
  const auto rotation_deg = [](const Rigid3d& a, const Rigid3d& b) {
    return RotationDistance(a.RotationMatrix(), b.RotationMatrix()) * 180.0 /
           M_PI;
  };
  const auto translation_mm = [](const Rigid3d& a, const Rigid3d& b) {
    return 1e3 * (a.translation - b.translation).norm();
  };
  const GroundTruth& truth = *dataset.ground_truth;
  int checked = 0;
  for (const MethodComparison& m : report.methods) {
    SCOPED_TRACE(m.method);
    if (!m.ok) continue;
    EXPECT_TRUE(m.has_truth_error);
    EXPECT_GT(m.rms_px, 0.0);
    EXPECT_GT(m.loo_rms_px, 0.0);
    ASSERT_EQ(answers.count(m.method), 1u);
    const auto& [x, y] = answers[m.method];
    EXPECT_NEAR(m.robot_side_rotation_error_deg,
                rotation_deg(x, truth.robot_side), 1e-7);
    EXPECT_NEAR(m.robot_side_translation_error_mm,
                translation_mm(x, truth.robot_side), 1e-7);
    EXPECT_NEAR(m.world_side_rotation_error_deg,
                rotation_deg(y, truth.world_side), 1e-7);
    EXPECT_NEAR(m.world_side_translation_error_mm,
                translation_mm(y, truth.world_side), 1e-7);
    ++checked;
  }
  EXPECT_EQ(checked, 6);
  // Every detected corner has a residual; their RMS over the kept ones is
  // the refinement's.
  int kept = 0;
  double sum = 0.0;
  for (const CornerResidual& c : report.corners) {
    if (!c.kept) continue;
    ++kept;
    sum += c.du * c.du + c.dv * c.dv;
  }
  ASSERT_GT(kept, 8 * 40);
  EXPECT_NEAR(std::sqrt(sum / kept), result.residuals.rms_px, 1e-3);
  EXPECT_EQ(report.leave_one_out.size(), 8u);
  EXPECT_EQ(report.motion.rotations.size(), 7u);
  EXPECT_TRUE(report.has_target_origin);
  // RMS, the two stds, sigma vs leave-one-out (applies: leave-one-out
  // ran), the pose-only and robot checks (n/a on these data), and the
  // plausibility checks of flange motion, PnP distance and distance from
  // the base (tools/calib/plausibility.h; no robot component: no robot
  // noise check).
  ASSERT_EQ(report.qa.checks.size(), 11u);
  for (size_t k = 8; k < 11; ++k) {
    EXPECT_TRUE(report.qa.checks[k].pass) << report.qa.checks[k].name;
    EXPECT_EQ(report.qa.checks[k].name.rfind("plausible ", 0), 0u);
  }
  EXPECT_TRUE(report.qa.checks[3].applies);
  EXPECT_EQ(report.qa.checks[3].name, "sigma vs leave-one-out scatter");
  EXPECT_THAT(calibrate_->out, HasSubstr("QA " + report.qa.summary));
}

TEST_F(CalibrateEndToEnd, ReportIsSelfContainedAndOverlaysAreWritten) {
  const std::string html = ReadAll(Path("cal/report.html"));
  ASSERT_FALSE(html.empty());
  EXPECT_THAT(html, Not(HasSubstr("http://")));
  EXPECT_THAT(html, Not(HasSubstr("https://")));
  EXPECT_THAT(html, Not(HasSubstr("<script src")));
  for (int i = 1; i <= 8; ++i) {
    char id[8];
    std::snprintf(id, sizeof(id), "%03d", i);
    const std::string png = Path(std::string("cal/overlays/") + id + ".png");
    ASSERT_TRUE(std::filesystem::exists(png)) << png;
    const std::string bytes = ReadAll(png);
    ASSERT_GT(bytes.size(), 8u);
    EXPECT_EQ(bytes.substr(1, 3), "PNG");
  }
}

// The noise-model flags: bad values exit 2 with one line that names the
// flag, before anything is solved.
class CalibrateFlags : public testing::CliTest {
 protected:
  CalibrateFlags() : CliTest("calibrate_flags") {}

  void ExpectRejected(const std::string& flags, const std::string& message) {
    SCOPED_TRACE(flags);
    const RunResult r =
        Run("calibrate --out=" + Path("cal") + " --views=6 " + flags);
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_THAT(r.err, HasSubstr(message));
    EXPECT_FALSE(std::filesystem::exists(Path("cal/result.yaml")));
  }
};

TEST_F(CalibrateFlags, BadNoiseFlagsNameTheFlag) {
  ExpectRejected("--joint_sigma_deg=-1",
                 "flag --joint_sigma_deg: must be >= 0");
  ExpectRejected("--pose_sigma_deg=0.1",
                 "flags --pose_sigma_deg and --pose_sigma_mm go together");
  ExpectRejected("--pose_sigma_mm=nan", "flag --pose_sigma_mm: must be >= 0");
  ExpectRejected("--refine_robot --pose_sigma_deg=0.1 --pose_sigma_mm=1",
                 "--pose_sigma_* apply to measured robot poses; with "
                 "--refine_robot use --joint_sigma_deg");
  ExpectRejected("--refine_robot --robot_noise=pose",
                 "--robot_noise=pose applies to measured robot poses");
  ExpectRejected("--joint_sigma_deg=0.1 --pose_sigma_deg=0.1 "
                 "--pose_sigma_mm=1",
                 "flags --joint_sigma_deg and --pose_sigma_* exclude");
  ExpectRejected("--robot_noise=pose --joint_sigma_deg=0.1",
                 "flag --robot_noise=pose contradicts --joint_sigma_deg");
  ExpectRejected("--robot_noise=robot", "flag --robot_noise: unknown model");
  ExpectRejected("--pose_loss_scale_deg=0",
                 "flag --pose_loss_scale_deg: must be > 0");
  ExpectRejected("--pose_loss_scale_mm=-5",
                 "flag --pose_loss_scale_mm: must be > 0");
}

// The console says which model was chosen and gives each component in its
// own unit: on the built-in simulation with 0.05 deg of joint noise the
// default finds the joint component (of that order), with --robot_noise=none
// there is none, and a fixed --joint_sigma_deg is printed as fixed.
TEST_F(CalibrateFlags, ConsoleNamesTheNoiseModelAndItsComponents) {
  const std::string base = "calibrate --views=20 --seed=3 --loo=false "
                           "--joint_noise_deg=0.05 --out=" + Path("cal");
  const RunResult automatic = Run(base);
  ASSERT_EQ(automatic.exit_code, 0) << automatic.out << automatic.err;
  EXPECT_THAT(automatic.out, HasSubstr("noise model: joints (robot noise "
                                       "detected"));
  EXPECT_THAT(automatic.out, ::testing::ContainsRegex(
                                 "robot_joint +0\\.0[3-7][0-9]* \\+- "));
  EXPECT_THAT(automatic.out, HasSubstr(" deg (estimated"));
  EXPECT_THAT(automatic.out, ::testing::ContainsRegex("pixel +0\\.[23]"));

  const RunResult none = Run(base + " --robot_noise=none");
  ASSERT_EQ(none.exit_code, 0) << none.out << none.err;
  EXPECT_THAT(none.out, HasSubstr("noise model: none (robot poses taken as "
                                  "exact"));
  EXPECT_THAT(none.out, Not(HasSubstr("robot_joint")));

  const RunResult fixed = Run(base + " --joint_sigma_deg=0.05");
  ASSERT_EQ(fixed.exit_code, 0) << fixed.out << fixed.err;
  EXPECT_THAT(fixed.out, HasSubstr("noise model: joints (robot component "
                                   "fixed by the options)"));
  EXPECT_THAT(fixed.out, ::testing::ContainsRegex(
                             "robot_joint +0\\.05 .* deg \\(fixed\\)"));
}

}  // namespace
}  // namespace handeye
