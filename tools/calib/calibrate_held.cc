#include "tools/calib/calibrate_held.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace handeye {

namespace {

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

// What to measure for a held translation, from its block's name.
std::string WhatToMeasure(const std::string& name) {
  const std::string block = name.substr(0, name.rfind('.'));
  if (block == "flange_from_camera") {
    return "the camera's offset from the flange along that axis";
  }
  if (block == "flange_from_target") {
    return "the target's offset from the flange along that axis";
  }
  if (block == "base_from_target") {
    return "the target's height in the robot's base frame along that axis";
  }
  if (block == "base_from_camera") {
    return "the camera's height in the robot's base frame along that axis";
  }
  return "it";
}

std::string Number(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

}  // namespace

bool ParseHeldValues(const std::string& text, std::vector<HeldValue>* out,
                     std::string* error) {
  out->clear();
  size_t start = 0;
  while (start <= text.size() && !Trim(text).empty()) {
    size_t end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    const std::string entry = Trim(text.substr(start, end - start));
    const size_t eq = entry.find('=');
    if (eq == std::string::npos || eq == 0) {
      *error = "flag --fix: '" + entry +
               "' is not NAME=VALUE (e.g. flange_from_camera.tz=71.2, in mm "
               "or deg as the console prints them)";
      return false;
    }
    HeldValue held;
    held.name = Trim(entry.substr(0, eq));
    const std::string value = Trim(entry.substr(eq + 1));
    char* parsed_end = nullptr;
    held.human_value = std::strtod(value.c_str(), &parsed_end);
    if (value.empty() || parsed_end == nullptr || *parsed_end != '\0' ||
        !std::isfinite(held.human_value)) {
      *error = "flag --fix: " + held.name + ": '" + value +
               "' is not a finite number";
      return false;
    }
    for (const HeldValue& other : *out) {
      if (other.name == held.name) {
        *error = "flag --fix: " + held.name + " is given twice";
        return false;
      }
    }
    out->push_back(held);
    if (end == text.size()) break;
    start = end + 1;
  }
  return true;
}

std::string UnobservableSentence(const UnobservableDirection& u) {
  const bool user = u.source == kFixSourceUser;
  return "Not determined by the data: " + u.direction +
         " (the rotations all turn about one axis); " + u.fixed +
         " was held at " + Number("%.2f", u.human_value) + " " + u.unit +
         (user ? " (--fix)" : " (none given: the closed form's value)") +
         "; to set it, measure " + WhatToMeasure(u.fixed) + " and give --fix=" +
         u.fixed + "=<" + u.unit + ">.";
}

std::string HeldCheckSentence(const RefineSummary& summary) {
  if (!summary.held_check.has_value() || summary.held_check->consistent) {
    return "";
  }
  const HeldValueCheck& c = *summary.held_check;
  std::string names;
  for (size_t i = 0; i < c.names.size(); ++i) {
    names += (i > 0 ? ", " : "") + c.names[i];
  }
  return "The data disagree with the held value" +
         std::string(c.names.size() > 1 ? "s of " : " of ") + names +
         ": freeing " + (c.names.size() > 1 ? "them" : "it") +
         " would lower chi-square by " + Number("%.1f", c.chi2) +
         " (99.9 % limit " + Number("%.1f", c.threshold) + " for " +
         std::to_string(c.dof) + " degree" + (c.dof > 1 ? "s" : "") +
         " of freedom); check the measured value.";
}

void AddHeldToResult(const RefineSummary& summary, CalibrationResult* result) {
  result->unobservable.clear();
  result->fixed.clear();
  for (const UnobservableDirection& u : summary.unobservable) {
    result->unobservable.push_back(
        {u.direction, u.parameters, u.fixed, u.value, u.source});
  }
  for (const HeldRecord& h : summary.held) {
    result->fixed.push_back({h.name, h.value, h.source});
  }
}

RefineOptions WithChosenValuesHeld(const RefineOptions& options,
                                   const RefineSummary& summary) {
  RefineOptions out = options;
  // robot_noise auto's choice, held too, so that a fold does not flip
  // between the robot model's answer and the pixel-only one: the fold's
  // estimate is then the same estimator's (the pixel-only answer's estimate
  // is the pixel-only fit's).
  if (options.robot_noise == RobotNoise::kAuto &&
      options.joint_correction_sigma_rad <= 0.0 &&
      options.pose_correction_sigma_rad <= 0.0) {
    out.robot_noise =
        summary.pixel_answer ? RobotNoise::kNone : summary.noise_model;
  }
  for (const HeldRecord& h : summary.held) {
    if (h.source != kFixSourceUser) {
      out.held_values.push_back({h.name, h.human_value});
    }
  }
  return out;
}

void AddHeldAdvice(const RefineSummary& summary, ReportData* report) {
  std::string advice;
  for (const UnobservableDirection& u : summary.unobservable) {
    advice += (advice.empty() ? "" : " ") + UnobservableSentence(u);
  }
  const std::string check = HeldCheckSentence(summary);
  if (!check.empty()) advice += (advice.empty() ? "" : " ") + check;
  if (!advice.empty()) report->motion.advice = advice;
}

bool IsHeldInResult(const CalibrationResult& result, const std::string& name) {
  for (const ResultHeldValue& f : result.fixed) {
    if (f.name == name) return true;
  }
  return false;
}

}  // namespace handeye
