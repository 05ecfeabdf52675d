// Internal to the refinement: robot_noise auto's choice between the
// pixel-only model and a robot model (refine/noise_model.h), one code for a
// single camera (refinement.cc) and a rig (rig_refinement.cc).
//
// The pixel-only model is fitted first, with the score test of the robot
// component at zero when `screen` is set; a score at most
// kRobotNoiseScoreThreshold keeps it. Otherwise the robot model is fitted
// and kept when its likelihood-ratio statistic -2 log(L_none / L_model)
// exceeds kRobotNoiseLrThreshold; else the pixel-only answer stands (fitted
// again without the score when the first fit failed). The summary's
// noise_model, noise_reason, robot_noise_score and robot_noise_lr say what
// decided.
#ifndef HANDEYE_REFINE_INTERNAL_MODEL_CHOICE_H_
#define HANDEYE_REFINE_INTERNAL_MODEL_CHOICE_H_

#include <algorithm>
#include <functional>
#include <string>
#include <utility>

#include "refine/noise_model.h"

namespace handeye {
namespace internal {

// What one fit gives the choice besides its answer.
struct ModelFit {
  bool ok = false;
  double score = -1.0;     // the pixel-only fit's score (-1: not formed)
  bool lr_formed = false;  // the robot fit's likelihood ratio
  double lr = 0.0;
  std::string message;  // why it failed
};

// `fit_none(with_score, result, summary)` fits the pixel-only model (with
// the score test of `candidate` when with_score); `fit_model(result,
// summary)` fits `candidate` with its likelihood ratio. Returns whether the
// answer left in *result / *summary is usable.
template <typename Result, typename Summary>
bool ChooseRobotNoise(
    RobotNoise candidate, bool screen,
    const std::function<ModelFit(bool, Result*, Summary*)>& fit_none,
    const std::function<ModelFit(Result*, Summary*)>& fit_model,
    Result* result, Summary* summary) {
  Result none_result;
  Summary none_summary;
  const ModelFit none = fit_none(screen, &none_result, &none_summary);
  const double score = none.score;
  if (none.ok && score >= 0.0 && score <= kRobotNoiseScoreThreshold) {
    *result = std::move(none_result);
    *summary = std::move(none_summary);
    summary->noise_model = RobotNoise::kNone;
    summary->noise_reason = ScoreScreenReason(candidate, score);
    summary->robot_noise_score = score;
    return true;
  }
  const ModelFit model = fit_model(result, summary);
  summary->noise_model = candidate;
  const bool formed = model.ok && model.lr_formed;
  const double lr = formed ? model.lr : 0.0;
  if (formed && lr > kRobotNoiseLrThreshold) {
    summary->noise_reason = LikelihoodRatioReason(candidate, lr);
    summary->robot_noise_score = std::max(score, 0.0);
    summary->robot_noise_lr = lr;
    return true;
  }
  const std::string reason =
      formed ? LikelihoodRatioReason(candidate, lr)
             : NotFittedReason(candidate,
                               model.ok ? "its likelihood could not be formed"
                                        : model.message);
  bool ok = none.ok;
  if (ok) {
    *result = std::move(none_result);
    *summary = std::move(none_summary);
  } else {
    ok = fit_none(false, result, summary).ok;
  }
  summary->noise_model = RobotNoise::kNone;
  summary->noise_reason = reason;
  summary->robot_noise_lr = lr;
  summary->robot_noise_score = std::max(score, 0.0);
  return ok;
}

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_MODEL_CHOICE_H_
