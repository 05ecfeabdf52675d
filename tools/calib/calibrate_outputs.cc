#include "tools/calib/calibrate_outputs.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <utility>
#include <vector>

#include "core/rotation.h"
#include "core/statistics.h"
#include "io/formats/dataset_io.h"
#include "io/vision/image_store.h"
#include "io/vision/overlay.h"
#include "tools/calib/leave_one_out.h"

namespace handeye {
namespace {

// The std of uncertainty row `name`, or NaN when there is none.
double StdOf(const CalibrationResult& result, const std::string& name) {
  if (result.uncertainty.has_value()) {
    for (const ResultParameter& p : result.uncertainty->parameters) {
      if (p.name == name) return p.stddev;
    }
  }
  return std::nan("");
}

}  // namespace

std::string FormatWithStd(const CalibrationResult& result,
                          const std::string& name,
                          const Rigid3d& transform) {
  const Eigen::Vector3d mm = 1e3 * transform.translation;
  const Eigen::Vector3d deg = LogSO3(transform.RotationMatrix()) * kRadToDeg;
  std::string text = "t = [";
  const char* const axes[3] = {"x", "y", "z"};
  char buffer[64];
  for (int i = 0; i < 3; ++i) {
    const double s = StdOf(result, name + ".t" + axes[i]);
    std::snprintf(buffer, sizeof(buffer), std::isnan(s) ? "%s%.3f" : "%s%.3f ± %.3f",
                  i > 0 ? ", " : "", mm[i], s);
    text += buffer;
  }
  text += "] mm, rotvec = [";
  for (int i = 0; i < 3; ++i) {
    const double s = StdOf(result, name + ".r" + axes[i]);
    std::snprintf(buffer, sizeof(buffer), std::isnan(s) ? "%s%.4f" : "%s%.4f ± %.4f",
                  i > 0 ? ", " : "", deg[i], s);
    text += buffer;
  }
  return text + "] deg";
}

std::string OverlayFileName(const std::string& id) {
  std::string name = id.empty() ? std::string("_") : id;
  for (char& c : name) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '.' ||
                    c == '-' || c == '_';
    if (!ok) c = '_';
  }
  if (name == "." || name == "..") name = "_" + name;
  return name;
}

int WriteOverlays(const Dataset& dataset,
                  const std::string& dataset_path,
                  const ReportData& report,
                  const std::string& out_dir,
                  std::vector<std::string>* warnings,
                  std::string* dir_path, const ImageStore* images) {
  const std::filesystem::path dir = std::filesystem::path(out_dir) / "overlays";
  if (dir_path != nullptr) *dir_path = dir.string();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    warnings->push_back("cannot create " + dir.string() + ": " +
                        ec.message());
    return 0;
  }
  int written = 0;
  double factor = 0.0;
  for (const Sample& sample : dataset.samples) {
    if (sample.image.empty()) continue;
    std::vector<CornerResidual> corners;
    for (const CornerResidual& c : report.corners) {
      if (c.sample_id == sample.id) corners.push_back(c);
    }
    if (corners.empty()) continue;
    std::string error;
    const std::string out_path =
        (dir / (OverlayFileName(sample.id) + ".png")).string();
    const cv::Mat kept =
        images != nullptr ? images->Find(sample.id) : cv::Mat();
    const bool ok =
        kept.empty()
            ? WriteResidualOverlay(
                  ResolveDatasetPath(dataset_path, sample.image), sample.id,
                  corners, OverlayOptions(), out_path, &factor, &error)
            : WriteResidualOverlay(kept, sample.id, corners, OverlayOptions(),
                                   out_path, &factor, &error);
    if (!ok) {
      warnings->push_back("overlay of sample \"" + sample.id + "\": " + error);
      continue;
    }
    ++written;
  }
  return written;
}

bool IsPoseOnly(const Dataset& used) {
  for (const Sample& s : used.samples) {
    if (!s.corners.empty() || !s.views.empty()) return false;
  }
  return !used.samples.empty();
}

std::string ResidualText(const Dataset& used, const ChainEstimate& chain,
                         double rms_px,
                         const std::vector<RejectedView>& rejected) {
  double rot = 0.0, trans = 0.0;
  int n = 0;
  if (IsPoseOnly(used)) {
    for (const Sample& s : used.samples) {
      if (std::any_of(rejected.begin(), rejected.end(),
                      [&](const RejectedView& v) {
                        return v.sample_id == s.id;
                      })) {
        continue;
      }
      double r = 0.0, t = 0.0;
      if (!HeldOutPoseResidual(used, s, chain, &r, &t)) continue;
      rot += r * r;
      trans += t * t;
      ++n;
    }
  }
  char text[64];
  if (n == 0) {
    std::snprintf(text, sizeof(text), "%.3f", rms_px);
  } else {
    std::snprintf(text, sizeof(text), "%.3f deg / %.2f mm",
                  std::sqrt(rot / n), std::sqrt(trans / n));
  }
  return text;
}

// "rot_err deg / trans_err mm" of an estimate against the truth.
std::string FormatError(const Rigid3d& estimate, const Rigid3d& truth) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%8.4f deg %8.3f mm",
                RotationDistance(estimate.RotationMatrix(),
                                 truth.RotationMatrix()) *
                    kRadToDeg,
                1e3 * (estimate.translation - truth.translation).norm());
  return buffer;
}

Uncertainty ToUncertainty(const RefineSummary& summary,
                          const CovarianceReport& report) {
  Uncertainty u;
  u.sigma_px = summary.sigma_px;
  for (const auto& p : report.parameters) {
    u.parameters.push_back({p.name, p.value, p.std, p.unit});
  }
  u.covariance_labels = report.labels;
  u.covariance = report.covariance;
  for (const auto& f : summary.fixed) u.fixed.push_back({f.name, f.reason});
  return u;
}

// Without the refinement, the residual statistics of the result come from
// the closed form's per-corner residuals (the report's corners); median and
// p95 are core/statistics.h's.
void FillClosedFormResiduals(const ReportData& report, Residuals* residuals) {
  std::map<std::string, std::pair<double, int>> per_view;  // sum |r|^2, count
  std::vector<double> norms;
  for (const CornerResidual& c : report.corners) {
    const double n2 = c.du * c.du + c.dv * c.dv;
    per_view[c.sample_id].first += n2;
    ++per_view[c.sample_id].second;
    if (c.kept) norms.push_back(std::sqrt(n2));
  }
  for (ResultSampleResidual& s : residuals->samples) {
    const auto it = per_view.find(s.id);
    if (it != per_view.end() && it->second.second > 0) {
      s.rms_px = std::sqrt(it->second.first / it->second.second);
    }
  }
  if (norms.empty()) return;
  residuals->median_px = Median(norms);
  residuals->p95_px = Quantile(norms, 0.95);
}

}  // namespace handeye
