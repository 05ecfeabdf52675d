#include "io/report/internal/report_html_util.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace handeye {
namespace report_html {
namespace {

struct Rgb {
  double r, g, b;
};

std::string Hex(const Rgb& c) {
  char buf[8];
  auto channel = [](double v) {
    return static_cast<int>(std::lround(std::clamp(v, 0.0, 255.0)));
  };
  std::snprintf(buf,
                sizeof(buf),
                "#%02x%02x%02x",
                channel(c.r),
                channel(c.g),
                channel(c.b));
  return buf;
}

// Piecewise-linear interpolation through evenly spaced anchors.
std::string Interpolate(const std::vector<Rgb>& anchors, double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double x = t * static_cast<double>(anchors.size() - 1);
  const size_t i = std::min(static_cast<size_t>(x), anchors.size() - 2);
  const double f = x - static_cast<double>(i);
  const Rgb& a = anchors[i];
  const Rgb& b = anchors[i + 1];
  return Hex(
      {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)});
}

}  // namespace

std::string Escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "—";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
  std::string s = buf;
  // "-0.000" reads as a sign that is not there.
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) {
    s.erase(0, 1);
  }
  return s;
}

std::string Signed(double value, int decimals) {
  if (!std::isfinite(value)) return "—";
  std::string s = Fixed(std::fabs(value), decimals);
  const bool zero = s.find_first_not_of("0.") == std::string::npos;
  if (zero) return s;
  return (value < 0.0 ? "−" : "+") + s;
}

std::string Full(double value) {
  if (!std::isfinite(value)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", value);
  // Prefer a shorter form that reads back to the same double.
  for (int p = 6; p < 17; ++p) {
    char shorter[64];
    std::snprintf(shorter, sizeof(shorter), "%.*g", p, value);
    if (std::strtod(shorter, nullptr) == value) return shorter;
  }
  return buf;
}

std::string General(double value, int digits) {
  if (!std::isfinite(value)) return "—";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, value);
  return buf;
}

std::string SequentialColour(double t) {
  if (!std::isfinite(t)) return "#9e9e9e";
  // Anchors of matplotlib's "viridis" at t = 0, 1/8, ..., 1.
  static const std::vector<Rgb> kViridis = {{68, 1, 84},
                                            {71, 44, 122},
                                            {59, 81, 139},
                                            {44, 113, 142},
                                            {33, 144, 141},
                                            {39, 173, 129},
                                            {92, 200, 99},
                                            {170, 220, 50},
                                            {253, 231, 37}};
  return Interpolate(kViridis, t);
}

std::string DivergingColour(double rho) {
  if (!std::isfinite(rho)) return "#9e9e9e";
  static const std::vector<Rgb> kBlueWhiteRed = {{33, 102, 172},
                                                 {103, 169, 207},
                                                 {247, 247, 247},
                                                 {239, 138, 98},
                                                 {178, 24, 43}};
  return Interpolate(kBlueWhiteRed, 0.5 * (rho + 1.0));
}

std::string NotAvailable(const std::string& why) {
  return "<p class=\"na\">not available: " + Escape(why) + "</p>\n";
}

std::string Table(const std::vector<std::string>& header,
                  const std::vector<std::vector<std::string>>& rows,
                  const std::string& css_class) {
  auto numeric = [](const std::string& cell) {
    if (cell.empty()) return false;
    const char c = cell[0];
    return (c >= '0' && c <= '9') || c == '+' || c == '-' ||
           cell.rfind("−", 0) == 0 || cell.rfind("—", 0) == 0 ||
           cell.rfind("±", 0) == 0;
  };
  std::string out = "<table";
  if (!css_class.empty()) out += " class=\"" + css_class + "\"";
  out += ">\n<thead><tr>";
  for (const std::string& h : header) out += "<th>" + h + "</th>";
  out += "</tr></thead>\n<tbody>\n";
  for (const auto& row : rows) {
    out += "<tr>";
    for (size_t i = 0; i < row.size(); ++i) {
      const std::string& cell = row[i];
      // The first column names the row (a view id may look like a number).
      out += i > 0 && numeric(cell) ? "<td class=\"num\">" : "<td>";
      out += cell + "</td>";
    }
    out += "</tr>\n";
  }
  out += "</tbody></table>\n";
  return out;
}

std::string Figure(const std::string& svg, const std::string& caption) {
  return "<figure>\n" + svg + "<figcaption>" + caption +
         "</figcaption>\n</figure>\n";
}

bool PoseOnlyResidualRms(const std::vector<ResultSampleResidual>& samples,
                         PoseResidualRms* rms) {
  if (samples.empty() ||
      !std::all_of(samples.begin(), samples.end(),
                   [](const ResultSampleResidual& s) { return s.pose; })) {
    return false;
  }
  double rot = 0.0, trans = 0.0;
  int used = 0;
  for (const ResultSampleResidual& s : samples) {
    if (s.status != "used") continue;
    rot += s.rot_deg * s.rot_deg;
    trans += s.trans_mm * s.trans_mm;
    ++used;
  }
  rms->used = used;
  rms->rot_deg = used ? std::sqrt(rot / used) : 0.0;
  rms->trans_mm = used ? std::sqrt(trans / used) : 0.0;
  return true;
}

}  // namespace report_html
}  // namespace handeye
