// The noise model of the refinement: which error sources the observations
// carry and how large each is (variance components).
//
// Groups ("components"), each with its own unknown standard deviation:
//   * "pixel": a corner coordinate, px per image axis;
//   * the robot, as per-view nuisance corrections with a Gaussian prior:
//     "robot_joint" (every joint of a joint dataset, one sigma, rad), or
//     "robot_rotation" / "robot_translation" (base_from_flange of a pose
//     dataset, rad per tangent axis / m per axis);
//   * samples with camera_from_target only: "pose_rotation" /
//     "pose_translation" (rad per tangent axis / m per axis).
//
// Estimation (Forstner's iterated variance-component estimation): every
// residual is whitened by the current sigma of its group; after a solve,
//   sigma_k^2 <- sigma_k^2 * (v_k^T P_k v_k) / r_k,
//   r_k = n_k - tr(N^-1 N_k),
// with N = J^T J the whitened normal matrix of every free parameter (X, Y,
// the per-view corrections, ...), N_k the share of the rows of group k and
// r_k its redundancy number, from the Jacobian of
// ceres::Problem::Evaluate. Solve and update alternate until every sigma
// moves by less than 1%. The standard deviation of an estimate is
// sigma_k / sqrt(2 r_k).
//
// Model choice (RobotNoise::kAuto): the likelihood-ratio test between the
// pixel-only model (the robot component at a negligible sigma) and the
// model with the estimated robot component, on the same kept observations,
// with the corrections integrated out by the Laplace approximation and X,
// Y (and the other shared parameters) profiled out:
//   -2 log L = sum_k n_k log sigma_k^2 + |whitened residuals|^2
//              + log det N_cc,
// N_cc the per-view blocks of N in the corrections. The null model is at
// its maximum-likelihood sigmas; the robot model at the estimates above,
// which can only make the statistic smaller. The robot component is kept
// when -2 log(L0 / L1) exceeds the 1e-3 false-alarm point of the boundary
// null distribution (1/2 chi2_0 + 1/2 chi2_1): 9.55.
//
// The screen before that fit: the score (Lagrange-multiplier) test of the
// robot component at zero, from the pixel-only solution's per-view
// residuals and Jacobians (refine/internal/robot_noise_score.h), S = sum
// over the robot components of max(z_k, 0)^2, asymptotically the same
// statistic as the likelihood ratio. S <= 4 (every z_k <= 2, well inside
// the likelihood-ratio threshold's sqrt(9.55) = 3.09) keeps the pixel-only
// model without fitting the robot one; above it the likelihood-ratio test
// decides as before. Without robot noise the robot model is then fitted in
// about 2% of runs; a component the likelihood-ratio test would detect has
// z well above 2.
#ifndef HANDEYE_REFINE_NOISE_MODEL_H_
#define HANDEYE_REFINE_NOISE_MODEL_H_

#include <string>

namespace handeye {

enum class RobotNoise {
  kAuto,    // decide from the data (see above)
  kNone,    // the robot poses are exact (pixel noise only)
  kJoints,  // per-view joint corrections, one sigma for all joints
  kPose,    // per-view base_from_flange corrections, rotation + translation
};

// "auto" | "none" | "joints" | "pose".
const char* RobotNoiseName(RobotNoise noise);
bool ParseRobotNoise(const std::string& name, RobotNoise* noise);

// The likelihood-ratio threshold of the model choice (false alarm 1e-3).
inline constexpr double kRobotNoiseLrThreshold = 9.55;
// The score screen's threshold (see above).
inline constexpr double kRobotNoiseScoreThreshold = 4.0;

// robot_noise auto's reasons (RefineSummary::noise_reason), for one camera
// and a rig alike: the score statistic of `model`'s component at zero was
// at most kRobotNoiseScoreThreshold; the likelihood ratio `lr` decided
// (kept above kRobotNoiseLrThreshold); the model could not be fitted, for
// `why`.
std::string ScoreScreenReason(RobotNoise model, double score);
std::string LikelihoodRatioReason(RobotNoise model, double lr);
std::string NotFittedReason(RobotNoise model, const std::string& why);

// Camera or robot? Intrinsics given from elsewhere and held fixed carry an
// error that is the same in every view; the per-view robot corrections
// absorb part of it and it looks like robot noise. The camera is then a
// candidate cause beside the robot: the pixel-only model with the
// intrinsics (and the model's distortion; a pinhole camera gets OpenCV's
// five terms) free, `dof` free parameters after the identifiability check.
// Its statistic -2 log(L_none / L_camera) = n log(s_none^2 / s_camera^2)
// (n residual rows, s^2 the ML per-axis variances) is chi-square with dof
// degrees of freedom when the intrinsics are right; its threshold is that
// distribution's 1e-3 false-alarm point (CameraLrThreshold). Each candidate's
// margin is its statistic minus its threshold (the robot's
// kRobotNoiseLrThreshold); the candidate with the larger positive margin
// explains the data and wins, neither when both margins are <= 0.
enum class NoiseCause { kNone, kRobot, kCamera };

// The 1e-3 upper point of chi-square with `dof` degrees of freedom (1..12;
// clamped to that range).
double CameraLrThreshold(int dof);
NoiseCause ChooseNoiseCause(double lr_robot, double lr_camera,
                            int camera_dof);
// noise.chosen_by when the test ran: which cause won and both statistics.
std::string CameraOrRobotReason(NoiseCause cause, RobotNoise robot,
                                double lr_robot, double lr_camera,
                                int camera_dof);

struct NoiseComponent {
  std::string name;   // "pixel", "robot_joint", "robot_rotation", ...
  double sigma = 0.0;  // in `unit`
  double std = 0.0;    // standard deviation of sigma (0 when not estimated)
  std::string unit;    // "px", "deg", "mm"
  bool estimated = false;  // false: fixed by the options
  double redundancy = 0.0;  // r_k (estimated components)
  int observations = 0;     // n_k
};

}  // namespace handeye

#endif  // HANDEYE_REFINE_NOISE_MODEL_H_
