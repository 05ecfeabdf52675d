// What `handeye calibrate` prints and writes beside result.yaml: the
// summary lines of the answer with its standard deviations, and the
// residual overlays (io/vision/overlay.h) of the views that have images.
// Nothing here prints.
#ifndef HANDEYE_TOOLS_CALIB_CALIBRATE_OUTPUTS_H_
#define HANDEYE_TOOLS_CALIB_CALIBRATE_OUTPUTS_H_

#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/rigid3.h"
#include "io/formats/report_data.h"
#include "io/formats/result_io.h"
#include "refine/refinement.h"
#include "tools/calib/chain_evaluation.h"

namespace handeye {

class ImageStore;  // io/vision/image_store.h

// "t = [x ± s, y ± s, z ± s] mm, rotvec = [a ± s, b ± s, c ± s] deg" of
// `transform`, the std from `result`'s uncertainty rows <name>.tx .. .rz
// (the rotation std is that of the covariance tangent, a right
// perturbation, per axis); without them the values alone.
std::string FormatWithStd(const CalibrationResult& result,
                          const std::string& name,
                          const Rigid3d& transform);

// "rot_err deg / trans_err mm" of an estimate against the truth.
std::string FormatError(const Rigid3d& estimate, const Rigid3d& truth);

// The refinement's covariance report as result.yaml's uncertainty.
Uncertainty ToUncertainty(const RefineSummary& summary,
                          const CovarianceReport& report);

// Without the refinement, the residual statistics of the result come from
// the closed form's per-corner residuals (the report's corners).
void FillClosedFormResiduals(const ReportData& report, Residuals* residuals);

// Pose-only data: no sample of `used` has corners (nor a rig's views).
bool IsPoseOnly(const Dataset& used);
// A chain's residual as the console prints it: for pose-only data the RMS
// rotation angle and translation between each measured camera_from_target
// and the one `chain` predicts ("0.031 deg / 0.27 mm"), else `rms_px`
// ("0.412", pixels). Views named in `rejected` (the refinement's outliers)
// are left out, as the refinement's own RMS leaves them out.
std::string ResidualText(const Dataset& used, const ChainEstimate& chain,
                         double rms_px,
                         const std::vector<RejectedView>& rejected = {});

// A sample id as a file name: anything but letters, digits, '.', '-' and
// '_' becomes '_' ("." and ".." get a leading '_').
std::string OverlayFileName(const std::string& id);

// OUT_DIR/overlays/<id>.png for every sample with an image (relative to
// `dataset_path`; taken from `images` when detection kept it there, so
// that it is not decoded twice) and rows in report.corners. Problems (an image that
// cannot be read, a PNG that cannot be written) go to *warnings, one line
// each; returns how many overlays were written, and *dir (optional) the
// folder.
int WriteOverlays(const Dataset& dataset,
                  const std::string& dataset_path,
                  const ReportData& report,
                  const std::string& out_dir,
                  std::vector<std::string>* warnings,
                  std::string* dir = nullptr,
                  const ImageStore* images = nullptr);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_CALIBRATE_OUTPUTS_H_
