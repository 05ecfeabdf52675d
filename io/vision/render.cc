#include "io/vision/render.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <sstream>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/camera_unproject.h"
#include "io/vision/aruco.h"

namespace handeye {
namespace {

// Distortion of a normalised point and its Jacobian d(xd, yd)/d(x, y), the
// model of core/camera.h's ProjectPoint.
void Distort(const double* d,
             double x,
             double y,
             double* xd,
             double* yd,
             double* jac /* row-major 2x2, may be null */) {
  const double k1 = d[0], k2 = d[1], p1 = d[2], p2 = d[3], k3 = d[4], k4 = d[5],
               k5 = d[6], k6 = d[7];
  const double r2 = x * x + y * y;
  const double r4 = r2 * r2, r6 = r4 * r2;
  const double num = 1.0 + k1 * r2 + k2 * r4 + k3 * r6;
  const double den = 1.0 + k4 * r2 + k5 * r4 + k6 * r6;
  const double radial = num / den;
  *xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  *yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  if (jac == nullptr) return;
  const double dnum = k1 + 2.0 * k2 * r2 + 3.0 * k3 * r4;
  const double dden = k4 + 2.0 * k5 * r2 + 3.0 * k6 * r4;
  const double dradial = (dnum * den - num * dden) / (den * den);  // d/d(r2)
  jac[0] = radial + 2.0 * x * x * dradial + 2.0 * p1 * y + 6.0 * p2 * x;
  jac[1] = 2.0 * x * y * dradial + 2.0 * p1 * x + 2.0 * p2 * y;
  jac[2] = 2.0 * x * y * dradial + 2.0 * p1 * x + 2.0 * p2 * y;
  jac[3] = radial + 2.0 * y * y * dradial + 6.0 * p1 * y + 2.0 * p2 * x;
}

// The radius (normalised) up to which the radial part r * radial(r) of the
// model increases (`d` with p1 = p2 = 0): beyond it the model folds back and a
// pixel has more than one ray. Returns a large value when it never folds within
// tan(84 deg).
double MonotonicRadius(const double* d) {
  constexpr double kMaxRadius = 10.0, kStep = 1e-3;
  double previous = 0.0;
  for (double r = kStep; r <= kMaxRadius; r += kStep) {
    double rd, unused;
    Distort(d, r, 0.0, &rd, &unused, nullptr);
    if (rd <= previous) return r - kStep;
    previous = rd;
  }
  return kMaxRadius;
}

bool BoardIsDrawable(const TargetSpec& target,
                     const RenderOptions& options,
                     std::string* error) {
  std::ostringstream out;
  const bool marker = target.type == TargetType::kMarker;
  if (target.type == TargetType::kPoints) {
    out << "cannot render a target of type 'points' (no drawing of it)";
  } else if (marker || target.type == TargetType::kCharuco) {
    const int size = ArucoDictionarySize(target.dictionary);
    if (size == 0) {
      out << "cannot render: unknown ArUco dictionary '" << target.dictionary
          << "'";
    } else if (!(target.marker > 0.0) || !std::isfinite(target.marker) ||
               (!marker && !(target.marker < target.square))) {
      out << "cannot render a " << TargetTypeName(target.type)
          << " target: the marker side must be positive"
          << (marker ? "" : " and smaller than the square") << " (got "
          << target.marker << ")";
    } else if (marker && (target.marker_id < 0 || target.marker_id >= size)) {
      out << "cannot render: marker id " << target.marker_id << " is not in "
          << target.dictionary;
    } else if (!marker && target.cols * target.rows / 2 > size) {
      out << "cannot render: a " << target.cols << "x" << target.rows
          << " ChArUco board needs more markers than " << target.dictionary
          << " has";
    }
  }
  if (!out.str().empty()) {
    // reported below
  } else if (marker) {
    return options.IsValid(error);
  } else if (target.cols < 1 || target.rows < 1) {
    out << "target cols and rows must be positive (got " << target.cols << " x "
        << target.rows << ")";
  } else if (!(target.square > 0.0) || !std::isfinite(target.square)) {
    out << "target square must be positive (got " << target.square << ")";
  } else if (target.origin_marker == OriginMarker::kLargeDot &&
             !HasLargeDotOrigin(target)) {
    out << "a large origin dot is drawn on a symmetric circles grid only";
  } else if (HasLargeDotOrigin(target) &&
             !(options.large_dot_diameter > options.dot_diameter &&
               options.large_dot_diameter < 1.0)) {
    out << "render large_dot_diameter must be in (dot_diameter, 1) (got "
        << options.large_dot_diameter << ")";
  } else {
    return options.IsValid(error);
  }
  if (error != nullptr) *error = out.str();
  return false;
}

// The paper and its print at a point (x, y) of the board plane (target
// frame): 0 black, 1 white, -1 off the board.
class Board {
 public:
  // `markers`: the bits of each marker (io/vision/aruco.h), charuco and marker.
  Board(const TargetSpec& target,
        const RenderOptions& options,
        std::vector<cv::Mat> markers)
      : type_(target.type),
        cols_(target.cols),
        rows_(target.rows),
        s_(target.square),
        radius_(0.5 * options.dot_diameter * target.square),
        large_radius_(HasLargeDotOrigin(target)
                          ? 0.5 * options.large_dot_diameter * target.square
                          : radius_),
        marker_(target.marker),
        markers_(std::move(markers)) {
    const double m = options.margin * s_;
    if (type_ == TargetType::kMarker) {
      const double h = 0.5 * marker_ * (1.0 + options.margin);
      x_min_ = y_min_ = -h;
      x_max_ = y_max_ = h;
    } else if (type_ == TargetType::kCharuco) {
      x_min_ = y_min_ = -m;
      x_max_ = cols_ * s_ + m;
      y_max_ = rows_ * s_ + m;
      // Marker index of every white square, row-major.
      int next = 0;
      marker_of_.assign(static_cast<size_t>(cols_) * rows_, -1);
      for (int j = 0; j < rows_; ++j) {
        for (int i = 0; i < cols_; ++i) {
          if (i % 2 != j % 2) marker_of_[j * cols_ + i] = next++;
        }
      }
    } else if (type_ == TargetType::kChessboard) {
      x_min_ = -s_ - m;
      y_min_ = -s_ - m;
      x_max_ = cols_ * s_ + m;
      y_max_ = rows_ * s_ + m;
    } else {
      const double x_extent = type_ == TargetType::kAsymmetricCircles
                                  ? (2 * (cols_ - 1) + (rows_ > 1 ? 1 : 0)) * s_
                                  : (cols_ - 1) * s_;
      x_min_ = -radius_ - m;
      y_min_ = -radius_ - m;
      x_max_ = x_extent + radius_ + m;
      y_max_ = (rows_ - 1) * s_ + radius_ + m;
    }
  }

