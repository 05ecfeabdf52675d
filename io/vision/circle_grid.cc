#include "io/vision/circle_grid.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace handeye {
namespace {

struct Blob {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Identity();  // second moments / area
};

// Contours of `gray` thresholded at several levels; a blob is kept when it
// is found at two or more levels at the same place (SimpleBlobDetector's
// repeatability rule).
std::vector<Blob> FindBlobCandidates(const cv::Mat& gray,
                                     const CircleGridOptions& options) {
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(gray, &lo, &hi);
  if (hi - lo < 10.0) return {};
  const double max_area = options.max_dot_area_fraction * gray.total();
  std::vector<std::vector<Blob>> groups;
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  std::vector<cv::Point> hull;
  cv::Mat binary;
  for (int level = 1; level < options.threshold_levels; ++level) {
    const double t = lo + (hi - lo) * level / options.threshold_levels;
    cv::threshold(gray, binary, t, 255, cv::THRESH_BINARY_INV);  // dark: 255
    cv::findContours(
        binary, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
    for (size_t i = 0; i < contours.size(); ++i) {
      if (hierarchy[i][3] >= 0) continue;  // a hole, not a dark component
      const cv::Moments m = cv::moments(contours[i]);
      const double area = std::abs(m.m00);
      if (area < options.min_dot_area_px || area > max_area) continue;
      cv::convexHull(contours[i], hull);
      const double hull_area = cv::contourArea(hull);
      if (!(hull_area > 0.0) || area / hull_area < options.min_convexity) {
        continue;
      }
      Blob blob;
      blob.centre = Eigen::Vector2d(m.m10 / m.m00, m.m01 / m.m00);
      blob.cov << m.mu20 / m.m00, m.mu11 / m.m00, m.mu11 / m.m00,
          m.mu02 / m.m00;
      const Eigen::Vector2d eig =
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(blob.cov)
              .eigenvalues();
      if (!(eig[0] > 0.0) ||
          std::sqrt(eig[0] / eig[1]) < options.min_axis_ratio) {
        continue;
      }
      const double tolerance = std::max(1.5, std::sqrt(eig[0]));  // b / 2
      bool grouped = false;
      for (std::vector<Blob>& group : groups) {
        if ((group.back().centre - blob.centre).norm() < tolerance) {
          group.push_back(blob);
          grouped = true;
          break;
        }
      }
      if (!grouped) groups.push_back({blob});
    }
  }
  std::vector<Blob> blobs;
  for (const std::vector<Blob>& group : groups) {
    if (group.size() >= 2) blobs.push_back(group[group.size() / 2]);
  }
  return blobs;
}

// Centroid of a grey-level ramp weight around one dot; see the header.
// `others` are the other dots' centres (the window is clipped to this
// dot's Voronoi cell). Returns the dot's area in pixels (0 on failure, the
// centre then unchanged).
double RefineDotCentre(const cv::Mat& gray,
                       const Eigen::Matrix2d& cov,
                       const std::vector<Eigen::Vector2d>& others,
                       Eigen::Vector2d* centre) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  const double b = 2.0 * std::sqrt(std::max(es.eigenvalues()[0], 0.25));
  const double a = 2.0 * std::sqrt(std::max(es.eigenvalues()[1], 0.25));
  const Eigen::Matrix2d info = (4.0 * cov).inverse();  // 1 on the edge
  const double k_in = 1.2 + 2.0 / b, k_out = 1.5 + 3.5 / b;
  double area = 0.0;
  std::vector<float> ring;
  for (int iteration = 0; iteration < 3; ++iteration) {
    const Eigen::Vector2d c = *centre;
    std::vector<Eigen::Vector2d> near;
    for (const Eigen::Vector2d& o : others) {
      if ((o - c).norm() < 2.0 * k_out * a + 2.0) near.push_back(o);
    }
    const int extent = static_cast<int>(std::ceil(k_out * a)) + 1;
    const int u0 = std::max(0, static_cast<int>(std::floor(c.x())) - extent);
    const int u1 = std::min(gray.cols - 1, static_cast<int>(c.x()) + extent);
    const int v0 = std::max(0, static_cast<int>(std::floor(c.y())) - extent);
    const int v1 = std::min(gray.rows - 1, static_cast<int>(c.y()) + extent);
    struct Sample {
      Eigen::Vector2d p;
      double grey;
    };
    std::vector<Sample> window;
    double fg_sum = 0.0;
    int fg_count = 0;
    double darkest = 255.0;
    ring.clear();
    for (int v = v0; v <= v1; ++v) {
      const unsigned char* row = gray.ptr<unsigned char>(v);
      for (int u = u0; u <= u1; ++u) {
        const Eigen::Vector2d p(u, v);
        const double s = std::sqrt((p - c).dot(info * (p - c)));
        if (s > k_out) continue;
        const double own = (p - c).squaredNorm();
        bool foreign = false;
        for (const Eigen::Vector2d& o : near) {
          if ((p - o).squaredNorm() < own) {
            foreign = true;
            break;
          }
        }
        if (foreign) continue;
        const double grey = row[u];
        window.push_back({p, grey});
        if (s <= 0.5) {
          fg_sum += grey;
          ++fg_count;
        }
        if (s <= 1.0) darkest = std::min(darkest, grey);
        if (s >= k_in) ring.push_back(static_cast<float>(grey));
      }
    }
    if (ring.size() < 8) return 0.0;
    std::nth_element(ring.begin(), ring.begin() + ring.size() / 2, ring.end());
    const double bg = ring[ring.size() / 2];
    const double fg = fg_count > 0 ? fg_sum / fg_count : darkest;
    const double contrast = bg - fg;
    if (!(contrast > 5.0)) return 0.0;
    const double high = bg - 0.1 * contrast, low = fg + 0.1 * contrast;
    double sum_w = 0.0;
    Eigen::Vector2d sum_wp = Eigen::Vector2d::Zero();
    for (const Sample& sample : window) {
      const double w =
          std::clamp((high - sample.grey) / (high - low), 0.0, 1.0);
      sum_w += w;
      sum_wp += w * sample.p;
    }
    if (!(sum_w > 0.0)) return 0.0;
    *centre = sum_wp / sum_w;
    area = sum_w;
  }
  return area;
}

Eigen::Vector2d Apply(const Eigen::Matrix3d& h, const Eigen::Vector2d& x) {
  const Eigen::Vector3d p = h * x.homogeneous();
  return p.hnormalized();
}

// Centre of the image of the circle (centre x, radius rho) under h, minus
// the image of its centre.
Eigen::Vector2d PerspectiveShift(const Eigen::Matrix3d& h,
                                 const Eigen::Vector2d& x,
                                 double rho) {
  Eigen::Matrix3d conic;
  conic << 1.0, 0.0, -x.x(), 0.0, 1.0, -x.y(), -x.x(), -x.y(),
      x.squaredNorm() - rho * rho;
  const Eigen::Matrix3d h_inv = h.inverse();
  const Eigen::Matrix3d image_conic = h_inv.transpose() * conic * h_inv;
  const Eigen::Vector2d centre = -image_conic.topLeftCorner<2, 2>().inverse() *
                                 image_conic.topRightCorner<2, 1>();
  return centre - Apply(h, x);
}

Eigen::Matrix3d FitHomography(const std::vector<cv::Point2d>& from,
                              const std::vector<cv::Point2d>& to,
                              bool* ok) {
  cv::Mat h = cv::findHomography(from, to, 0);
  *ok = !h.empty();
  Eigen::Matrix3d out = Eigen::Matrix3d::Identity();
  if (*ok) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) out(r, c) = h.at<double>(r, c);
    }
  }
  return out;
}

