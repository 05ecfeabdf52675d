// Dot centres of a circle-grid target (symmetric or asymmetric): dark dots
// on white paper, found with imgproc alone (no features2d) and ordered by
// OpenCV's cv::findCirclesGrid, which accepts a list of candidate centres
// in place of a blob detector.
//
// The centres are measured to a few hundredths of a pixel:
//  1. candidates are the contours of the image thresholded at several grey
//     levels (like OpenCV's SimpleBlobDetector) that are convex, not too
//     elongated, and stable across at least two levels;
//  2. each dot of the ordered grid is re-measured as the centroid of a
//     grey-level ramp weight w(I) in an elliptic window around it (clipped
//     to the dot's Voronoi cell); any symmetric blur leaves that centroid on
//     the centre of the imaged ellipse;
//  3. the centre of the imaged ellipse is not the image of the circle's
//     centre under perspective (the near half of a tilted dot looks
//     larger). The shift is computed exactly for a homography fitted to the
//     neighbouring dots (the circle's conic C maps to H^-T C H^-1, whose
//     centre is compared with H * centre) and subtracted. Without it the
//     error is ~f (r/Z)^2 sin(2 tilt) / 2: 0.1 px for 8 mm dots at 0.5 m.
#ifndef HANDEYE_IO_VISION_CIRCLE_GRID_H_
#define HANDEYE_IO_VISION_CIRCLE_GRID_H_

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/target.h"

namespace handeye {

struct CircleGridOptions {
  // Blob candidates: area in pixels (the maximum as a fraction of the image
  // area), convexity (area / convex hull area) and the ratio of the minor to
  // the major axis of the blob's ellipse (0.2: tilted by up to ~78 deg).
  double min_dot_area_px = 12.0;
  double max_dot_area_fraction = 0.05;
  double min_convexity = 0.85;
  double min_axis_ratio = 0.2;
  // Number of threshold levels between the darkest and the brightest grey.
  int threshold_levels = 12;
  // Step 3 above.
  bool correct_perspective = true;

  bool IsValid(std::string* error) const;
};

// Finds the circles or asymmetric_circles grid of `target` in an 8-bit
// grey image. On success *centres_by_index holds cols * rows pixel
// positions (OpenCV convention) in findCirclesGrid's order, which follows
// io/formats/FORMATS.md's layout up to the grid's symmetries (DetectTarget picks the
// orientation). Fails with a message when the grid is not found.
// *dot_areas (may be null) receives each dot's image area in pixels, in the
// same order. A dot much larger than the others (a modified grid's origin
// dot) gets its own radius in the perspective correction.
bool FindCircleGrid(const cv::Mat& gray,
                    const TargetSpec& target,
                    const CircleGridOptions& options,
                    std::vector<Eigen::Vector2d>* centres_by_index,
                    std::string* error,
                    std::vector<double>* dot_areas = nullptr);

}  // namespace handeye

#endif  // HANDEYE_IO_VISION_CIRCLE_GRID_H_
