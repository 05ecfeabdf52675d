// The plots of the QA report (io/report/report_html.h), each an HTML <figure> with
// an inline SVG (axes with units and tick labels, legends) and a caption
// saying what it shows and how to read it. Each function returns a
// "not available: why" line instead when its data are missing. Internal to
// io/report/report_html*.cc.
#ifndef HANDEYE_IO_REPORT_INTERNAL_REPORT_HTML_PLOTS_H_
#define HANDEYE_IO_REPORT_INTERNAL_REPORT_HTML_PLOTS_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "io/formats/report_data.h"
#include "io/formats/result_io.h"
#include "io/report/internal/report_svg.h"

namespace handeye {
namespace report_html {

// io/report/report_html_residual_plots.cc

// Bars of each view's reprojection RMS (px): used views and those set aside
// (rejected, no detection, ...) in different colours, a dashed line at the
// overall RMS.
std::string PerViewRmsFigure(const Residuals& residuals);

// Every corner at its observed pixel position inside the width x height
// image rectangle, coloured by its residual magnitude (px); rejected
// corners as crosses.
std::string CoverageFigure(const std::vector<CornerResidual>& corners,
                           int width,
                           int height);

// Histogram of the kept corners' residual magnitudes sqrt(du^2 + dv^2)
// (px) against the Rayleigh distribution of sigma_px (the magnitude of a 2D
// isotropic Gaussian), scaled to the count. `sigma_source` says in words
// where sigma_px came from.
std::string HistogramFigure(const std::vector<CornerResidual>& corners,
                            double sigma_px,
                            const std::string& sigma_source);

// io/report/report_html_model_plots.cc

// rho_ij = C_ij / sqrt(C_ii C_jj); NaN where a variance is not positive.
Eigen::MatrixXd CorrelationFromCovariance(const Eigen::MatrixXd& covariance);

// The correlation matrix as a heat map: one <rect class="hm-cell"> per
// entry, labelled rows and columns, a colour scale from -1 to 1.
std::string CorrelationFigure(const std::vector<std::string>& labels,
                              const Eigen::MatrixXd& correlation);

// The rotation axes of the relative motions on the unit sphere, as two
// orthographic projections, coloured by rotation angle (deg).
std::string MotionFigure(const MotionDiversity& motion, Setup setup);

// The height (px) that tick labels rotated by 60 degrees need below an
// axis, for the longest of `labels` shortened to `max_chars`.
double RotatedLabelRoom(const std::vector<std::string>& labels,
                        size_t max_chars);

// A legend's filled square, for SvgPlot::LegendEntry.
std::string Swatch(const std::string& fill);

// Below a per-view bar plot: one view's id centred at x, shortened to 14
// characters and rotated by 60 degrees; and the axis title under the ids
// (`label_room` from RotatedLabelRoom).
void ViewIdLabel(SvgPlot* plot, double x, const std::string& id);
// The 1000 px wide frame of a per-view bar plot: one slot per id on x, y in
// [0, y_max] titled `y_title`; *label_room receives RotatedLabelRoom(ids).
SvgPlot PerViewPlot(const std::vector<std::string>& ids,
                    double y_max,
                    const std::string& y_title,
                    double* label_room);
// Every how many views an id label is drawn (at most 50 labels).
int PerViewLabelEvery(int views);
void ViewAxisTitle(SvgPlot* plot, double label_room, const std::string& title);

// io/report/report_html_view_plots.cc

// Per-view held-out RMS (px), closed form and refined side by side.
// `robot_poses`: a camera rig, whose folds hold out a robot pose with every
// camera's view of it (rows "<sample>/<camera>").
std::string LeaveOneOutFigure(const std::vector<LeaveOneOutRow>& rows,
                              bool robot_poses);

// Per-view corrections of the robot measurement: rotation (deg) and
// translation (mm) bars, a dashed line at each median.
// `expected_rotation_deg` / `expected_translation_mm` > 0: the size a
// correction has when the noise model holds (sqrt(3) sigma of the
// estimated robot error per axis), drawn as a line on each panel.
std::string CorrectionsFigure(const std::vector<ViewCorrection>& corrections,
                              double expected_rotation_deg = 0.0,
                              double expected_translation_mm = 0.0);

// io/report/report_html_model_plots.cc

// A label for a tick or legend: at most `max_chars` characters (UTF-8
// safe), with an ellipsis when cut.
std::string Shorten(const std::string& text, size_t max_chars);

}  // namespace report_html
}  // namespace handeye

#endif  // HANDEYE_IO_REPORT_INTERNAL_REPORT_HTML_PLOTS_H_
