// The model plots of the QA report: the correlation heat map and the
// rotation axes of the motions on the sphere.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "io/report/internal/report_html_plots.h"
#include "io/report/internal/report_html_util.h"
#include "io/report/internal/report_svg.h"

namespace handeye {
namespace report_html {
namespace {

size_t CodePoints(const std::string& s) {
  size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80 ? 1 : 0;
  return n;
}

// The block a covariance label belongs to: its text before the first '.'.
std::string Block(const std::string& label) {
  return label.substr(0, label.find('.'));
}

// One projection panel of the unit sphere: axes a (horizontal) and b
// (vertical), c the depth that decides filled (c >= 0) or hollow.
std::string SpherePanel(const MotionDiversity& motion,
                        int a,
                        int b,
                        int c,
                        double angle_max,
                        bool with_colour_bar) {
  static const char* kAxis[] = {"x", "y", "z"};
  SvgPlot plot(
      with_colour_bar ? 470 : 380, 380, 70, with_colour_bar ? 110 : 20, 20, 60);
  plot.SetXRange(-1.1, 1.1);
  plot.SetYRange(-1.1, 1.1);
  const double cx = plot.X(0), cy = plot.Y(0);
  const double r = plot.X(1) - plot.X(0);
  plot.Add("<circle cx=\"" + Coord(cx) + "\" cy=\"" + Coord(cy) + "\" r=\"" +
           Coord(r) + "\" fill=\"#f7f7f7\" stroke=\"#666\"/>");
  plot.Add("<line x1=\"" + Coord(plot.X(-1)) + "\" y1=\"" + Coord(cy) +
           "\" x2=\"" + Coord(plot.X(1)) + "\" y2=\"" + Coord(cy) +
           "\" stroke=\"#ccc\"/><line x1=\"" + Coord(cx) + "\" y1=\"" +
           Coord(plot.Y(-1)) + "\" x2=\"" + Coord(cx) + "\" y2=\"" +
           Coord(plot.Y(1)) + "\" stroke=\"#ccc\"/>");
  for (const MotionRotation& m : motion.rotations) {
    const Eigen::Vector3d u = m.axis.normalized();
    if (!u.allFinite()) continue;
    const std::string colour = SequentialColour(m.angle_deg / angle_max);
    const bool front = u[c] >= 0.0;
    const std::string cx = Coord(plot.X(u[a])), cy = Coord(plot.Y(u[b]));
    // A thin dark outline keeps the light colours visible on white.
    if (!front) {
      plot.Add("<circle cx=\"" + cx + "\" cy=\"" + cy +
               "\" r=\"6.4\" fill=\"none\" stroke=\"#444\" "
               "stroke-width=\"0.6\"/>");
    }
    plot.Add("<circle cx=\"" + cx + "\" cy=\"" + cy + "\" r=\"5\" fill=\"" +
             (front ? colour : std::string("#ffffff")) + "\" stroke=\"" +
             (front ? std::string("#444") : colour) + "\" stroke-width=\"" +
             (front ? "0.6" : "2.4") + "\"><title>" +
             Escape(m.from_id + " → " + m.to_id + ": " + Fixed(m.angle_deg, 2) +
                    " deg") +
             "</title></circle>");
  }
  plot.Frame();
  const Ticks ticks = NiceTicks(-1, 1, 4);
  plot.XAxis(std::string("axis ") + kAxis[a] + " component (unit vector)",
             ticks);
  plot.YAxis(std::string("axis ") + kAxis[b] + " component", ticks, false);
  plot.LegendEntry(plot.left() + 8,
                   plot.top() + 16,
                   "<circle cx=\"7\" cy=\"-5\" r=\"5\" fill=\"#555\"/>",
                   std::string(kAxis[c]) + " ≥ 0");
  plot.LegendEntry(plot.left() + 8,
                   plot.top() + 34,
                   "<circle cx=\"7\" cy=\"-5\" r=\"4\" fill=\"#fff\" "
                   "stroke=\"#555\" stroke-width=\"2\"/>",
                   std::string(kAxis[c]) + " < 0");
  if (with_colour_bar) {
    plot.ColourBar(plot.right() + 24,
                   plot.top() + 40,
                   16,
                   220,
                   0,
                   angle_max,
                   NiceTicks(0, angle_max, 5),
                   SequentialColour,
                   "angle (deg)");
  }
  return plot.Svg(std::string("rotation axes projected on the ") + kAxis[a] +
                  "-" + kAxis[b] + " plane");
}

}  // namespace

double RotatedLabelRoom(const std::vector<std::string>& labels,
                        size_t max_chars) {
  size_t longest = 1;
  for (const std::string& l : labels) {
    longest = std::max(longest, CodePoints(Shorten(l, max_chars)));
  }
  // 11 px text, about 6.3 px a character, rotated by 60 degrees.
  return 16.0 + 6.3 * static_cast<double>(longest) * 0.87;
}

std::string Swatch(const std::string& fill) {
  return "<rect x=\"0\" y=\"-10\" width=\"14\" height=\"10\" fill=\"" + fill +
         "\"/>";
}

void ViewIdLabel(SvgPlot* plot, double x, const std::string& id) {
  const double y = plot->bottom() + 10;
  plot->Text(x,
             y,
             Shorten(id, 14),
             "text-anchor=\"end\" class=\"tick\" transform=\"rotate(-60 " +
                 Coord(x) + " " + Coord(y) + ")\"");
}

SvgPlot PerViewPlot(const std::vector<std::string>& ids,
                    double y_max,
                    const std::string& y_title,
                    double* label_room) {
  *label_room = RotatedLabelRoom(ids, 14);
  SvgPlot plot(1000, 300 + *label_room, 80, 20, 40, *label_room + 30);
  plot.SetXRange(0, static_cast<double>(ids.size()));
  plot.SetYRange(0, y_max);
  plot.YAxis(y_title, NiceTicks(0, y_max, 6));
  return plot;
}

int PerViewLabelEvery(int views) {
  return std::max(1, static_cast<int>(std::ceil(views / 50.0)));
}

void ViewAxisTitle(SvgPlot* plot, double label_room, const std::string& title) {
  plot->Text(0.5 * (plot->left() + plot->right()),
             plot->bottom() + label_room + 18,
             title,
             "text-anchor=\"middle\" class=\"axis-title\"");
}

std::string Shorten(const std::string& text, size_t max_chars) {
  if (CodePoints(text) <= max_chars) return text;
  std::string out;
  size_t n = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = text[i];
    if ((c & 0xC0) != 0x80) {
      if (n == max_chars - 1) break;
      ++n;
    }
    out += text[i];
  }
  return out + "…";
}

Eigen::MatrixXd CorrelationFromCovariance(const Eigen::MatrixXd& covariance) {
  const Eigen::Index n = std::min(covariance.rows(), covariance.cols());
  Eigen::MatrixXd rho(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      const double d = covariance(i, i) * covariance(j, j);
      rho(i, j) = d > 0.0 ? covariance(i, j) / std::sqrt(d)
                          : std::numeric_limits<double>::quiet_NaN();
    }
  }
  return rho;
}