  double Albedo(double x, double y) const {
    if (!(x >= x_min_ && x <= x_max_ && y >= y_min_ && y <= y_max_)) {
      return -1.0;
    }
    if (type_ == TargetType::kMarker) {
      return MarkerAlbedo(markers_[0], x + 0.5 * marker_, y + 0.5 * marker_);
    }
    if (type_ == TargetType::kCharuco) {
      const int i = static_cast<int>(std::floor(x / s_));
      const int j = static_cast<int>(std::floor(y / s_));
      if (i < 0 || i >= cols_ || j < 0 || j >= rows_) return 1.0;
      if (i % 2 == j % 2) return 0.0;
      const double d = 0.5 * (s_ - marker_);
      return MarkerAlbedo(markers_[marker_of_[j * cols_ + i]],
                          x - i * s_ - d,
                          y - j * s_ - d);
    }
    if (type_ == TargetType::kChessboard) {
      // Square (i, j), i in [0, cols], j in [0, rows]; (0, 0) is black.
      const int i = static_cast<int>(std::floor(x / s_)) + 1;
      const int j = static_cast<int>(std::floor(y / s_)) + 1;
      if (i < 0 || i > cols_ || j < 0 || j > rows_) return 1.0;
      return ((i + j) % 2 == 0) ? 0.0 : 1.0;
    }
    // The nearest dot: the radius is below s / 2, so only the nearest row
    // (and in it the nearest column) can contain the point.
    const int r = static_cast<int>(std::lround(y / s_));
    if (r < 0 || r >= rows_) return 1.0;
    int c;
    double dot_x;
    if (type_ == TargetType::kAsymmetricCircles) {
      c = static_cast<int>(std::lround((x / s_ - r % 2) / 2.0));
      dot_x = (2 * c + r % 2) * s_;
    } else {
      c = static_cast<int>(std::lround(x / s_));
      dot_x = c * s_;
    }
    if (c < 0 || c >= cols_) return 1.0;
    const double dx = x - dot_x, dy = y - r * s_;
    const double radius = (r == 0 && c == 0) ? large_radius_ : radius_;
    return dx * dx + dy * dy <= radius * radius ? 0.0 : 1.0;
  }

