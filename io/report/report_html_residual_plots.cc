// The residual plots of the QA report: per-view RMS bars, the corners over
// the image frame, and the residual histogram against the Rayleigh
// distribution.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/statistics.h"
#include "io/report/internal/report_html_plots.h"
#include "io/report/internal/report_html_util.h"
#include "io/report/internal/report_svg.h"

namespace handeye {
namespace report_html {
namespace {

constexpr char kUsedColour[] = "#3b6fb6";
constexpr char kRejectedColour[] = "#e08214";
constexpr char kAsideColour[] = "#9e9e9e";
constexpr char kLineColour[] = "#b2182b";

std::string Rect(double x,
                 double y,
                 double w,
                 double h,
                 const std::string& fill,
                 const std::string& extra = "") {
  return "<rect x=\"" + Coord(x) + "\" y=\"" + Coord(y) + "\" width=\"" +
         Coord(std::max(0.0, w)) + "\" height=\"" + Coord(std::max(0.0, h)) +
         "\" fill=\"" + fill + "\"" + (extra.empty() ? "" : " " + extra) + "/>";
}

std::string DashedSwatch(const std::string& colour) {
  return "<line x1=\"0\" y1=\"-5\" x2=\"14\" y2=\"-5\" stroke=\"" + colour +
         "\" stroke-width=\"2\" stroke-dasharray=\"4 2\"/>";
}

double Magnitude(const CornerResidual& c) { return std::hypot(c.du, c.dv); }

}  // namespace

std::string PerViewRmsFigure(const Residuals& residuals) {
  const std::vector<ResultSampleResidual>& samples = residuals.samples;
  if (samples.empty()) {
    return NotAvailable("the result lists no per-view residuals");
  }
  // Pose-only samples have no reprojection: their residual is an angle and
  // a length (the leave-one-out table and result.yaml give each pair's).
  PoseResidualRms rms;
  if (PoseOnlyResidualRms(samples, &rms)) {
    char text[160];
    std::snprintf(text, sizeof(text),
                  "per-view reprojection RMS: pose-only samples (no corners); "
                  "the pose residual RMS of the %d used pairs is %.3f deg and "
                  "%.2f mm",
                  rms.used, rms.rot_deg, rms.trans_mm);
    return NotAvailable(text);
  }
  const int n = static_cast<int>(samples.size());
  double max_rms = residuals.rms_px, max_used = residuals.rms_px;
  for (const ResultSampleResidual& s : samples) {
    if (!std::isfinite(s.rms_px)) continue;
    max_rms = std::max(max_rms, s.rms_px);
    if (s.status == "used") max_used = std::max(max_used, s.rms_px);
  }
  const double y_max = BarAxisMax(max_rms, max_used);
  int cut = 0;
  std::vector<std::string> ids;
  for (const ResultSampleResidual& s : samples) ids.push_back(s.id);
  double label_room = 0.0;
  SvgPlot plot = PerViewPlot(ids, y_max, "reprojection RMS (px)", &label_room);
  const double slot = (plot.right() - plot.left()) / n;
  const int label_every = PerViewLabelEvery(n);
  int used = 0, rejected = 0, aside = 0;
  for (int i = 0; i < n; ++i) {
    const ResultSampleResidual& s = samples[i];
    const bool is_used = s.status == "used";
    const bool is_rejected = s.status == "rejected";
    used += is_used ? 1 : 0;
    rejected += is_rejected ? 1 : 0;
    aside += (!is_used && !is_rejected) ? 1 : 0;
    const std::string colour = is_used       ? kUsedColour
                               : is_rejected ? kRejectedColour
                                             : kAsideColour;
    const double x0 = plot.X(i) + 0.15 * slot;
    const double w = 0.7 * slot;
    const double v = std::isfinite(s.rms_px) ? std::min(s.rms_px, y_max) : 0.0;
    std::string title = s.id + ": " + Px(s.rms_px) + " px, " +
                        std::to_string(s.corners) + " corners, " + s.status;
    if (!s.reason.empty()) title += " (" + s.reason + ")";
    plot.Add(Rect(x0, plot.Y(v), w, plot.Y(0) - plot.Y(v), colour) + "<title>" +
             Escape(title) + "</title>");
    if (s.rms_px > y_max) {
      plot.CutBarLabel(x0 + 0.5 * w, w, Px(s.rms_px));
      ++cut;
    }
    if (!is_used && !(s.rms_px > 0.0)) {
      // No residual to draw (e.g. nothing detected): say so at the base.
      plot.Text(x0 + 0.5 * w,
                plot.Y(0) - 4,
                "n/a",
                "text-anchor=\"middle\" class=\"tick\"");
    }
    if (i % label_every == 0) ViewIdLabel(&plot, x0 + 0.5 * w, s.id);
  }
  ViewAxisTitle(&plot, label_room, "view id");
  const double y_line = plot.Y(std::min(residuals.rms_px, y_max));
  plot.Add("<line x1=\"" + Coord(plot.left()) + "\" y1=\"" + Coord(y_line) +
           "\" x2=\"" + Coord(plot.right()) + "\" y2=\"" + Coord(y_line) +
           "\" stroke=\"" + kLineColour +
           "\" stroke-width=\"2\" stroke-dasharray=\"6 3\"/>");
  plot.Frame();
  plot.LegendEntry(plot.left() + 10,
                   24,
                   Swatch(kUsedColour),
                   "used (" + std::to_string(used) + ")");
  plot.LegendEntry(plot.left() + 130,
                   24,
                   Swatch(kRejectedColour),
                   "rejected (" + std::to_string(rejected) + ")");
  plot.LegendEntry(plot.left() + 270,
                   24,
                   Swatch(kAsideColour),
                   "set aside, other (" + std::to_string(aside) + ")");
  plot.LegendEntry(plot.left() + 450,
                   24,
                   DashedSwatch(kLineColour),
                   "overall RMS " + Px(residuals.rms_px) + " px");
  return Figure(
      plot.Svg("per-view reprojection RMS"),
      "Reprojection RMS of each view in pixels (one bar per view, in file "
      "order). Blue: used in the final fit; orange: rejected as an outlier; "
      "grey: set aside for another reason (n/a: a view without "
      "residuals). The dashed line is the overall per-corner RMS of the used "
      "views, " +
          Px(residuals.rms_px) +
          " px. A used bar far above the line points at a view whose robot "
          "pose or detection is off; hover a bar for its reason." +
          (cut > 0
               ? " " + std::to_string(cut) + " bar" +
                     (cut == 1 ? " rises" : "s rise") + " above " + Px(y_max) +
                     " px: cut at the top, with the value written on it."
               : std::string()));
}

std::string CoverageFigure(const std::vector<CornerResidual>& corners,
                           int width,
                           int height) {
  if (corners.empty()) {
    return NotAvailable("the report carries no per-corner residuals");
  }
  if (width <= 0 || height <= 0) {
    return NotAvailable("the camera's image size is not known");
  }
  const double scale = std::min(700.0 / width, 520.0 / height);
  const double left = 70, right = 170, top = 64, bottom = 20;
  SvgPlot plot(left + scale * width + right,
               top + scale * height + bottom,
               left,
               right,
               top,
               bottom);
  // Pixel centres run from 0 to width - 1; the image's edges are at -0.5.
  plot.SetXRange(-0.5, width - 0.5);
  plot.SetYRange(-0.5, height - 0.5, /*downwards=*/true);
  plot.Add(Rect(plot.left(),
                plot.top(),
                plot.right() - plot.left(),
                plot.bottom() - plot.top(),
                "#f2f2f2"));
  std::vector<double> kept_magnitudes;
  int rejected = 0;
  for (const CornerResidual& c : corners) {
    if (c.kept) kept_magnitudes.push_back(Magnitude(c));
    rejected += c.kept ? 0 : 1;
  }
  const double c_max =
      NiceUpper(std::max(1e-3, Quantile(kept_magnitudes, 0.99)), 5);
  // Small residuals first, so the large ones are drawn on top.
  std::vector<const CornerResidual*> order;
  for (const CornerResidual& c : corners) order.push_back(&c);
  std::stable_sort(order.begin(),
                   order.end(),
                   [](const CornerResidual* a, const CornerResidual* b) {
                     if (a->kept != b->kept) return a->kept;
                     return Magnitude(*a) < Magnitude(*b);
                   });
  for (const CornerResidual* c : order) {
    const double x = plot.X(c->u), y = plot.Y(c->v);
    if (c->kept) {
      plot.Add("<circle cx=\"" + Coord(x) + "\" cy=\"" + Coord(y) +
               "\" r=\"2.6\" fill=\"" +
               SequentialColour(Magnitude(*c) / c_max) + "\"/>");
    } else {
      plot.Add("<path d=\"M" + Coord(x - 4) + " " + Coord(y - 4) + "L" +
               Coord(x + 4) + " " + Coord(y + 4) + "M" + Coord(x - 4) + " " +
               Coord(y + 4) + "L" + Coord(x + 4) + " " + Coord(y - 4) +
               "\" stroke=\"#d7191c\" stroke-width=\"1.6\"/>");
    }
  }
  plot.Frame();
  plot.XAxis("u (px)", NiceTicks(0, width, 8), /*at_top=*/true);
  plot.YAxis("v (px)", NiceTicks(0, height, 6), /*grid=*/false);
  const double bar_x = plot.right() + 30;
  const double bar_h = std::min(220.0, plot.bottom() - plot.top() - 60);
  plot.ColourBar(bar_x,
                 plot.top() + 24,
                 16,
                 bar_h,
                 0,
                 c_max,
                 NiceTicks(0, c_max, 5),
                 SequentialColour,
                 "|residual| (px)");
  plot.LegendEntry(bar_x - 4,
                   plot.top() + bar_h + 60,
                   "<path d=\"M3 -9L11 -1M3 -1L11 -9\" stroke=\"#d7191c\" "
                   "stroke-width=\"1.6\"/>",
                   "rejected");
  const int kept = static_cast<int>(kept_magnitudes.size());
  return Figure(
      plot.Svg("corner residuals over the image"),
      "Every corner at its observed position in the " + std::to_string(width) +
          " × " + std::to_string(height) +
          " px image (u right, v down; the grey rectangle is the whole "
          "image), coloured by the magnitude of its residual (observed − "
          "predicted, px; scale on the right, clipped at " +
          Px(c_max) + " px). " + std::to_string(kept) + " kept corners, " +
          std::to_string(rejected) +
          " rejected (red crosses). Empty regions were never seen by the "
          "views, so the intrinsics and the answer are less constrained "
          "there; a patch of bright dots shows a systematic error such as "
          "unmodelled distortion.");
}

std::string HistogramFigure(const std::vector<CornerResidual>& corners,
                            double sigma_px,
                            const std::string& sigma_source) {
  std::vector<double> m;
  for (const CornerResidual& c : corners) {
    if (c.kept) m.push_back(Magnitude(c));
  }
  if (m.empty()) {
    return NotAvailable("the report carries no kept per-corner residuals");
  }
  const bool has_sigma = sigma_px > 0.0 && std::isfinite(sigma_px);
  const double x_max = NiceUpper(
      std::max({has_sigma ? 4.0 * sigma_px : 0.0, Quantile(m, 0.995), 1e-3}),
      10);
  const double bin = NiceCeil(x_max / 30.0);
  const int bins = std::max(1, static_cast<int>(std::ceil(x_max / bin - 1e-9)));
  std::vector<int> counts(bins, 0);
  int beyond = 0;
  for (double v : m) {
    const int b = static_cast<int>(std::floor(v / bin));
    if (b >= bins) {
      ++beyond;
    } else {
      ++counts[std::max(0, b)];
    }
  }
  const double n = static_cast<double>(m.size());
  // Rayleigh density r / s^2 exp(-r^2 / 2 s^2), times n and the bin width:
  // the expected count per bin.
  auto expected = [&](double r) {
    const double s2 = sigma_px * sigma_px;
    return n * bin * r / s2 * std::exp(-0.5 * r * r / s2);
  };
  double y_top = *std::max_element(counts.begin(), counts.end());
  if (has_sigma) y_top = std::max(y_top, expected(sigma_px));
  const double y_max = NiceUpper(1.1 * std::max(1.0, y_top), 6);
  SvgPlot plot(1000, 360, 80, 20, 40, 56);
  plot.SetXRange(0, bins * bin);
  plot.SetYRange(0, y_max);
  plot.YAxis("corners per bin", NiceTicks(0, y_max, 6));
  for (int b = 0; b < bins; ++b) {
    const double x0 = plot.X(b * bin), x1 = plot.X((b + 1) * bin);
    plot.Add(Rect(x0 + 0.5,
                  plot.Y(counts[b]),
                  x1 - x0 - 1.0,
                  plot.Y(0) - plot.Y(counts[b]),
                  "#8fb3de",
                  "stroke=\"#3b6fb6\" stroke-width=\"0.6\""));
  }
  if (has_sigma) {
    std::string d;
    for (int i = 0; i <= 200; ++i) {
      const double r = bins * bin * i / 200.0;
      d += (i == 0 ? "M" : "L") + Coord(plot.X(r)) + " " +
           Coord(plot.Y(std::min(expected(r), y_max)));
    }
    plot.Add("<path d=\"" + d + "\" fill=\"none\" stroke=\"" + kLineColour +
             "\" stroke-width=\"2.2\"/>");
  }
  plot.Frame();
  plot.XAxis("residual magnitude |r| = √(du² + dv²) (px)",
             NiceTicks(0, bins * bin, 10));
  plot.LegendEntry(plot.left() + 10,
                   24,
                   Swatch("#8fb3de"),
                   "kept corners (" + std::to_string(m.size()) + ")");
  if (has_sigma) {
    plot.LegendEntry(plot.left() + 200,
                     24,
                     "<line x1=\"0\" y1=\"-5\" x2=\"14\" y2=\"-5\" stroke=\"" +
                         std::string(kLineColour) + "\" stroke-width=\"2\"/>",
                     "expected: Rayleigh, σ = " + Px(sigma_px) + " px");
  }
  std::string caption = "Histogram of the residual magnitude of the " +
                        std::to_string(m.size()) + " kept corners (bins of " +
                        General(bin, 3) + " px). ";
  if (has_sigma) {
    caption +=
        "The red curve is the count expected if each image axis carried "
        "independent Gaussian noise of σ = " +
        Px(sigma_px) + " px (" + Escape(sigma_source) +
        "): a Rayleigh distribution scaled to the count. Bars above the "
        "curve in the right tail mean outliers or a model error; a histogram "
        "shifted right of the curve means the noise is larger than σ.";
  } else {
    caption += "No expected curve: σ is not known.";
  }
  if (beyond > 0) {
    caption += " " + std::to_string(beyond) + " corner" +
               (beyond == 1 ? " lies" : "s lie") + " beyond " + Px(bins * bin) +
               " px, to the right of the axis.";
  }
  return Figure(plot.Svg("residual histogram"), caption);
}

}  // namespace report_html
}  // namespace handeye
