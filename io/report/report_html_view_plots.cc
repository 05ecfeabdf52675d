// The per-view bar plots of the QA report beyond the residuals:
// leave-one-view-out (closed form and refined side by side) and the
// per-view corrections of the robot measurement.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/statistics.h"
#include "io/report/internal/report_html_plots.h"
#include "io/report/internal/report_html_util.h"
#include "io/report/internal/report_svg.h"

namespace handeye {
namespace report_html {
namespace {

constexpr char kClosedFormColour[] = "#e08214";
constexpr char kRefinedColour[] = "#3b6fb6";
constexpr char kCorrectionColour[] = "#5e8c31";

// One bar per view, a dashed line at the median, bars far above it cut.
// Returns the <svg>; *cut counts the cut bars.
std::string ViewBars(const std::vector<std::string>& ids,
                     const std::vector<double>& values,
                     double width,
                     const std::string& y_title,
                     const std::string& unit,
                     int decimals,
                     double expected,
                     int* cut) {
  const int n = static_cast<int>(values.size());
  double largest = 0.0;
  for (double v : values) {
    if (std::isfinite(v)) largest = std::max(largest, v);
  }
  const double median = Median(values);
  const double y_max =
      std::max(BarAxisMax(largest, 2.0 * median), 1.25 * expected);
  const double label_room = RotatedLabelRoom(ids, 14);
  SvgPlot plot(width, 260 + label_room, 80, 16, 34, label_room + 30);
  plot.SetXRange(0, n);
  plot.SetYRange(0, y_max);
  plot.YAxis(y_title, NiceTicks(0, y_max, 5));
  const double slot = (plot.right() - plot.left()) / n;
  const int label_every =
      std::max(1, static_cast<int>(std::ceil(n / (width / 20.0))));
  for (int i = 0; i < n; ++i) {
    const double x0 = plot.X(i) + 0.15 * slot, w = 0.7 * slot;
    const double v = std::isfinite(values[i]) ? values[i] : 0.0;
    const double c = std::min(std::max(0.0, v), y_max);
    plot.Add("<rect x=\"" + Coord(x0) + "\" y=\"" + Coord(plot.Y(c)) +
             "\" width=\"" + Coord(w) + "\" height=\"" +
             Coord(plot.Y(0) - plot.Y(c)) + "\" fill=\"" + kCorrectionColour +
             "\"><title>" +
             Escape(ids[i] + ": " + Fixed(v, decimals) + " " + unit) +
             "</title></rect>");
    if (v > y_max) {
      plot.CutBarLabel(x0 + 0.5 * w, w, Fixed(v, decimals));
      ++*cut;
    }
    if (i % label_every == 0) ViewIdLabel(&plot, x0 + 0.5 * w, ids[i]);
  }
  const double y_line = plot.Y(std::min(median, y_max));
  plot.Add("<line x1=\"" + Coord(plot.left()) + "\" y1=\"" + Coord(y_line) +
           "\" x2=\"" + Coord(plot.right()) + "\" y2=\"" + Coord(y_line) +
           "\" stroke=\"#b2182b\" stroke-width=\"1.5\" "
           "stroke-dasharray=\"6 3\"/>");
  plot.Text(plot.right() - 4,
            y_line - 5,
            "median " + Fixed(median, decimals) + " " + unit,
            "text-anchor=\"end\" class=\"legend halo\"");
  if (expected > 0.0) {
    // The size of a correction under the estimated robot error.
    const double y_expected = plot.Y(expected);
    plot.Add("<line x1=\"" + Coord(plot.left()) + "\" y1=\"" +
             Coord(y_expected) + "\" x2=\"" + Coord(plot.right()) +
             "\" y2=\"" + Coord(y_expected) +
             "\" stroke=\"#404040\" stroke-width=\"1.5\"/>");
    plot.Text(plot.left() + 4, y_expected - 5,
              "√3 σ " + Fixed(expected, decimals) + " " + unit,
              "class=\"legend halo\"");
  }
  ViewAxisTitle(&plot, label_room, "view id");
  plot.Frame();
  return plot.Svg(y_title + " per view");
}

}  // namespace

std::string LeaveOneOutFigure(const std::vector<LeaveOneOutRow>& rows,
                              bool robot_poses) {
  const std::string unit = robot_poses ? "robot-pose" : "view";
  if (rows.empty()) {
    return NotAvailable("leave-one-" + unit + "-out was not computed");
  }
  const int n = static_cast<int>(rows.size());
  bool any_refined = false;
  double y_top = 0.0, sum_cf = 0.0, sum_ref = 0.0;
  int count_ref = 0;
  std::vector<double> values;
  for (const LeaveOneOutRow& r : rows) {
    if (std::isfinite(r.closed_form_rms_px)) {
      y_top = std::max(y_top, r.closed_form_rms_px);
      values.push_back(r.closed_form_rms_px);
    }
    sum_cf += r.closed_form_rms_px;
    if (r.refined_rms_px >= 0.0 && std::isfinite(r.refined_rms_px)) {
      any_refined = true;
      y_top = std::max(y_top, r.refined_rms_px);
      values.push_back(r.refined_rms_px);
      sum_ref += r.refined_rms_px;
      ++count_ref;
    }
  }
  // A view held out that the others predict very badly must not flatten
  // every other bar: the axis follows twice the median, larger bars are cut.
  const double median = Median(values);
  const double y_max = BarAxisMax(y_top, 2.0 * median);
  int cut = 0;
  std::vector<std::string> ids;
  for (const LeaveOneOutRow& r : rows) ids.push_back(r.id);
  double label_room = 0.0;
  SvgPlot plot = PerViewPlot(ids, y_max, "held-out RMS (px)", &label_room);
  const double slot = (plot.right() - plot.left()) / n;
  const int label_every = PerViewLabelEvery(n);
  auto bar = [&](double x,
                 double w,
                 double v,
                 const char* colour,
                 const std::string& title) {
    const double c = std::min(std::max(0.0, v), y_max);
    plot.Add("<rect x=\"" + Coord(x) + "\" y=\"" + Coord(plot.Y(c)) +
             "\" width=\"" + Coord(w) + "\" height=\"" +
             Coord(plot.Y(0) - plot.Y(c)) + "\" fill=\"" + colour +
             "\"><title>" + Escape(title) + "</title></rect>");
    if (v > y_max) {
      plot.CutBarLabel(x + 0.5 * w, w, Fixed(v, 1));
      ++cut;
    }
  };
  for (int i = 0; i < n; ++i) {
    const LeaveOneOutRow& r = rows[i];
    const double x0 = plot.X(i) + 0.12 * slot;
    const double w = any_refined ? 0.38 * slot : 0.76 * slot;
    bar(x0,
        w,
        r.closed_form_rms_px,
        kClosedFormColour,
        r.id + ", closed form: " + Px(r.closed_form_rms_px) + " px");
    if (r.refined_rms_px >= 0.0) {
      bar(x0 + w,
          w,
          r.refined_rms_px,
          kRefinedColour,
          r.id + ", refined: " + Px(r.refined_rms_px) + " px");
    }
    if (i % label_every == 0) ViewIdLabel(&plot, plot.X(i + 0.5), r.id);
  }
  ViewAxisTitle(&plot, label_room,
                robot_poses ? "held-out robot pose / camera" : "held-out view id");
  plot.Frame();
  plot.LegendEntry(plot.left() + 10,
                   24,
                   Swatch(kClosedFormColour),
                   "closed form (mean " + Px(sum_cf / n) + " px)");
  std::string caption =
      robot_poses
          ? "Reprojection RMS in pixels of each camera's view of a robot "
            "pose (sample) when the calibration is solved without that robot "
            "pose, every camera's view of it held out together, and then "
            "predicts it: the closed form (orange)"
          : "Reprojection RMS in pixels of each used view when the "
            "calibration is solved without it and then predicts it: the "
            "closed form (orange)";
  if (any_refined) {
    plot.LegendEntry(plot.left() + 260,
                     24,
                     Swatch(kRefinedColour),
                     "refined (mean " + Px(sum_ref / count_ref) + " px)");
    caption += " and the refinement (blue) side by side";
  } else {
    caption += " (the refinement was off)";
  }
  caption += robot_poses
                 ? ". A robot pose that stands far above the others is poorly "
                   "predicted by the rest of the data: a suspect robot pose, "
                   "or one that alone excites a direction."
                 : ". A view that stands far above the others is poorly "
                   "predicted by the rest of the data: a suspect view, or one "
                   "that alone excites a direction.";
  if (cut > 0) {
    caption += " " + std::to_string(cut) + " bar" +
               (cut == 1 ? " rises" : "s rise") + " above " + Px(y_max) +
               " px: cut at the top, with the value written on it.";
  }
  return Figure(plot.Svg("leave-one-" + unit + "-out RMS"), caption);
}

std::string CorrectionsFigure(const std::vector<ViewCorrection>& corrections,
                              double expected_rotation_deg,
                              double expected_translation_mm) {
  if (corrections.empty()) {
    return NotAvailable("no per-view corrections of the robot measurement");
  }
  std::vector<std::string> ids;
  std::vector<double> rotation, translation;
  for (const ViewCorrection& c : corrections) {
    ids.push_back(c.id);
    rotation.push_back(c.rotation_deg);
    translation.push_back(c.translation_mm);
  }
  int cut = 0;
  const std::string svgs =
      "<div class=\"panels\">\n" +
      ViewBars(ids, rotation, 540, "rotation correction (deg)", "deg", 4,
               expected_rotation_deg, &cut) +
      ViewBars(ids, translation, 540, "translation correction (mm)", "mm", 3,
               expected_translation_mm, &cut) +
      "</div>\n";
  std::string caption =
      "How far the fit moved each view's measured robot pose: the rotation "
      "angle of the correction in degrees (left) and the length of its "
      "translation in millimetres (right), one bar per view; the dashed "
      "line is the median. A view that needs a much larger correction than "
      "the others points at a bad robot reading (or a bad detection).";
  if (expected_rotation_deg > 0.0 && expected_translation_mm > 0.0) {
    caption +=
        " The solid line is the size a correction has when the estimated "
        "robot error holds (√3 σ: σ per axis over three axes); bars far "
        "above it are views the noise model does not explain.";
  }
  if (cut > 0) {
    caption += " " + std::to_string(cut) + " bar" +
               (cut == 1 ? " rises" : "s rise") +
               " far above the median: cut at the top, with the value "
               "written on it.";
  }
  return Figure(svgs, caption);
}

}  // namespace report_html
}  // namespace handeye
