#include "io/report/internal/report_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/report/internal/report_html_util.h"

namespace handeye {
namespace report_html {

std::string Coord(double v) {
  if (!std::isfinite(v)) v = 0.0;
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f", v);
  return buf;
}

Ticks NiceTicks(double lo, double hi, int approx_count) {
  Ticks ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  if (hi < lo) std::swap(lo, hi);
  if (hi - lo < 1e-12) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double raw = (hi - lo) / std::max(1, approx_count);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / magnitude;
  const double factor = norm < 1.5   ? 1.0
                        : norm < 3.0 ? 2.0
                        : norm < 7.0 ? 5.0
                                     : 10.0;
  const double step = factor * magnitude;
  ticks.decimals =
      std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double v = first; v <= hi + 1e-9 * step; v += step) {
    ticks.values.push_back(std::fabs(v) < 1e-12 * step ? 0.0 : v);
    if (ticks.values.size() > 1000) break;
  }
  return ticks;
}

double NiceCeil(double v) {
  if (!(v > 0.0) || !std::isfinite(v)) return 1.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(v)));
  for (double f : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (f * magnitude >= v * (1.0 - 1e-12)) return f * magnitude;
  }
  return 10.0 * magnitude;
}

double NiceUpper(double v, int approx_count) {
  if (!(v > 0.0) || !std::isfinite(v)) return 1.0;
  const Ticks ticks = NiceTicks(0.0, v, approx_count);
  if (ticks.values.size() < 2) return NiceCeil(v);
  const double step = ticks.values[1] - ticks.values[0];
  return std::ceil(v / step - 1e-9) * step;
}

double BarAxisMax(double largest, double typical) {
  if (typical > 0.0 && largest > 3.0 * typical) {
    return NiceUpper(1.6 * typical, 6);
  }
  return NiceUpper(std::max(1e-3, 1.12 * largest), 6);
}

SvgPlot::SvgPlot(double width,
                 double height,
                 double margin_left,
                 double margin_right,
                 double margin_top,
                 double margin_bottom)
    : width_(width),
      height_(height),
      left_(margin_left),
      right_(width - margin_right),
      top_(margin_top),
      bottom_(height - margin_bottom) {}

void SvgPlot::SetXRange(double lo, double hi) {
  x_lo_ = lo;
  x_hi_ = hi > lo ? hi : lo + 1.0;
}

void SvgPlot::SetYRange(double lo, double hi, bool downwards) {
  y_lo_ = lo;
  y_hi_ = hi > lo ? hi : lo + 1.0;
  y_down_ = downwards;
}

double SvgPlot::X(double x) const {
  return left_ + (x - x_lo_) / (x_hi_ - x_lo_) * (right_ - left_);
}

double SvgPlot::Y(double y) const {
  const double f = (y - y_lo_) / (y_hi_ - y_lo_);
  return y_down_ ? top_ + f * (bottom_ - top_) : bottom_ - f * (bottom_ - top_);
}

void SvgPlot::Frame() {
  Add("<rect x=\"" + Coord(left_) + "\" y=\"" + Coord(top_) + "\" width=\"" +
      Coord(right_ - left_) + "\" height=\"" + Coord(bottom_ - top_) +
      "\" fill=\"none\" stroke=\"#333\" stroke-width=\"1\"/>");
}

void SvgPlot::XAxis(const std::string& title, const Ticks& ticks, bool at_top) {
  const double base = at_top ? top_ : bottom_;
  const double dir = at_top ? -1.0 : 1.0;
  for (double v : ticks.values) {
    const double x = X(v);
    if (x < left_ - 0.5 || x > right_ + 0.5) continue;
    Add("<line x1=\"" + Coord(x) + "\" y1=\"" + Coord(base) + "\" x2=\"" +
        Coord(x) + "\" y2=\"" + Coord(base + dir * 5) + "\" stroke=\"#333\"/>");
    Text(x,
         base + (at_top ? -9.0 : 18.0),
         Fixed(v, ticks.decimals),
         "text-anchor=\"middle\" class=\"tick\"");
  }
  Text(0.5 * (left_ + right_),
       at_top ? base - 28.0 : base + 38.0,
       title,
       "text-anchor=\"middle\" class=\"axis-title\"");
}