// Step 3 of the header: subtracts the perspective shift of every dot.
// layout[k] is dot k in units of the square; areas[k] its image area.
void CorrectPerspective(const std::vector<Eigen::Vector2d>& layout,
                        const std::vector<double>& areas,
                        std::vector<Eigen::Vector2d>* centres) {
  const size_t n = layout.size();
  double spacing = 1e9;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      spacing = std::min(spacing, (layout[i] - layout[j]).norm());
    }
  }
  std::vector<Eigen::Matrix3d> local(n);
  std::vector<bool> have(n, false);
  std::vector<double> radii, own(n, 0.0);
  for (size_t k = 0; k < n; ++k) {
    std::vector<cv::Point2d> from, to;
    for (size_t j = 0; j < n; ++j) {
      if ((layout[j] - layout[k]).norm() <= 2.5 * spacing) {
        from.emplace_back(layout[j].x(), layout[j].y());
        to.emplace_back((*centres)[j].x(), (*centres)[j].y());
      }
    }
    if (from.size() < 6) {
      from.clear();
      to.clear();
      for (size_t j = 0; j < n; ++j) {
        from.emplace_back(layout[j].x(), layout[j].y());
        to.emplace_back((*centres)[j].x(), (*centres)[j].y());
      }
    }
    if (from.size() < 4) continue;
    bool ok = false;
    local[k] = FitHomography(from, to, &ok);
    if (!ok) continue;
    // Area scale of the homography at the dot: |det dH/dx|.
    const Eigen::Vector3d p = local[k] * layout[k].homogeneous();
    Eigen::Matrix2d jac;
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 2; ++c) {
        jac(r, c) = (local[k](r, c) - p[r] / p[2] * local[k](2, c)) / p[2];
      }
    }
    const double scale = std::abs(jac.determinant());
    if (!(scale > 0.0) || !(areas[k] > 0.0)) continue;
    have[k] = true;
    own[k] = std::sqrt(areas[k] / (M_PI * scale));
    radii.push_back(own[k]);
  }
  if (radii.empty()) return;
  std::nth_element(
      radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  const double rho = radii[radii.size() / 2];
  for (size_t k = 0; k < n; ++k) {
    if (!have[k]) continue;
    // A dot far larger than the median (a modified grid's origin dot) is
    // corrected with its own radius: the shift grows with the radius^2.
    const double radius = own[k] > 1.25 * rho ? own[k] : rho;
    const Eigen::Vector2d shift =
        PerspectiveShift(local[k], layout[k], radius);
    if (shift.allFinite()) (*centres)[k] -= shift;
  }
}

}  // namespace

