#include "tools/bench/bench_accuracy.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <thread>
#include <vector>

#include <Eigen/Dense>

#include "core/closed_form.h"
#include "core/rotation.h"
#include "core/statistics.h"
#include "refine/crlb.h"
#include "tools/bench/bench_trial.h"
#include "tools/calib/progress.h"

namespace handeye {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// chi-square quantile, 12 degrees of freedom, 0.95.
constexpr double kChi2Dof12Q95 = 21.026;

// SplitMix64: decorrelated per-trial seeds.
uint64_t MixSeed(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

ErrorComponents BoundComponents(const Eigen::Matrix<double, 12, 12>& c) {
  ErrorComponents e;
  e.x_rot_deg = std::sqrt(c.block<3, 3>(0, 0).trace()) * kRadToDeg;
  e.x_trans_mm = std::sqrt(c.block<3, 3>(3, 3).trace()) * 1e3;
  e.y_rot_deg = std::sqrt(c.block<3, 3>(6, 6).trace()) * kRadToDeg;
  e.y_trans_mm = std::sqrt(c.block<3, 3>(9, 9).trace()) * 1e3;
  return e;
}

ErrorComponents Ratio(const ErrorComponents& a, const ErrorComponents& b) {
  return {a.x_rot_deg / b.x_rot_deg, a.x_trans_mm / b.x_trans_mm,
          a.y_rot_deg / b.y_rot_deg, a.y_trans_mm / b.y_trans_mm};
}

AccuracyRow Summarise(const std::string& name,
                      const std::vector<const BenchOutcome*>& outcomes) {
  AccuracyRow row;
  row.name = name;
  // Per component, each trial's error norm (rotation rad, translation m).
  std::vector<double> e[4], ei[4];
  double nees = 0.0, residual_rot = 0.0, residual_trans = 0.0;
  int nees_count = 0, covered = 0;
  double nees_i = 0.0;
  int nees_i_count = 0, covered_i = 0;
  for (const BenchOutcome* o : outcomes) {
    if (!o->ok) {
      ++row.failures;
      continue;
    }
    ++row.trials;
    for (int k = 0; k < 4; ++k) {
      e[k].push_back(o->error.segment<3>(3 * k).norm());
      ei[k].push_back(o->error_identifiable.segment<3>(3 * k).norm());
    }
    residual_rot += o->residual_rot;
    residual_trans += o->residual_trans;
    if (std::isfinite(o->nees)) {
      nees += o->nees;
      ++nees_count;
      covered += o->nees < kChi2Dof12Q95 ? 1 : 0;
    }
    if (std::isfinite(o->nees_identifiable)) {
      nees_i += o->nees_identifiable;
      ++nees_i_count;
      covered_i += o->nees_identifiable < kChi2Dof12Q95 ? 1 : 0;
    }
  }
  const double n = row.trials > 0 ? row.trials : kNaN;
  // Rms of the per-trial norms; NaN without a successful trial.
  auto rms = [&](const std::vector<double>& v, double scale) {
    return row.trials > 0 ? Rms(v) * scale : kNaN;
  };
  row.rmse = {rms(e[0], kRadToDeg), rms(e[1], 1e3), rms(e[2], kRadToDeg),
              rms(e[3], 1e3)};
  row.rmse_vs_identifiable = {rms(ei[0], kRadToDeg), rms(ei[1], 1e3),
                              rms(ei[2], kRadToDeg), rms(ei[3], 1e3)};
  row.nees_mean = nees_count > 0 ? nees / nees_count : kNaN;
  row.coverage95 =
      nees_count > 0 ? static_cast<double>(covered) / nees_count : kNaN;
  row.nees_vs_identifiable = nees_i_count > 0 ? nees_i / nees_i_count : kNaN;
  row.coverage95_vs_identifiable =
      nees_i_count > 0 ? static_cast<double>(covered_i) / nees_i_count : kNaN;
  row.residual_rot_deg = residual_rot / n * kRadToDeg;
  row.residual_trans_mm = residual_trans / n * 1e3;
  return row;
}

}  // namespace

bool AccuracyOptions::IsValid(std::string* error) const {
  if (trials < 1 || robot_error_trials < 1) {
    *error = "trials must be at least 1";
    return false;
  }
  if (setups.empty() || views.empty() || pixel_noise.empty() ||
      robot_error.empty()) {
    *error = "empty list of setups, view counts, noise levels or robot error";
    return false;
  }
  for (int v : views) {
    if (v < 3) {
      *error = "view counts must be at least 3, got " + std::to_string(v);
      return false;
    }
  }
  for (double s : pixel_noise) {
    if (!(s >= 0.0) || !std::isfinite(s)) {
      *error = "pixel noise must be finite and not negative";
      return false;
    }
  }
  if (!(joint_noise >= 0.0) || !(dh_noise_length >= 0.0) ||
      !(dh_noise_angle >= 0.0)) {
    *error = "robot error magnitudes must not be negative";
    return false;
  }
  return true;
}

namespace {

// One configuration's noise-free scene and, per pixel-noise level, the
// bound against the truth: zero without pixel noise (exact corners
// determine X, Y and, with robot error, every view's joints).
bool MakeBenchScene(const AccuracyOptions& options, Setup setup,
                    bool robot_error, int views, BenchScene* scene,
                    std::string* error) {
  SceneOptions scene_options;
  scene_options.setup = setup;
  scene_options.views = views;
  scene_options.pixel_noise = 0.0;
  scene_options.seed = MixSeed(options.seed * 1000 + views * 10 +
                               (robot_error ? 1 : 0) +
                               (setup == Setup::kEyeToHand ? 5 : 0));
  if (robot_error) {
    scene_options.dh_noise_length = options.dh_noise_length;
    scene_options.dh_noise_angle = options.dh_noise_angle;
  }
  if (!SynthesizeScene(scene_options, &scene->dataset, &scene->truth,
                       error)) {
    return false;
  }
  const double joint_sigma = robot_error ? options.joint_noise : 0.0;
  for (double noise : options.pixel_noise) {
    Eigen::Matrix<double, 12, 12> bound =
        Eigen::Matrix<double, 12, 12>::Zero();
    if (noise > 0.0) {
      CrlbOptions crlb;
      crlb.pixel_sigma = noise;
      crlb.joint_sigma_rad = joint_sigma;
      if (!CramerRaoBound(scene->dataset, scene->truth, crlb, &bound,
                          error)) {
        return false;
      }
    }
    scene->crlb_noise.push_back(noise);
    scene->crlb.push_back(bound);
  }
  return true;
}

// With robot error: the DH refinement of the noise-free scene is its
// identifiable truth (into *scene; its distance from the truth into
// *identifiable_offset), and the DH model's bound at it per noise level
// into *crlb_dh, with the offsets the refinement keeps free (all but those
// its identifiability check fixed, "robot.joint<k>.<a|alpha|d|theta>").
bool IdentifiableTruth(const AccuracyOptions& options, Setup setup, int views,
                       BenchScene* scene,
                       ErrorComponents* identifiable_offset,
                       std::map<double, ErrorComponents>* crlb_dh,
                       std::string* error) {
  RefineOptions dh;
  dh.refine_robot = true;
  dh.compute_covariance = false;
  RefineResult result;
  RefineSummary summary;
  if (!Refine(scene->dataset,
              {scene->truth.robot_side, scene->truth.world_side}, dh,
              &result, &summary)) {
    *error = "DH refinement on the noise-free scene: " + summary.message;
    return false;
  }
  scene->has_identifiable = true;
  scene->identifiable_robot_side = result.robot_side;
  scene->identifiable_world_side = result.world_side;
  BenchOutcome offset;
  FillBenchOutcome(setup, scene->truth, {}, {}, result.robot_side,
       result.world_side, &offset);
  *identifiable_offset = Summarise("", {&offset}).rmse;

  const int joints = scene->truth.robot.NumJoints();
  std::vector<bool> dh_free(kDhParametersPerJoint * joints, true);
  const char* const kinds[kDhParametersPerJoint] = {"a", "alpha", "d",
                                                    "theta"};
  for (const FixedParameter& f : summary.fixed) {
    for (int i = 0; i < static_cast<int>(dh_free.size()); ++i) {
      if (f.name == "robot.joint" +
                        std::to_string(i / kDhParametersPerJoint + 1) +
                        "." + kinds[i % kDhParametersPerJoint]) {
        dh_free[i] = false;
      }
    }
  }
  SceneTruth identifiable = scene->truth;
  identifiable.robot_side = result.robot_side;
  identifiable.world_side = result.world_side;
  if (result.robot.has_value()) identifiable.robot = *result.robot;
  for (double noise : options.pixel_noise) {
    if (noise <= 0.0) continue;
    CrlbOptions crlb;
    crlb.pixel_sigma = noise;
    // The data's joint noise, whether or not refined_dh models it.
    crlb.joint_sigma_rad = options.joint_noise;
    crlb.dh_free = dh_free;
    Eigen::Matrix<double, 12, 12> bound;
    std::string crlb_error;
    if (CramerRaoBound(scene->dataset, identifiable, crlb, &bound,
                       &crlb_error)) {
      (*crlb_dh)[noise] = BoundComponents(bound);
    } else {
      std::fprintf(stderr, "accuracy: %s, %d views: crlb_dh: %s\n",
                   SetupName(setup), views, crlb_error.c_str());
    }
  }
  return true;
}

// `trials` Monte-Carlo trials of the scene at pixel noise `noise` on
// `threads` workers (trial t seeded by config_seed + t), counted on `line`.
std::vector<std::array<BenchOutcome, kBenchNumEstimators>> RunTrials(
    const BenchScene& scene, double noise, bool robot_error,
    const AccuracyOptions& options, int trials, uint64_t config_seed,
    unsigned threads, ProgressLine* line, std::atomic<int>* trials_done) {
  std::vector<std::array<BenchOutcome, kBenchNumEstimators>> outcomes(trials);
  std::atomic<int> next{0};
  auto worker = [&]() {
    for (int t = next++; t < trials; t = next++) {
      RunBenchTrial(scene, noise, robot_error, options,
               MixSeed(config_seed + t), &outcomes[t]);
      line->Update(++*trials_done);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned k = 0; k < threads; ++k) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  return outcomes;
}

// The rows of one noise level: every estimator that ran (refined_dh also
// against the identifiable truth and its bound), then "crlb" and, with
// robot error, "crlb_dh".
void AppendRows(
    const std::vector<std::array<BenchOutcome, kBenchNumEstimators>>& outcomes,
    const BenchScene& scene, double noise, bool robot_error, int trials,
    const ErrorComponents& identifiable_offset,
    const std::map<double, ErrorComponents>& crlb_dh,
    std::vector<AccuracyRow>* rows) {
  const size_t level = static_cast<size_t>(
      std::find(scene.crlb_noise.begin(), scene.crlb_noise.end(),
                noise) -
      scene.crlb_noise.begin());
  const ErrorComponents bound = BoundComponents(scene.crlb[level]);
  const ErrorComponents kNone = {kNaN, kNaN, kNaN, kNaN};
  const auto dh_bound = crlb_dh.find(noise);
  for (int k = 0; k < kBenchNumEstimators; ++k) {
    if (!outcomes.front()[k].ran) continue;
    std::vector<const BenchOutcome*> column;
    for (const auto& trial : outcomes) column.push_back(&trial[k]);
    AccuracyRow row = Summarise(BenchEstimatorName(k), column);
    row.rmse_vs_identifiable =
        k == kBenchRefinedDh ? row.rmse_vs_identifiable
                        : ErrorComponents{kNaN, kNaN, kNaN, kNaN};
    row.identifiable_offset =
        k == kBenchRefinedDh ? identifiable_offset
                        : ErrorComponents{kNaN, kNaN, kNaN, kNaN};
    row.identifiable_crlb_ratio =
        k == kBenchRefinedDh && dh_bound != crlb_dh.end()
            ? Ratio(row.rmse_vs_identifiable, dh_bound->second)
            : kNone;
    row.crlb_ratio = noise > 0.0 ? Ratio(row.rmse, bound)
                                 : ErrorComponents{kNaN, kNaN, kNaN,
                                                   kNaN};
    rows->push_back(row);
  }
  AccuracyRow crlb;
  crlb.name = "crlb";
  crlb.trials = trials;
  crlb.rmse = bound;
  crlb.crlb_ratio = noise > 0.0 ? ErrorComponents{1.0, 1.0, 1.0, 1.0}
                                : ErrorComponents{kNaN, kNaN, kNaN,
                                                  kNaN};
  crlb.rmse_vs_identifiable = {kNaN, kNaN, kNaN, kNaN};
  crlb.identifiable_offset = {kNaN, kNaN, kNaN, kNaN};
  crlb.nees_mean = kNaN;
  crlb.coverage95 = kNaN;
  crlb.nees_vs_identifiable = kNaN;
  crlb.coverage95_vs_identifiable = kNaN;
  crlb.residual_rot_deg = kNaN;
  crlb.residual_trans_mm = kNaN;
  crlb.identifiable_crlb_ratio = kNone;
  rows->push_back(crlb);
  if (robot_error) {
    AccuracyRow row = crlb;
    row.name = "crlb_dh";
    row.rmse = dh_bound != crlb_dh.end() ? dh_bound->second : kNone;
    row.crlb_ratio =
        noise > 0.0 ? Ratio(row.rmse, bound) : kNone;
    rows->push_back(row);
  }
}

}  // namespace

bool RunAccuracy(const AccuracyOptions& options, std::vector<AccuracyRow>* rows,
                 std::string* error) {
  if (!options.IsValid(error)) return false;
  const unsigned threads =
      options.threads > 0
          ? static_cast<unsigned>(options.threads)
          : std::max(1u, std::thread::hardware_concurrency());
  rows->clear();
  int config = 0;
  int total_trials = 0;
  for (bool robot_error : options.robot_error) {
    total_trials += static_cast<int>(options.setups.size() *
                                     options.views.size() *
                                     options.pixel_noise.size()) *
                    (robot_error ? options.robot_error_trials
                                 : options.trials);
  }
  ProgressLine line("accuracy", "trials", total_trials,
                    options.progress.enabled, options.progress.after_seconds,
                    options.progress.out);
  std::atomic<int> trials_done{0};
  for (Setup setup : options.setups) {
    for (bool robot_error : options.robot_error) {
      for (int views : options.views) {
        BenchScene scene;
        if (!MakeBenchScene(options, setup, robot_error, views, &scene,
                            error)) {
          return false;
        }
        ErrorComponents identifiable_offset = {kNaN, kNaN, kNaN, kNaN};
        // The DH model's bound at its identifiable truth, per noise level.
        std::map<double, ErrorComponents> crlb_dh;
        if (robot_error &&
            !IdentifiableTruth(options, setup, views, &scene,
                               &identifiable_offset, &crlb_dh, error)) {
          return false;
        }
        for (double noise : options.pixel_noise) {
          const int trials =
              robot_error ? options.robot_error_trials : options.trials;
          const uint64_t config_seed = MixSeed(options.seed + 7919 * ++config);
          const auto outcomes =
              RunTrials(scene, noise, robot_error, options, trials,
                        config_seed, threads, &line, &trials_done);
          const size_t first = rows->size();
          AppendRows(outcomes, scene, noise, robot_error, trials,
                     identifiable_offset, crlb_dh, rows);
          for (size_t i = first; i < rows->size(); ++i) {
            AccuracyRow& r = (*rows)[i];
            r.setup = setup;
            r.views = views;
            r.pixel_noise = noise;
            r.robot_error = robot_error;
          }
        }
      }
    }
  }
  return true;
}

}  // namespace handeye
