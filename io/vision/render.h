// Renders a calibration target as a camera sees it: a synthetic grey image
// of a chessboard or a circle grid at a known pose, with blur, noise and
// uneven lighting, for tests, benchmarks and `handeye simulate --render`.
//
// The image is formed by inverse mapping: every (supersampled) pixel is
// undistorted (the forward OpenCV model of core/camera.h inverted by Newton's
// method), its ray is intersected with the board plane z = 0 of the target
// frame, and the board colour there is looked up. Averaging n x n samples per
// pixel box anti-aliases the edges, so detected corners match the projection
// of the target's corner points (core/target.h) to a few hundredths of a
// pixel. Pixel (i, j) covers [i - 1/2, i + 1/2] x [j - 1/2, j + 1/2] (OpenCV's
// convention: integer coordinates are pixel centres).
#ifndef HANDEYE_IO_VISION_RENDER_H_
#define HANDEYE_IO_VISION_RENDER_H_

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "core/camera.h"
#include "core/rigid3.h"
#include "core/target.h"

namespace handeye {

struct RenderOptions {
  // Grey levels (0..255) of the black print, the white paper and the scene
  // behind the board, before lighting and noise.
  double black_level = 30.0;
  double white_level = 225.0;
  double background_level = 90.0;

  // Gaussian blur of the optics, standard deviation in pixels (0: none).
  double blur_sigma_px = 0.0;
  // Additive Gaussian sensor noise, standard deviation in grey levels.
  double noise_sigma = 0.0;
  // Uneven lighting, multiplicative and smooth: a linear gradient whose
  // gain goes from 1 - light_gradient to 1 + light_gradient across the
  // image diagonal's length along `light_gradient_angle` (rad, from +u
  // towards +v), and a vignette that darkens by the factor
  // 1 - vignette * (r / r_corner)^2 (r from the image centre).
  double light_gradient = 0.0;
  double light_gradient_angle = 0.0;
  double vignette = 0.0;

  // n x n samples per pixel (1..16); a pixel whose samples differ (an edge
  // runs through it) is sampled again with edge_supersampling^2 samples
  // (1..64). A regular 4 x 4 grid alone quantises the coverage of an edge
  // pixel to 1/16 in a pattern that biases corner detectors by up to
  // 0.05 px on steeply tilted, unblurred boards; 16 x 16 on edges brings
  // that below 0.01 px at little cost (edges are a small share of pixels).
  int supersampling = 4;
  int edge_supersampling = 16;
  // Seed of the sensor noise; the same seed gives the same image.
  std::uint64_t seed = 0;

  // White paper around the pattern, in units of target.square: beyond the
  // outer squares of a chessboard or ChArUco board (OpenCV's sector-based
  // detector wants about one square) and beyond the outer dot edges of a
  // circle grid; for a single marker, in units of half its side.
  double margin = 1.0;
  // Circle grids: dot diameter as a fraction of target.square (0 < d < 1),
  // and that of a modified grid's origin dot (dot_diameter < d < 1).
  double dot_diameter = 0.4;
  double large_dot_diameter = 0.6;

  bool IsValid(std::string* error) const;
};

// Renders `target` seen by `camera` at `camera_from_target` into a new
// camera.width x camera.height CV_8UC1 image.
//
// Chessboard (cols x rows inner corners at (c*s, r*s, 0)): the squares
// extend one square beyond the outer inner corners, so the board has
// (cols + 1) x (rows + 1) squares; the square in the corner at (-s, -s) is
// black. Circle grids: black dots of diameter options.dot_diameter * s
// centred on the target's points, white around them; a modified grid's
// origin dot with options.large_dot_diameter. ChArUco (cols x rows squares
// from (0, 0) to (cols*s, rows*s)): OpenCV 4.6's board, the square at
// (0, 0) black, marker k of the dictionary centred in the k-th white square
// (row-major). Marker: the marker's bits (with its black border) over
// [-m/2, m/2]^2, row 0 at y = -m/2, on white paper.
//
// Fails (false, *error set) for a camera without intrinsics or size, a
// target type that cannot be drawn (points) or an invalid target or
// options (an unknown dictionary, a marker id outside it, a board with
// more markers than the dictionary has). A board behind the camera or outside the view is not an error:
// the image then shows only the background. Pixels whose ray the distortion
// model cannot invert (outside the model's monotonic range) show the
// background too.
bool RenderTarget(const CameraModel& camera,
                  const TargetSpec& target,
                  const Rigid3d& camera_from_target,
                  const RenderOptions& options,
                  cv::Mat* image_u8,
                  std::string* error);

// RenderTarget, then the image encoded as PNG bytes in *png (for writing to
// a file). Fails as RenderTarget does, or when the encoding fails.
bool RenderTargetPng(const CameraModel& camera,
                     const TargetSpec& target,
                     const Rigid3d& camera_from_target,
                     const RenderOptions& options,
                     std::string* png,
                     std::string* error);

// Inverts the distortion of core/camera.h: finds the normalised undistorted
// point (x, y) = (X/Z, Y/Z) whose distortion is (xd, yd). `distortion` holds
// the 8 padded coefficients (PaddedDistortion). On entry *x, *y are the
// initial guess (e.g. xd, yd, or a neighbour's solution). Returns false when
// Newton's method does not converge to 1e-12 or converges where the model
// folds over (non-positive Jacobian determinant).
bool UndistortNormalized(
    const double* distortion, double xd, double yd, double* x, double* y);

}  // namespace handeye

#endif  // HANDEYE_IO_VISION_RENDER_H_