void SvgPlot::YAxis(const std::string& title, const Ticks& ticks, bool grid) {
  for (double v : ticks.values) {
    const double y = Y(v);
    if (y < top_ - 0.5 || y > bottom_ + 0.5) continue;
    if (grid) {
      Add("<line x1=\"" + Coord(left_) + "\" y1=\"" + Coord(y) + "\" x2=\"" +
          Coord(right_) + "\" y2=\"" + Coord(y) + "\" stroke=\"#e3e3e3\"/>");
    }
    Add("<line x1=\"" + Coord(left_ - 5) + "\" y1=\"" + Coord(y) + "\" x2=\"" +
        Coord(left_) + "\" y2=\"" + Coord(y) + "\" stroke=\"#333\"/>");
    Text(left_ - 8,
         y + 4,
         Fixed(v, ticks.decimals),
         "text-anchor=\"end\" class=\"tick\"");
  }
  const double cx = left_ - 52.0;
  const double cy = 0.5 * (top_ + bottom_);
  Text(cx,
       cy,
       title,
       "text-anchor=\"middle\" class=\"axis-title\" transform=\"rotate(-90 " +
           Coord(cx) + " " + Coord(cy) + ")\"");
}

void SvgPlot::Add(const std::string& element) {
  body_ += element;
  body_ += '\n';
}

void SvgPlot::Text(double x,
                   double y,
                   const std::string& text,
                   const std::string& attributes) {
  Add("<text x=\"" + Coord(x) + "\" y=\"" + Coord(y) + "\"" +
      (attributes.empty() ? "" : " " + attributes) + ">" + Escape(text) +
      "</text>");
}

void SvgPlot::ColourBar(double x,
                        double y,
                        double w,
                        double h,
                        double lo,
                        double hi,
                        const Ticks& ticks,
                        const std::function<std::string(double)>& colour,
                        const std::string& title) {
  // Stacked strips rather than a <linearGradient>: no ids to clash between
  // the page's several SVGs.
  const int strips = 48;
  for (int i = 0; i < strips; ++i) {
    const double t = (i + 0.5) / strips;
    const double y0 = y + h - (i + 1) * h / strips;
    Add("<rect x=\"" + Coord(x) + "\" y=\"" + Coord(y0) + "\" width=\"" +
        Coord(w) + "\" height=\"" + Coord(h / strips + 0.6) + "\" fill=\"" +
        colour(t) + "\"/>");
  }
  Add("<rect x=\"" + Coord(x) + "\" y=\"" + Coord(y) + "\" width=\"" +
      Coord(w) + "\" height=\"" + Coord(h) +
      "\" fill=\"none\" stroke=\"#333\"/>");
  for (double v : ticks.values) {
    if (v < lo - 1e-12 || v > hi + 1e-12) continue;
    const double ty = y + h - (v - lo) / (hi - lo) * h;
    Add("<line x1=\"" + Coord(x + w) + "\" y1=\"" + Coord(ty) + "\" x2=\"" +
        Coord(x + w + 4) + "\" y2=\"" + Coord(ty) + "\" stroke=\"#333\"/>");
    Text(x + w + 7, ty + 4, Fixed(v, ticks.decimals), "class=\"tick\"");
  }
  // Anchored at the bar's left edge, so it runs into the margin on the
  // right and never over the plot.
  Text(x - 4, y - 10, title, "class=\"axis-title\"");
}

void SvgPlot::CutBarLabel(double x_center,
                          double bar_width,
                          const std::string& text) {
  const double x0 = x_center - 0.5 * bar_width, x1 = x_center + 0.5 * bar_width;
  const double y = top_ + 6;
  Add("<path d=\"M" + Coord(x0) + " " + Coord(y + 2) + "L" +
      Coord(x0 + bar_width / 3) + " " + Coord(y - 2) + "L" +
      Coord(x0 + 2 * bar_width / 3) + " " + Coord(y + 2) + "L" + Coord(x1) +
      " " + Coord(y - 2) +
      "\" fill=\"none\" stroke=\"#fff\" "
      "stroke-width=\"2\"/>");
  const double ty = top_ + 14;
  Text(x_center + 4,
       ty,
       text,
       "text-anchor=\"end\" class=\"tick\" fill=\"#fff\" "
       "style=\"fill:#fff\" transform=\"rotate(-90 " +
           Coord(x_center + 4) + " " + Coord(ty) + ")\"");
}

void SvgPlot::LegendEntry(double x,
                          double y,
                          const std::string& swatch,
                          const std::string& label) {
  Add("<g transform=\"translate(" + Coord(x) + " " + Coord(y) + ")\">" +
      swatch + "</g>");
  Text(x + 20, y, label, "class=\"legend\"");
}

std::string SvgPlot::Svg(const std::string& label) const {
  const std::string w = Coord(width_);
  const std::string h = Coord(height_);
  // Inline SVG in HTML needs no xmlns (and the page names no URL at all).
  return "<svg width=\"" + w + "\" height=\"" + h + "\" viewBox=\"0 0 " + w +
         " " + h + "\" role=\"img\" aria-label=\"" + Escape(label) +
         "\"><title>" + Escape(label) + "</title>\n" + body_ + "</svg>\n";
}

}  // namespace report_html
}  // namespace handeye