bool CircleGridOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (!(min_dot_area_px >= 1.0)) {
    out << "circle grid min_dot_area_px must be >= 1";
  } else if (!(max_dot_area_fraction > 0.0 && max_dot_area_fraction <= 1.0)) {
    out << "circle grid max_dot_area_fraction must be in (0, 1]";
  } else if (!(min_convexity >= 0.0 && min_convexity <= 1.0)) {
    out << "circle grid min_convexity must be in [0, 1]";
  } else if (!(min_axis_ratio >= 0.0 && min_axis_ratio <= 1.0)) {
    out << "circle grid min_axis_ratio must be in [0, 1]";
  } else if (threshold_levels < 3 || threshold_levels > 64) {
    out << "circle grid threshold_levels must be in [3, 64]";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

bool FindCircleGrid(const cv::Mat& gray,
                    const TargetSpec& target,
                    const CircleGridOptions& options,
                    std::vector<Eigen::Vector2d>* centres_by_index,
                    std::string* error,
                    std::vector<double>* dot_areas) {
  const bool asymmetric = target.type == TargetType::kAsymmetricCircles;
  const char* name = asymmetric ? "asymmetric circle grid" : "circle grid";
  auto fail = [&](const std::string& why) {
    if (error != nullptr) {
      std::ostringstream out;
      out << "no " << name << " of " << target.cols << " x " << target.rows
          << " dots found: " << why;
      *error = out.str();
    }
    return false;
  };
  const std::vector<Blob> blobs = FindBlobCandidates(gray, options);
  const size_t expected = static_cast<size_t>(target.cols) * target.rows;
  if (blobs.size() < expected) {
    std::ostringstream why;
    why << "only " << blobs.size() << " dot-like blobs in the image";
    return fail(why.str());
  }
  std::vector<cv::Point2f> candidates;
  for (const Blob& blob : blobs) {
    candidates.emplace_back(static_cast<float>(blob.centre.x()),
                            static_cast<float>(blob.centre.y()));
  }
  std::vector<cv::Point2f> ordered;
  bool found = false;
  const int grid_flag =
      asymmetric ? cv::CALIB_CB_ASYMMETRIC_GRID : cv::CALIB_CB_SYMMETRIC_GRID;
  const cv::Size size(target.cols, target.rows);
  // A null detector makes findCirclesGrid take `candidates` as the blobs.
  for (int extra : {0, static_cast<int>(cv::CALIB_CB_CLUSTERING)}) {
    try {
      found = cv::findCirclesGrid(candidates,
                                  size,
                                  ordered,
                                  grid_flag | extra,
                                  cv::Ptr<cv::FeatureDetector>(),
                                  cv::CirclesGridFinderParameters());
    } catch (const cv::Exception&) {
      found = false;
    }
    if (found && ordered.size() == expected) break;
    found = false;
  }
  if (!found) return fail("the blobs do not form the grid");

  // Back to the blobs (findCirclesGrid returns candidates, in float).
  std::vector<size_t> blob_of(expected);
  std::vector<Eigen::Vector2d> centres(expected);
  for (size_t k = 0; k < expected; ++k) {
    double best = 1e18;
    for (size_t b = 0; b < blobs.size(); ++b) {
      const double d =
          (blobs[b].centre - Eigen::Vector2d(ordered[k].x, ordered[k].y))
              .squaredNorm();
      if (d < best) {
        best = d;
        blob_of[k] = b;
      }
    }
    centres[k] = blobs[blob_of[k]].centre;
  }
  std::vector<double> areas(expected, 0.0);
  std::vector<Eigen::Vector2d> refined = centres;
  for (size_t k = 0; k < expected; ++k) {
    std::vector<Eigen::Vector2d> others;
    for (size_t j = 0; j < expected; ++j) {
      if (j != k) others.push_back(centres[j]);
    }
    areas[k] =
        RefineDotCentre(gray, blobs[blob_of[k]].cov, others, &refined[k]);
    if (!(areas[k] > 0.0)) {
      std::ostringstream why;
      why << "dot " << k << " near (" << centres[k].x() << ", "
          << centres[k].y() << ") has no contrast to its surround";
      return fail(why.str());
    }
  }
  if (options.correct_perspective) {
    std::vector<Eigen::Vector2d> layout;
    for (const Eigen::Vector3d& p : CornersInTarget(target)) {
      layout.emplace_back(p.x() / target.square, p.y() / target.square);
    }
    CorrectPerspective(layout, areas, &refined);
  }
  *centres_by_index = refined;
  if (dot_areas != nullptr) *dot_areas = areas;
  return true;
}

}  // namespace handeye