 private:
  // The marker `bits` over [0, m)^2 (x along its rows); white outside.
  double MarkerAlbedo(const cv::Mat& bits, double x, double y) const {
    if (!(x >= 0.0 && x < marker_ && y >= 0.0 && y < marker_)) return 1.0;
    const int col = std::min(bits.cols - 1,
                             static_cast<int>(x / marker_ * bits.cols));
    const int row = std::min(bits.rows - 1,
                             static_cast<int>(y / marker_ * bits.rows));
    return bits.at<unsigned char>(row, col) != 0 ? 1.0 : 0.0;
  }

  TargetType type_;
  int cols_, rows_;
  double s_, radius_, large_radius_, marker_;
  std::vector<cv::Mat> markers_;
  std::vector<int> marker_of_;
  double x_min_, y_min_, x_max_, y_max_;
};

// Board coordinates at the four corners of a pixel: (x, y) at (u - 1/2,
// v - 1/2), (u + 1/2, v - 1/2), (u - 1/2, v + 1/2), (u + 1/2, v + 1/2).
using Corners = std::array<double, 8>;

// Mean grey of n x n samples of the pixel (bilinear in the corners' board
// coordinates); *mixed tells whether the samples differ.
double SamplePixel(const Board& board,
                   const Corners& c,
                   int n,
                   double black,
                   double white,
                   double background,
                   bool* mixed) {
  const double inv_n = 1.0 / n;
  double sum = 0.0;
  double first = -2.0;
  *mixed = false;
  for (int b = 0; b < n; ++b) {
    const double fb = (b + 0.5) * inv_n;
    const double lx = c[0] + fb * (c[4] - c[0]), ly = c[1] + fb * (c[5] - c[1]);
    const double rx = c[2] + fb * (c[6] - c[2]), ry = c[3] + fb * (c[7] - c[3]);
    for (int a = 0; a < n; ++a) {
      const double fa = (a + 0.5) * inv_n;
      const double albedo =
          board.Albedo(lx + fa * (rx - lx), ly + fa * (ry - ly));
      if (first == -2.0) first = albedo;
      *mixed = *mixed || albedo != first;
      sum += albedo < 0.0 ? background : black + (white - black) * albedo;
    }
  }
  return sum * inv_n * inv_n;
}

}  // namespace

bool RenderOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(black_level) || !finite(white_level) ||
      !finite(background_level)) {
    out << "render grey levels must be finite";
  } else if (!(blur_sigma_px >= 0.0) || !finite(blur_sigma_px)) {
    out << "render blur_sigma_px must be >= 0 (got " << blur_sigma_px << ")";
  } else if (!(noise_sigma >= 0.0) || !finite(noise_sigma)) {
    out << "render noise_sigma must be >= 0 (got " << noise_sigma << ")";
  } else if (!(light_gradient >= 0.0 && light_gradient < 1.0)) {
    out << "render light_gradient must be in [0, 1) (got " << light_gradient
        << ")";
  } else if (!finite(light_gradient_angle)) {
    out << "render light_gradient_angle must be finite";
  } else if (!(vignette >= 0.0 && vignette < 1.0)) {
    out << "render vignette must be in [0, 1) (got " << vignette << ")";
  } else if (supersampling < 1 || supersampling > 16) {
    out << "render supersampling must be in [1, 16] (got " << supersampling
        << ")";
  } else if (edge_supersampling < 1 || edge_supersampling > 64) {
    out << "render edge_supersampling must be in [1, 64] (got "
        << edge_supersampling << ")";
  } else if (!(margin >= 0.0) || !finite(margin)) {
    out << "render margin must be >= 0 (got " << margin << ")";
  } else if (!(dot_diameter > 0.0 && dot_diameter < 1.0)) {
    out << "render dot_diameter must be in (0, 1) (got " << dot_diameter << ")";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

bool UndistortNormalized(
    const double* distortion, double xd, double yd, double* x, double* y) {
  double px = *x, py = *y;
  for (int iteration = 0; iteration < 30; ++iteration) {
    double fx, fy, j[4];
    Distort(distortion, px, py, &fx, &fy, j);
    const double rx = fx - xd, ry = fy - yd;
    const double det = j[0] * j[3] - j[1] * j[2];
    if (rx * rx + ry * ry < 1e-24) {
      if (!(det > 0.0)) return false;
      *x = px;
      *y = py;
      return true;
    }
    if (!(std::abs(det) > 1e-12)) return false;
    px -= (j[3] * rx - j[1] * ry) / det;
    py -= (-j[2] * rx + j[0] * ry) / det;
    if (!std::isfinite(px) || !std::isfinite(py)) return false;
  }
  return false;
}

namespace {

// A camera the renderer can draw through (positive size, intrinsics, a
// distortion vector its model knows) and a drawable board.
bool CheckRenderable(const CameraModel& camera, const TargetSpec& target,
                     const RenderOptions& options, std::string* error) {
  if (camera.width <= 0 || camera.height <= 0 || !camera.HasIntrinsics()) {
    if (error != nullptr) {
      *error = "cannot render: the camera needs a positive size and intrinsics";
    }
    return false;
  }
  const size_t nd = camera.distortion.size();
  const bool wide = IsWideAngle(camera.model);
  if (wide ? !IsValidDistortionSize(camera.model, nd, nullptr)
           : (nd != 0 && nd != 4 && nd != 5 && nd != 8)) {
    if (error != nullptr) {
      *error = std::string("cannot render: wrong number of distortion "
                           "coefficients for model '") +
               CameraModelName(camera.model) + "'";
    }
    return false;
  }
  return BoardIsDrawable(target, options, error);
}

// Board coordinates at every pixel corner (u, v) = (i - 1/2, j - 1/2) of
// a (width + 1) x (height + 1) grid, row-major; `valid` where the ray
// meets the board's plane in front of the camera.
struct PixelCornerGrid {
  int vw = 0, vh = 0;
  std::vector<double> board_x, board_y;
  std::vector<unsigned char> valid;
};

// Inside one pixel the map is smooth to far below the supersampling step,
// so the samples interpolate it bilinearly from the four corners.
PixelCornerGrid IntersectPixelCorners(const CameraModel& camera,
                                      const Rigid3d& camera_from_target) {
  const bool wide = IsWideAngle(camera.model);
  const Eigen::Matrix<double, 8, 1> d = PaddedDistortion(camera);
  const bool distorted = !wide && d.cwiseAbs().maxCoeff() > 0.0;
  Eigen::Matrix<double, 8, 1> d_radial = d;
  d_radial[2] = d_radial[3] = 0.0;
  const double max_radius = distorted ? MonotonicRadius(d_radial.data()) : 1e9;

  // The camera centre and the rotation into the target frame.
  const Rigid3d target_from_camera = camera_from_target.Inverse();
  const Eigen::Matrix3d rotation = target_from_camera.RotationMatrix();
  const Eigen::Vector3d origin = target_from_camera.translation;

  PixelCornerGrid grid;
  grid.vw = camera.width + 1;
  grid.vh = camera.height + 1;
  const int vw = grid.vw, vh = grid.vh;
  grid.board_x.assign(static_cast<size_t>(vw) * vh, 0.0);
  grid.board_y.assign(grid.board_x.size(), 0.0);
  grid.valid.assign(grid.board_x.size(), 0);
  for (int j = 0; j < vh; ++j) {
    double gx = 0.0, gy = 0.0;
    bool have_guess = false;
    for (int i = 0; i < vw; ++i) {
      const double xd = (i - 0.5 - camera.cx) / camera.fx;
      const double yd = (j - 0.5 - camera.cy) / camera.fy;
      double x = xd, y = yd;
      bool ok = true;
      if (distorted) {
        if (have_guess) {
          x = gx;
          y = gy;
        }
        ok = UndistortNormalized(d.data(), xd, yd, &x, &y);
        if (!ok && have_guess) {
          x = xd;
          y = yd;
          ok = UndistortNormalized(d.data(), xd, yd, &x, &y);
        }
        ok = ok && x * x + y * y <= max_radius * max_radius;
        have_guess = ok;
        gx = x;
        gy = y;
      }
      const size_t k = static_cast<size_t>(j) * vw + i;
      Eigen::Vector3d in_camera(x, y, 1.0);
      // A wide-angle model's ray straight from its unprojection (outside
      // the image circle or the valid region: background).
      if (wide) ok = Unproject(camera, {i - 0.5, j - 0.5}, &in_camera);
      if (!ok) continue;
      const Eigen::Vector3d ray = rotation * in_camera;
      if (!(std::abs(ray.z()) > 1e-15)) continue;
      const double lambda = -origin.z() / ray.z();
      if (!(lambda > 0.0)) continue;
      grid.board_x[k] = origin.x() + lambda * ray.x();
      grid.board_y[k] = origin.y() + lambda * ray.y();
      grid.valid[k] = 1;
    }
  }
  return grid;
}

// The bits of the target's markers: a marker target's one, a ChArUco
// board's cols * rows / 2 (ids 0, 1, ...); none for the other types.
bool TargetMarkerBits(const TargetSpec& target, std::vector<cv::Mat>* markers,
                      std::string* error) {
  if (target.type == TargetType::kMarker ||
      target.type == TargetType::kCharuco) {
    const int count = target.type == TargetType::kMarker
                          ? 1
                          : target.cols * target.rows / 2;
    for (int k = 0; k < count; ++k) {
      cv::Mat bits;
      const int id = target.type == TargetType::kMarker ? target.marker_id : k;
      if (!ArucoMarkerBits(target.dictionary, id, &bits, error)) return false;
      markers->push_back(bits);
    }
  }
  return true;
}

// The float image: each pixel supersampled over the board between its four
// corners of `grid` (more finely when it straddles an edge; background
// where a corner misses the board), times the lighting gain (gradient and
// vignette).
cv::Mat ShadePixels(const Board& board, const PixelCornerGrid& grid,
                    int width, int height, const RenderOptions& options) {
  const int vw = grid.vw;
  const std::vector<double>& board_x = grid.board_x;
  const std::vector<double>& board_y = grid.board_y;
  const std::vector<unsigned char>& valid = grid.valid;
  std::vector<signed char> vertex_albedo(board_x.size(), -1);
  for (size_t k = 0; k < board_x.size(); ++k) {
    if (valid[k]) {
      vertex_albedo[k] =
          static_cast<signed char>(board.Albedo(board_x[k], board_y[k]));
    }
  }
  const double black = options.black_level, white = options.white_level;
  const double background = options.background_level;
  // Lighting gain.
  const double cu = 0.5 * (width - 1), cv_ = 0.5 * (height - 1);
  const double half_diagonal = 0.5 * std::hypot(width, height);
  const double gdx = std::cos(options.light_gradient_angle);
  const double gdy = std::sin(options.light_gradient_angle);

  cv::Mat image(height, width, CV_32F);
  for (int j = 0; j < height; ++j) {
    float* row = image.ptr<float>(j);
    for (int i = 0; i < width; ++i) {
      const size_t k00 = static_cast<size_t>(j) * vw + i, k10 = k00 + 1,
                   k01 = k00 + vw, k11 = k01 + 1;
      double value = background;
      if (valid[k00] && valid[k10] && valid[k01] && valid[k11]) {
        const Corners pixel = {board_x[k00],
                               board_y[k00],
                               board_x[k10],
                               board_y[k10],
                               board_x[k01],
                               board_y[k01],
                               board_x[k11],
                               board_y[k11]};
        bool mixed = false;
        value = SamplePixel(board,
                            pixel,
                            options.supersampling,
                            black,
                            white,
                            background,
                            &mixed);
        // An edge can clip a pixel's corner between the samples; the corners'
        // own colours catch most of those.
        mixed = mixed || vertex_albedo[k00] != vertex_albedo[k10] ||
                vertex_albedo[k00] != vertex_albedo[k01] ||
                vertex_albedo[k00] != vertex_albedo[k11];
        if (mixed && options.edge_supersampling > options.supersampling) {
          value = SamplePixel(board,
                              pixel,
                              options.edge_supersampling,
                              black,
                              white,
                              background,
                              &mixed);
        }
      }
      const double du = i - cu, dv = j - cv_;
      const double along = (du * gdx + dv * gdy) / half_diagonal;
      const double r2 = (du * du + dv * dv) / (half_diagonal * half_diagonal);
      const double gain = (1.0 + options.light_gradient * along) *
                          (1.0 - options.vignette * r2);
      row[i] = static_cast<float>(value * gain);
    }
  }
  return image;
}

// The optics' blur and the sensor's noise (seeded by options.seed).
void BlurAndAddNoise(const RenderOptions& options, cv::Mat* image) {
  if (options.blur_sigma_px > 0.0) {
    cv::GaussianBlur(*image,
                     *image,
                     cv::Size(0, 0),
                     options.blur_sigma_px,
                     options.blur_sigma_px,
                     cv::BORDER_REPLICATE);
  }
  if (options.noise_sigma > 0.0) {
    std::mt19937_64 rng(options.seed);
    std::normal_distribution<float> noise(
        0.0f, static_cast<float>(options.noise_sigma));
    for (int j = 0; j < image->rows; ++j) {
      float* row = image->ptr<float>(j);
      for (int i = 0; i < image->cols; ++i) row[i] += noise(rng);
    }
  }
}

}  // namespace

bool RenderTarget(const CameraModel& camera,
                  const TargetSpec& target,
                  const Rigid3d& camera_from_target,
                  const RenderOptions& options,
                  cv::Mat* image_u8,
                  std::string* error) {
  if (!CheckRenderable(camera, target, options, error)) return false;
  const PixelCornerGrid grid =
      IntersectPixelCorners(camera, camera_from_target);
  std::vector<cv::Mat> markers;
  if (!TargetMarkerBits(target, &markers, error)) return false;
  const Board board(target, options, std::move(markers));
  cv::Mat image = ShadePixels(board, grid, camera.width, camera.height,
                              options);
  BlurAndAddNoise(options, &image);
  image.convertTo(*image_u8, CV_8U);  // rounds and saturates
  return true;
}

}  // namespace handeye