std::string CorrelationFigure(const std::vector<std::string>& labels,
                              const Eigen::MatrixXd& correlation) {
  const int n = static_cast<int>(correlation.rows());
  if (n == 0 || correlation.cols() != n ||
      static_cast<int>(labels.size()) != n) {
    return NotAvailable("the result has no covariance matrix");
  }
  size_t longest = 0;
  for (const std::string& l : labels) {
    longest = std::max(longest, CodePoints(Shorten(l, 28)));
  }
  const double cell = std::clamp(560.0 / n, 12.0, 40.0);
  const double label_room = 12.0 + 6.4 * static_cast<double>(longest);
  const double grid = cell * n;
  const double left = label_room, top = 16;
  SvgPlot plot(left + grid + 140,
               top + grid + label_room + 10,
               left,
               140,
               top,
               label_room + 10);
  const bool values_inside = cell >= 30.0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double rho = correlation(i, j);
      const double x = left + j * cell, y = top + i * cell;
      plot.Add(
          "<rect class=\"hm-cell\" x=\"" + Coord(x) + "\" y=\"" + Coord(y) +
          "\" width=\"" + Coord(cell) + "\" height=\"" + Coord(cell) +
          "\" fill=\"" + DivergingColour(rho) +
          "\" stroke=\"#fff\" stroke-width=\"0.5\"><title>" +
          Escape(labels[i] + " / " + labels[j] + ": ρ = " + Fixed(rho, 3)) +
          "</title></rect>");
      if (values_inside) {
        plot.Text(x + 0.5 * cell,
                  y + 0.5 * cell + 3.5,
                  std::isfinite(rho) ? Fixed(rho, 2) : "n/a",
                  std::string("text-anchor=\"middle\" class=\"cell\" fill=\"") +
                      (std::fabs(rho) > 0.6 ? "#fff" : "#222") + "\"");
      }
    }
  }
  // Lines between parameter blocks (flange_from_camera | base_from_target |
  // robot | camera ...).
  for (int i = 1; i < n; ++i) {
    if (Block(labels[i]) == Block(labels[i - 1])) continue;
    const double p = i * cell;
    plot.Add("<line x1=\"" + Coord(left + p) + "\" y1=\"" + Coord(top) +
             "\" x2=\"" + Coord(left + p) + "\" y2=\"" + Coord(top + grid) +
             "\" stroke=\"#222\" stroke-width=\"1.5\"/><line x1=\"" +
             Coord(left) + "\" y1=\"" + Coord(top + p) + "\" x2=\"" +
             Coord(left + grid) + "\" y2=\"" + Coord(top + p) +
             "\" stroke=\"#222\" stroke-width=\"1.5\"/>");
  }
  for (int i = 0; i < n; ++i) {
    const std::string text = Shorten(labels[i], 28);
    const double c = (i + 0.5) * cell;
    plot.Text(
        left - 6, top + c + 4, text, "text-anchor=\"end\" class=\"tick\"");
    const double lx = left + c + 4, ly = top + grid + 6;
    plot.Text(lx,
              ly,
              text,
              "text-anchor=\"end\" class=\"tick\" transform=\"rotate(-90 " +
                  Coord(lx) + " " + Coord(ly) + ")\"");
  }
  plot.Add("<rect x=\"" + Coord(left) + "\" y=\"" + Coord(top) + "\" width=\"" +
           Coord(grid) + "\" height=\"" + Coord(grid) +
           "\" fill=\"none\" stroke=\"#333\"/>");
  plot.ColourBar(
      left + grid + 36,
      top + 30,
      18,
      std::min(260.0, grid - 30),
      -1,
      1,
      NiceTicks(-1, 1, 4),
      [](double t) { return DivergingColour(2.0 * t - 1.0); },
      "correlation ρ");
  return Figure(
      plot.Svg("parameter correlation matrix"),
      "Correlation ρ = C_ij / √(C_ii C_jj) between the " + std::to_string(n) +
          " free parameters, from the covariance of the refinement (unitless; "
          "rows and columns in the same order, dark lines between parameter "
          "blocks). Red: positive, blue: negative, white: uncorrelated; the "
          "diagonal is 1. A strongly coloured off-diagonal cell means the "
          "data determine the two parameters only in combination, not each "
          "on its own.");
}

