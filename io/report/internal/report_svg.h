// A minimal SVG plotting canvas for the QA report (io/report/report_html.h): linear
// axes with "nice" ticks, tick labels and axis titles, and colour bars.
// Produces plain inline SVG text; every string drawn is HTML-escaped.
// Internal to io/report/report_html*.cc.
#ifndef HANDEYE_IO_REPORT_INTERNAL_REPORT_SVG_H_
#define HANDEYE_IO_REPORT_INTERNAL_REPORT_SVG_H_

#include <functional>
#include <string>
#include <vector>

namespace handeye {
namespace report_html {

// Tick positions covering [lo, hi] with a step of 1, 2 or 5 times a power
// of ten, about `approx_count` of them, and the decimals that print them
// without rounding.
struct Ticks {
  std::vector<double> values;
  int decimals = 0;
};
Ticks NiceTicks(double lo, double hi, int approx_count);
// The smallest "nice" number (1, 2, 2.5, 5 times a power of ten) >= v > 0.
double NiceCeil(double v);
// The end of a bar chart's value axis: just above `largest`, unless it
// dwarfs the `typical` value (> 3x), then about 1.6 x typical so the
// ordinary bars stay readable and the few larger ones are cut (draw them
// with SvgPlot::CutBarLabel).
double BarAxisMax(double largest, double typical);
// The smallest multiple of NiceTicks(0, v, approx_count)'s step that is
// >= v > 0: an axis end that is a tick.
double NiceUpper(double v, int approx_count);

class SvgPlot {
 public:
  // A canvas of width x height pixels; the plotting area is inset by the
  // margins (room for tick labels and titles).
  SvgPlot(double width,
          double height,
          double margin_left,
          double margin_right,
          double margin_top,
          double margin_bottom);

  // Data ranges of the plotting area. With `downwards`, y grows down (image
  // rows).
  void SetXRange(double lo, double hi);
  void SetYRange(double lo, double hi, bool downwards = false);
  double X(double x) const;
  double Y(double y) const;
  double left() const { return left_; }
  double right() const { return right_; }
  double top() const { return top_; }
  double bottom() const { return bottom_; }
  double width() const { return width_; }
  double height() const { return height_; }

  // A frame around the plotting area, ticks with labels, light grid lines
  // and the axis title (x below, y rotated on the left). `at_top` puts the x
  // axis labels above the area (image coordinates).
  void XAxis(const std::string& title, const Ticks& ticks, bool at_top = false);
  void YAxis(const std::string& title, const Ticks& ticks, bool grid = true);
  void Frame();

  // A raw SVG element (the caller escapes its text).
  void Add(const std::string& element);
  // Escaped text at (x, y) in canvas pixels; `attributes` e.g.
  // "text-anchor=\"end\"".
  void Text(double x,
            double y,
            const std::string& text,
            const std::string& attributes = "");
  // A vertical colour bar at canvas (x, y) of w x h, `colour(t)` for t in
  // [0, 1] from bottom to top, labelled with `ticks` of the value range
  // [lo, hi] and a title above it (starting at its left edge).
  void ColourBar(double x,
                 double y,
                 double w,
                 double h,
                 double lo,
                 double hi,
                 const Ticks& ticks,
                 const std::function<std::string(double)>& colour,
                 const std::string& title);
  // The mark of a bar cut at the top of the plotting area: its value
  // written down the bar from the top (white on the bar's colour) and a
  // zigzag across it.
  void CutBarLabel(double x_center, double bar_width, const std::string& text);
  // A legend entry: a swatch element (raw SVG, drawn at x..x+14, y-10..y)
  // and an escaped label to its right.
  void LegendEntry(double x,
                   double y,
                   const std::string& swatch,
                   const std::string& label);

  // The finished <svg> element; `label` becomes its aria-label and title.
  std::string Svg(const std::string& label) const;

 private:
  double width_, height_;
  double left_, right_, top_, bottom_;
  double x_lo_ = 0.0, x_hi_ = 1.0, y_lo_ = 0.0, y_hi_ = 1.0;
  bool y_down_ = false;
  std::string body_;
};

// "x,y" attribute helpers: a number with two decimals for coordinates.
std::string Coord(double v);

}  // namespace report_html
}  // namespace handeye

#endif  // HANDEYE_IO_REPORT_INTERNAL_REPORT_SVG_H_
