// Sub-pixel corners of a square marker from its four border edges (the
// single-marker detector of io/vision/aruco.h): each side's mid-level crossings,
// sampled across the edge along the middle 60% of the side within 0.6 of a
// marker bit on either side, are fitted by a quadratic (a straight edge
// under perspective, bent slightly by lens distortion); the corners are the
// intersections of adjacent fits, found by Newton's method. A symmetric
// blur leaves the mid-level crossing of a straight edge in place, so the
// estimate is unbiased where the corner itself (blurred into a rounded L)
// is not.
#ifndef HANDEYE_IO_VISION_MARKER_EDGES_H_
#define HANDEYE_IO_VISION_MARKER_EDGES_H_

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace handeye {

// `quad`: the marker's four corners, in order around it (OpenCV's), to
// within a fraction of a bit; `bits_per_side` the marker's bits across,
// border included (n + 2). On success the corners are replaced by the
// refined ones. Fails (quad unchanged) when a side has no measurable edge
// (too close to the image border, no contrast, no white margin) or a
// corner moves by more than a quarter of a bit.
bool RefineMarkerEdges(const cv::Mat& gray,
                       int bits_per_side,
                       std::vector<Eigen::Vector2d>* quad);

}  // namespace handeye

#endif  // HANDEYE_IO_VISION_MARKER_EDGES_H_