std::string MotionFigure(const MotionDiversity& motion, Setup setup) {
  if (motion.rotations.empty()) {
    return NotAvailable("the report lists no relative motions");
  }
  double angle_max = 0.0;
  for (const MotionRotation& m : motion.rotations) {
    if (std::isfinite(m.angle_deg))
      angle_max = std::max(angle_max, m.angle_deg);
  }
  angle_max = NiceUpper(std::max(angle_max, 1e-3), 5);
  const std::string frame =
      setup == Setup::kEyeInHand ? "flange frame" : "base frame";
  const std::string svgs = "<div class=\"panels\">\n" +
                           SpherePanel(motion, 0, 1, 2, angle_max, false) +
                           SpherePanel(motion, 0, 2, 1, angle_max, true) +
                           "</div>\n";
  return Figure(
      svgs,
      "Rotation axes of the " + std::to_string(motion.rotations.size()) +
          " relative robot motions between consecutive used views, as unit "
          "vectors in the " +
          frame +
          ", seen along z (left: projected on the x–y plane) and along y "
          "(right: on the x–z plane). Filled dots point towards the viewer, "
          "hollow ones away; the colour is the rotation angle in degrees. "
          "Axes spread over the whole sphere with sizeable angles determine "
          "the rotation in every direction; axes bunched together or on one "
          "great circle leave a direction weakly determined.");
}

}  // namespace report_html
}  // namespace handeye
