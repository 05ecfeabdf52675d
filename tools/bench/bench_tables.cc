// The readable tables and the JSON rows of `handeye bench`.
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "io/formats/json_writer.h"
#include "tools/bench/bench_accuracy.h"
#include "tools/bench/bench_real.h"
#include "tools/bench/bench_speed.h"

namespace handeye {

namespace {

std::string Format(const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  return buffer;
}

// A number in a fixed width, "-" when not finite.
std::string Num(double value, const char* format, int width) {
  if (!std::isfinite(value)) return Format("%*s", width, "-");
  return Format(format, value);
}

JsonObject Components(const ErrorComponents& e) {
  JsonObject o;
  o.Add("x_rot_deg", e.x_rot_deg)
      .Add("x_trans_mm", e.x_trans_mm)
      .Add("y_rot_deg", e.y_rot_deg)
      .Add("y_trans_mm", e.y_trans_mm);
  return o;
}

std::string Duration(double us) {
  if (!std::isfinite(us)) return "-";
  if (us < 1e3) return Format("%.1f us", us);
  if (us < 1e6) return Format("%.2f ms", us * 1e-3);
  return Format("%.2f s", us * 1e-6);
}

}  // namespace

std::string AccuracyTable(const std::vector<AccuracyRow>& rows) {
  std::string out;
  for (size_t i = 0; i < rows.size(); ++i) {
    const AccuracyRow& r = rows[i];
    const bool new_block =
        i == 0 || rows[i - 1].setup != r.setup ||
        rows[i - 1].views != r.views ||
        rows[i - 1].pixel_noise != r.pixel_noise ||
        rows[i - 1].robot_error != r.robot_error;
    if (new_block) {
      out += Format(
          "\n%s, %d views, %.2g px, robot error %s (x = %s, y = %s), %d "
          "trials\n",
          SetupName(r.setup), r.views, r.pixel_noise,
          r.robot_error ? "on" : "off", RobotSideName(r.setup),
          WorldSideName(r.setup), r.trials + r.failures);
      out += Format("%-26s %9s %8s %9s %8s | %5s %5s %5s %5s | %6s %5s | "
                    "%9s %8s | %s\n",
                    "rmse", "x deg", "x mm", "y deg", "y mm", "/crlb", "",
                    "", "", "NEES", "cov95", "AX-YB deg", "mm", "fail");
    }
    out += Format("%-26s %s %s %s %s | %s %s %s %s | %s %s | %s %s | %d\n",
                  r.name.c_str(), Num(r.rmse.x_rot_deg, "%9.4f", 9).c_str(),
                  Num(r.rmse.x_trans_mm, "%8.3f", 8).c_str(),
                  Num(r.rmse.y_rot_deg, "%9.4f", 9).c_str(),
                  Num(r.rmse.y_trans_mm, "%8.3f", 8).c_str(),
                  Num(r.crlb_ratio.x_rot_deg, "%5.2f", 5).c_str(),
                  Num(r.crlb_ratio.x_trans_mm, "%5.2f", 5).c_str(),
                  Num(r.crlb_ratio.y_rot_deg, "%5.2f", 5).c_str(),
                  Num(r.crlb_ratio.y_trans_mm, "%5.2f", 5).c_str(),
                  Num(r.nees_mean, "%6.2f", 6).c_str(),
                  Num(r.coverage95, "%5.2f", 5).c_str(),
                  Num(r.residual_rot_deg, "%9.4f", 9).c_str(),
                  Num(r.residual_trans_mm, "%8.3f", 8).c_str(), r.failures);
    if (std::isfinite(r.rmse_vs_identifiable.x_rot_deg)) {
      const ErrorComponents* extra[] = {&r.rmse_vs_identifiable,
                                        &r.identifiable_offset};
      const char* labels[] = {"  vs identifiable truth", "  identifiable-truth"};
      for (int k = 0; k < 2; ++k) {
        out += Format("%-26s %s %s %s %s |", labels[k],
                      Num(extra[k]->x_rot_deg, "%9.4f", 9).c_str(),
                      Num(extra[k]->x_trans_mm, "%8.3f", 8).c_str(),
                      Num(extra[k]->y_rot_deg, "%9.4f", 9).c_str(),
                      Num(extra[k]->y_trans_mm, "%8.3f", 8).c_str());
        // The error against the identifiable truth over crlb_dh.
        const ErrorComponents& q = r.identifiable_crlb_ratio;
        if (k == 0 && std::isfinite(q.x_rot_deg)) {
          out += Format(" %s %s %s %s | %s %s | (/crlb_dh)",
                        Num(q.x_rot_deg, "%5.2f", 5).c_str(),
                        Num(q.x_trans_mm, "%5.2f", 5).c_str(),
                        Num(q.y_rot_deg, "%5.2f", 5).c_str(),
                        Num(q.y_trans_mm, "%5.2f", 5).c_str(),
                        Num(r.nees_vs_identifiable, "%6.2f", 6).c_str(),
                        Num(r.coverage95_vs_identifiable, "%5.2f", 5).c_str());
        }
        out += "\n";
      }
    }
  }
  return out;
}

std::vector<std::string> AccuracyJson(const std::vector<AccuracyRow>& rows) {
  std::vector<std::string> out;
  for (const AccuracyRow& r : rows) {
    JsonObject o;
    o.Add("section", "accuracy")
        .Add("name", r.name)
        .Add("setup", SetupName(r.setup))
        .Add("views", r.views)
        .Add("pixel_noise", r.pixel_noise)
        .Add("robot_error", r.robot_error)
        .Add("trials", r.trials)
        .Add("failures", r.failures)
        .Add("rmse", Components(r.rmse))
        .Add("crlb_ratio", Components(r.crlb_ratio))
        .Add("nees_mean", r.nees_mean)
        .Add("coverage95", r.coverage95)
        .Add("axyb_residual_rot_deg", r.residual_rot_deg)
        .Add("axyb_residual_trans_mm", r.residual_trans_mm);
    if (std::isfinite(r.rmse_vs_identifiable.x_rot_deg)) {
      o.Add("rmse_vs_identifiable", Components(r.rmse_vs_identifiable))
          .Add("identifiable_offset", Components(r.identifiable_offset))
          .Add("identifiable_crlb_dh_ratio",
               Components(r.identifiable_crlb_ratio))
          .Add("nees_vs_identifiable", r.nees_vs_identifiable)
          .Add("coverage95_vs_identifiable", r.coverage95_vs_identifiable);
    }
    out.push_back(o.Str());
  }
  return out;
}

std::string SpeedTable(const std::vector<SpeedRow>& rows) {
  // Solvers: one line per method, one column per n, with the speed-up over
  // OpenCV SHAH; then the refinement by views; then the rest.
  std::vector<int> sizes;
  std::vector<std::string> solver_names, refine_names;
  std::map<std::string, std::map<int, const SpeedRow*>> by_name;
  std::vector<int> views;
  std::string rest;
  for (const SpeedRow& r : rows) {
    const bool solver = r.size_key == "n";
    const bool refine = r.name.rfind("refine/", 0) == 0 || r.name == "covariance";
    std::vector<std::string>* names = solver ? &solver_names
                                      : refine ? &refine_names
                                               : nullptr;
    if (names == nullptr) {
      rest += Format("%-24s %s median (min %s, max %s, %d runs)%s\n",
                     r.name.c_str(), Duration(r.median_us).c_str(),
                     Duration(r.min_us).c_str(), Duration(r.max_us).c_str(),
                     r.repeats,
                     r.size_key.empty()
                         ? ", 1600x1200"
                         : Format(", %d views", r.size).c_str());
      continue;
    }
    std::vector<int>* keys = solver ? &sizes : &views;
    if (std::find(keys->begin(), keys->end(), r.size) == keys->end()) {
      keys->push_back(r.size);
    }
    if (by_name.count(r.name) == 0) names->push_back(r.name);
    by_name[r.name][r.size] = &r;
  }
  std::string out;
  if (!solver_names.empty()) {
    out += "\nclosed forms and OpenCV (median wall time; in brackets OpenCV "
           "SHAH's median over this one)\n";
    out += Format("%-24s", "method");
    for (int n : sizes) out += Format(" %20s", Format("n = %d", n).c_str());
    out += "\n";
    for (const std::string& name : solver_names) {
      out += Format("%-24s", name.c_str());
      for (int n : sizes) {
        const auto it = by_name[name].find(n);
        if (it == by_name[name].end()) {
          out += Format(" %20s", "-");
          continue;
        }
        out += Format(" %20s",
                      Format("%s (%.2fx)", Duration(it->second->median_us).c_str(),
                             it->second->speedup_vs_opencv_shah)
                          .c_str());
      }
      out += "\n";
    }
  }
  if (!refine_names.empty()) {
    out += "\nrefinement (eye_in_hand, 0.3 px, from dq_two_step; median, "
           "[min, max])\n";
    out += Format("%-24s", "case");
    for (int v : views) out += Format(" %28s", Format("%d views", v).c_str());
    out += "\n";
    for (const std::string& name : refine_names) {
      out += Format("%-24s", name.c_str());
      for (int v : views) {
        const auto it = by_name[name].find(v);
        if (it == by_name[name].end()) {
          out += Format(" %28s", "-");
          continue;
        }
        const SpeedRow& r = *it->second;
        out += Format(" %28s",
                      Format("%s [%s, %s]", Duration(r.median_us).c_str(),
                             Duration(r.min_us).c_str(),
                             Duration(r.max_us).c_str())
                          .c_str());
      }
      out += "\n";
    }
  }
  if (!rest.empty()) out += "\n" + rest;
  return out;
}

std::vector<std::string> SpeedJson(const std::vector<SpeedRow>& rows) {
  std::vector<std::string> out;
  for (const SpeedRow& r : rows) {
    JsonObject o;
    o.Add("section", "speed").Add("name", r.name);
    if (!r.size_key.empty()) o.Add(r.size_key, r.size);
    o.Add("median_us", r.median_us)
        .Add("min_us", r.min_us)
        .Add("max_us", r.max_us)
        .Add("repeats", r.repeats);
    if (std::isfinite(r.speedup_vs_opencv_shah)) {
      o.Add("speedup_vs_opencv_shah", r.speedup_vs_opencv_shah);
    }
    out.push_back(o.Str());
  }
  return out;
}

namespace {

// The noise models of one dataset (rows[begin, end)): held-out RMS, its
// ratio to the pixel-only fit's and to the best OpenCV solver's, and
// std / jackknife.
std::string NoiseModelTable(const std::vector<RealRow>& rows, size_t begin,
                            size_t end) {
  double none = NAN, opencv = NAN;
  bool any = false;
  for (size_t i = begin; i < end; ++i) {
    const RealRow& r = rows[i];
    if (r.name == "noise_model/none") none = r.loo_rms_px;
    if (r.name.rfind("opencv/", 0) == 0 && std::isfinite(r.loo_rms_px)) {
      opencv = std::isfinite(opencv) ? std::min(opencv, r.loo_rms_px)
                                     : r.loo_rms_px;
    }
    any |= r.name.rfind("noise_model/", 0) == 0;
  }
  if (!any) return "";
  std::string out = Format(
      "noise models, every fold refitted: %-8s %14s %8s %8s %9s %9s\n",
      "model", "leave-one-out", "/ none", "/ opencv", "std/jk", "min");
  for (size_t i = begin; i < end; ++i) {
    const RealRow& r = rows[i];
    if (r.name.rfind("noise_model/", 0) != 0) continue;
    std::string model = r.name.substr(12);
    if (!r.chosen.empty() && r.chosen != model) model += "->" + r.chosen;
    out += Format("%36s%-10s %14s %8s %8s %9s %9s\n", "", model.c_str(),
                  Num(r.loo_rms_px, "%14.3f", 14).c_str(),
                  Num(r.loo_rms_px / none, "%8.3f", 8).c_str(),
                  Num(r.loo_rms_px / opencv, "%8.3f", 8).c_str(),
                  Num(r.std_over_jackknife, "%9.2f", 9).c_str(),
                  Num(r.min_std_over_jackknife, "%9.2f", 9).c_str());
  }
  return out;
}

}  // namespace

std::string RealTable(const std::vector<RealRow>& rows) {
  std::string out;
  size_t begin = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    const RealRow& r = rows[i];
    if (i == 0 || rows[i - 1].dataset != r.dataset) {
      if (i > 0) out += NoiseModelTable(rows, begin, i);
      begin = i;
      out += Format("\n%s (%s, %d views): reprojection RMS, px\n",
                    r.dataset.c_str(), r.setup.c_str(), r.views);
      out += Format("%-26s %14s %10s %6s\n", "method", "leave-one-out",
                    "all views", "folds");
    }
    if (r.name.rfind("noise_model/", 0) == 0) continue;
    out += Format("%-26s %14s %10s %6d\n", r.name.c_str(),
                  Num(r.loo_rms_px, "%14.3f", 14).c_str(),
                  Num(r.fit_rms_px, "%10.3f", 10).c_str(), r.folds);
  }
  if (!rows.empty()) out += NoiseModelTable(rows, begin, rows.size());
  return out;
}

std::vector<std::string> RealJson(const std::vector<RealRow>& rows) {
  std::vector<std::string> out;
  for (const RealRow& r : rows) {
    JsonObject o;
    o.Add("section", "real")
        .Add("name", r.name)
        .Add("dataset", r.dataset)
        .Add("setup", r.setup)
        .Add("views", r.views)
        .Add("folds", r.folds)
        .Add("loo_rms_px", r.loo_rms_px)
        .Add("fit_rms_px", r.fit_rms_px);
    if (r.name.rfind("noise_model/", 0) == 0) {
      o.Add("std_over_jackknife", r.std_over_jackknife)
          .Add("min_std_over_jackknife", r.min_std_over_jackknife)
          .Add("chosen", r.chosen);
    }
    out.push_back(o.Str());
  }
  return out;
}

}  // namespace handeye
