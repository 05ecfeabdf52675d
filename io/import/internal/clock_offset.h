// The clock offset between a robot pose stream and a camera pose stream
// (import_streams.cc): a camera sample stamped t shows the robot at robot
// time t + offset. Internal to io/import.
//
// 1. Coarse: the angular speed of each stream (the rotation angle over a
//    window of three camera periods, at least 0.2 s; the same number in the
//    flange and in the camera, whatever the hand-eye rotation) is
//    correlated over a
//    1 ms grid of offsets in [-max_offset_s, max_offset_s]; the peak of the
//    Pearson correlation, refined by a parabola through its neighbours.
// 2. Refined: the closed-form A_i X = Y B_i (core/closed_form.h) is solved on
//    the robot stream interpolated at the camera times + offset, and the
//    profile log-likelihood of its residuals
//      L(offset) = 3n (log sum |r_rot|^2 + log sum |r_trans|^2)
//    (Gaussian residuals, one unknown variance for rotation and one for
//    translation) is minimised by a grid scan around the coarse value and a
//    golden-section search. The standard deviation comes from its curvature,
//    std = sqrt(2 / L''), L'' by central differences.
#ifndef HANDEYE_IO_IMPORT_INTERNAL_CLOCK_OFFSET_H_
#define HANDEYE_IO_IMPORT_INTERNAL_CLOCK_OFFSET_H_

#include <string>
#include <vector>

#include "core/dataset.h"
#include "io/import/internal/pose_stream.h"

namespace handeye {
namespace internal {

struct ClockOffsetOptions {
  Setup setup = Setup::kEyeInHand;
  double max_gap_s = 0.1;
  double max_offset_s = 1.0;
};

struct ClockOffsetEstimate {
  double coarse_s = 0.0;
  double correlation = 0.0;  // at the coarse peak
  double value_s = 0.0;
  double std_s = 0.0;
  int poses_used = 0;        // camera samples in the refinement
};

// `robot` holds base_from_flange, `camera` camera_from_target. Returns false
// with `error` when the streams overlap too little to correlate, or the
// residual does not determine the offset (too little motion: `*undetermined`
// is then set).
bool EstimateClockOffset(const PoseStream& robot, const PoseStream& camera,
                         const ClockOffsetOptions& options,
                         ClockOffsetEstimate* estimate, bool* undetermined,
                         std::string* error);

// L(offset) above on the camera rows `rows` (their robot pose interpolated at
// t + offset); +infinity when a row falls outside the robot stream or the
// closed form cannot solve.
double OffsetObjective(const PoseStream& robot, const PoseStream& camera,
                       const std::vector<size_t>& rows,
                       const ClockOffsetOptions& options, double offset);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_IMPORT_INTERNAL_CLOCK_OFFSET_H_
