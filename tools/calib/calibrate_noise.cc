#include "tools/calib/calibrate_noise.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>

namespace handeye {
namespace {

std::string Format(const char* format, ...)
    __attribute__((format(printf, 1, 2)));
std::string Format(const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  return buffer;
}

}  // namespace

std::string ResultComponentName(const std::string& name) {
  if (name == "robot_rotation") return "robot.rotation";
  if (name == "robot_translation") return "robot.translation";
  if (name == "pose_rotation") return "target_pose.rotation";
  if (name == "pose_translation") return "target_pose.translation";
  return name;
}

NoiseModelInfo ToNoiseModelInfo(const RefineSummary& summary,
                                bool chosen_by_flag, const Dataset& dataset,
                                const RobotModel* robot) {
  NoiseModelInfo n;
  n.model = summary.noise_model == RobotNoise::kJoints ? "joints"
            : summary.noise_model == RobotNoise::kPose ? "pose"
                                                       : "none";
  n.chosen_by = chosen_by_flag ? "flag" : summary.noise_reason;
  n.components = ToResultComponents(summary.noise, dataset, robot);
  return n;
}

std::vector<ResultNoiseComponent> ToResultComponents(
    const std::vector<NoiseComponent>& noise, const Dataset& dataset,
    const RobotModel* robot) {
  std::vector<ResultNoiseComponent> components;
  for (const NoiseComponent& c : noise) {
    if (c.name != "robot_joint") {
      components.push_back({ResultComponentName(c.name), c.sigma, c.std,
                            c.unit, c.estimated});
      continue;
    }
    size_t joints = robot != nullptr ? robot->joints.size() : 0;
    if (joints == 0) {
      for (const Sample& s : dataset.samples) {
        if (s.joints.has_value()) {
          joints = s.joints->size();
          break;
        }
      }
    }
    // The shared sigma is in radians for a revolute joint and the same
    // number in metres for a prismatic one; the component gives it in deg.
    const double deg_to_mm = M_PI / 180.0 * 1e3;
    for (size_t j = 0; j < joints; ++j) {
      const bool prismatic = robot != nullptr &&
                             robot->joints[j].type == JointType::kPrismatic;
      components.push_back(
          {"robot.joint" + std::to_string(j + 1),
           prismatic ? c.sigma * deg_to_mm : c.sigma,
           prismatic ? c.std * deg_to_mm : c.std, prismatic ? "mm" : "deg",
           c.estimated});
    }
  }
  return components;
}

std::string NoiseModelText(const RefineSummary& summary) {
  std::string text = Format("\n  noise model: %s (%s)\n",
                            RobotNoiseName(summary.noise_model),
                            summary.noise_reason.c_str());
  if (summary.noise.empty() && summary.sigma_px > 0.0) {
    text += Format("    %-18s %10.4g %-12s px\n", "pixel", summary.sigma_px,
                   "");
  }
  for (const NoiseComponent& c : summary.noise) {
    if (c.estimated) {
      text += Format("    %-18s %10.4g +- %-9.2g %-3s (estimated, redundancy "
                     "%.1f of %d)\n",
                     c.name.c_str(), c.sigma, c.std, c.unit.c_str(),
                     c.redundancy, c.observations);
    } else {
      text += Format("    %-18s %10.4g %-12s %-3s (fixed)\n", c.name.c_str(),
                     c.sigma, "", c.unit.c_str());
    }
  }
  return text;
}

DistortionCheck CheckCameraDistortion(const Dataset& used,
                                      const RefineOptions& options,
                                      const RefineResult& refined,
                                      const RefineSummary& summary) {
  DistortionCheck check;
  if (summary.noise_model == RobotNoise::kNone || !used.camera.has_value() ||
      !used.camera->HasIntrinsics() || options.refine_robot ||
      IsWideAngle(used.camera->model)) {
    // A wide-angle model is a lens model already (its zero coefficients
    // still bend the rays): the check is for pinhole-like cameras.
    return check;
  }
  for (double d : used.camera->distortion) {
    if (d != 0.0) return check;
  }
  bool corners = false;
  for (const Sample& s : used.samples) corners |= !s.corners.empty();
  std::vector<const NoiseComponent*> robot;
  for (const NoiseComponent& c : summary.noise) {
    if (c.estimated && c.name.rfind("robot_", 0) == 0 && c.sigma > 0.0) {
      robot.push_back(&c);
    }
  }
  if (!corners || robot.empty()) return check;
  Dataset probe = used;
  probe.camera->model = CameraModelType::kOpenCv;
  probe.camera->distortion.assign(5, 0.0);
  RefineOptions o = options;
  o.refine_intrinsics = true;
  o.robot_noise = summary.noise_model;
  o.compute_covariance = false;
  RefineResult result;
  RefineSummary s;
  if (!Refine(probe, RefineInput{refined.robot_side, refined.world_side}, o,
              &result, &s)) {
    return check;
  }
  check.performed = true;
  check.suspect = true;
  std::string before, after;
  for (const NoiseComponent* c : robot) {
    const NoiseComponent* match = nullptr;
    for (const NoiseComponent& n : s.noise) {
      if (n.name == c->name && n.estimated) match = &n;
    }
    const double now = match != nullptr ? match->sigma : 0.0;
    check.suspect &= now <= 0.5 * c->sigma;
    before += Format("%s%.2g %s", before.empty() ? "" : " / ", c->sigma,
                     c->unit.c_str());
    after += Format("%s%.2g %s", after.empty() ? "" : " / ", now,
                    c->unit.c_str());
  }
  check.text = "with the intrinsics and a lens distortion refined, the "
               "robot error is " + after + " (" + before + " without)";
  return check;
}

std::string ParameterTableText(const CovarianceReport& covariance,
                               const std::optional<Uncertainty>& uncertainty) {
  bool jackknife = false;
  if (uncertainty.has_value()) {
    for (const ResultParameter& p : uncertainty->parameters) {
      jackknife |= p.jackknife_std.has_value();
    }
  }
  std::string text = Format("\n  %-28s %14s %12s", "parameter", "value", "std");
  text += jackknife ? Format(" %12s %9s\n", "jackknife", "std/jk") : "\n";
  for (const auto& p : covariance.parameters) {
    text += Format("  %-28s %14.4f %12.4f", p.name.c_str(), p.value, p.std);
    const ResultParameter* row = nullptr;
    if (uncertainty.has_value()) {
      for (const ResultParameter& r : uncertainty->parameters) {
        if (r.name == p.name) row = &r;
      }
    }
    if (jackknife && row != nullptr && row->jackknife_std.has_value()) {
      const double jk = *row->jackknife_std;
      text += Format(" %12.4f", jk);
      text += jk > 0.0 ? Format(" %9.2f", p.std / jk) : Format(" %9s", "-");
    } else if (jackknife) {
      text += Format(" %12s %9s", "", "");
    }
    text += " " + p.unit + "\n";
  }
  const Eigen::Vector3d& axes = covariance.target_origin_semi_axes_mm;
  text += Format("  target origin in the base frame, 3-sigma semi-axes: "
                 "%.3f, %.3f, %.3f mm\n", axes.x(), axes.y(), axes.z());
  return text;
}

}  // namespace handeye
