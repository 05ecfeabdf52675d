// Small pieces of the QA report page (io/report/report_html.h): HTML escaping,
// number formatting in the report's units, colour scales and HTML tables.
// Internal to io/report/report_html*.cc.
#ifndef HANDEYE_IO_REPORT_INTERNAL_REPORT_HTML_UTIL_H_
#define HANDEYE_IO_REPORT_INTERNAL_REPORT_HTML_UTIL_H_

#include <string>
#include <vector>

#include "io/formats/result_io.h"

namespace handeye {
namespace report_html {

// Text -> HTML text or attribute value: & < > " ' become entities.
std::string Escape(const std::string& text);

// `value` with `decimals` digits after the point ("—" when not finite).
// Negative zero prints as "0.000".
std::string Fixed(double value, int decimals);
// Same, with an explicit sign ("+0.123", "−0.123" with a minus sign).
std::string Signed(double value, int decimals);
// The report's units: millimetres with 3 decimals, degrees with 4, pixels
// with 3. No unit suffix.
inline std::string Mm(double mm) { return Fixed(mm, 3); }
inline std::string Deg(double deg) { return Fixed(deg, 4); }
inline std::string Px(double px) { return Fixed(px, 3); }
// Shortest round-trip text of a double, for the copyable exports.
std::string Full(double value);
// "1.23e-05"-style with `digits` significant digits.
std::string General(double value, int digits);

// Colour scales, returned as "#rrggbb". Sequential (dark blue -> yellow,
// perceptually even, readable when printed in grey) for t in [0, 1], and
// diverging (blue -> white -> red) for rho in [-1, 1]; out-of-range values
// are clamped, a non-finite one is grey.
std::string SequentialColour(double t);
std::string DivergingColour(double rho);

// "<p class="na">not available: why</p>"; `why` is escaped.
std::string NotAvailable(const std::string& why);

// A table; `header` and `rows` hold HTML (escape text before). A cell after
// the first column that starts with a digit, a sign, "±" or "—" is
// right-aligned. `css_class` may be
// empty.
std::string Table(const std::vector<std::string>& header,
                  const std::vector<std::vector<std::string>>& rows,
                  const std::string& css_class = "");

// <figure>svg<figcaption>caption</figcaption></figure>; `caption` is HTML.
std::string Figure(const std::string& svg, const std::string& caption);

// Pose-only samples (every sample a pose pair, no corners): the RMS of
// the rotation (deg) and translation (mm) residuals over the used pairs.
struct PoseResidualRms {
  double rot_deg = 0.0;
  double trans_mm = 0.0;
  int used = 0;
};
// False when `samples` is empty or not every sample is a pose pair.
bool PoseOnlyResidualRms(const std::vector<ResultSampleResidual>& samples,
                         PoseResidualRms* rms);

}  // namespace report_html
}  // namespace handeye

#endif  // HANDEYE_IO_REPORT_INTERNAL_REPORT_HTML_UTIL_H_
