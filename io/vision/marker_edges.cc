#include "io/vision/marker_edges.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace handeye {
namespace {

// Bilinear grey value at (u, v); false outside the image.
bool Sample(const cv::Mat& gray, double u, double v, double* value) {
  const int u0 = static_cast<int>(std::floor(u));
  const int v0 = static_cast<int>(std::floor(v));
  if (u0 < 0 || v0 < 0 || u0 + 1 >= gray.cols || v0 + 1 >= gray.rows) {
    return false;
  }
  const double fu = u - u0, fv = v - v0;
  const unsigned char* r0 = gray.ptr<unsigned char>(v0);
  const unsigned char* r1 = gray.ptr<unsigned char>(v0 + 1);
  *value = (1 - fv) * ((1 - fu) * r0[u0] + fu * r0[u0 + 1]) +
           fv * ((1 - fu) * r1[u0] + fu * r1[u0 + 1]);
  return true;
}

// One side of the marker's border: p(s) = origin + s t + (a + b s + c s^2) n.
struct EdgeCurve {
  Eigen::Vector2d origin, t, n;
  Eigen::Vector3d coef = Eigen::Vector3d::Zero();
  Eigen::Vector2d At(double s) const {
    return origin + s * t + (coef[0] + coef[1] * s + coef[2] * s * s) * n;
  }
  Eigen::Vector2d Tangent(double s) const {
    return t + (coef[1] + 2.0 * coef[2] * s) * n;
  }
};

// Measures the side from `from` to `to` (n_in points into the marker);
// `bit` is the width of one marker bit in pixels.
bool FitEdge(const cv::Mat& gray,
             const Eigen::Vector2d& from,
             const Eigen::Vector2d& to,
             const Eigen::Vector2d& n_in,
             double bit,
             EdgeCurve* curve) {
  const double length = (to - from).norm();
  curve->origin = from;
  curve->t = (to - from) / length;
  curve->n = n_in;
  const double reach = 0.6 * bit, step = 0.25;
  std::vector<double> ss, es;
  for (double s = 0.2 * length; s <= 0.8 * length; s += 1.0) {
    const Eigen::Vector2d base = from + s * curve->t;
    std::vector<double> profile;
    bool inside = true;
    for (double e = -reach; e <= reach + 1e-9 && inside; e += step) {
      const Eigen::Vector2d p = base + e * n_in;
      double g;
      inside = Sample(gray, p.x(), p.y(), &g);
      profile.push_back(g);
    }
    if (!inside || profile.size() < 8) continue;
    const size_t k = profile.size();
    const size_t tail = std::max<size_t>(2, k / 5);
    double white = 0.0, black = 0.0;
    for (size_t i = 0; i < tail; ++i) {
      white += profile[i] / tail;
      black += profile[k - 1 - i] / tail;
    }
    if (!(white - black > 10.0)) continue;
    const double mid = 0.5 * (white + black);
    // The crossing nearest the nominal edge.
    double best = 1e9;
    for (size_t i = 0; i + 1 < k; ++i) {
      if ((profile[i] - mid) * (profile[i + 1] - mid) > 0.0 ||
          profile[i] == profile[i + 1]) {
        continue;
      }
      const double f = (profile[i] - mid) / (profile[i] - profile[i + 1]);
      const double e = -reach + (i + f) * step;
      if (std::abs(e) < std::abs(best)) best = e;
    }
    if (best > 1e8) continue;
    ss.push_back(s);
    es.push_back(best);
  }
  if (ss.size() < 4) return false;
  const int terms = ss.size() >= 10 ? 3 : 2;
  Eigen::MatrixXd a(ss.size(), terms);
  Eigen::VectorXd b(ss.size());
  for (size_t i = 0; i < ss.size(); ++i) {
    const double s = ss[i] / length;  // conditioning
    a(i, 0) = 1.0;
    a(i, 1) = s;
    if (terms == 3) a(i, 2) = s * s;
    b[i] = es[i];
  }
  const Eigen::VectorXd x = a.colPivHouseholderQr().solve(b);
  curve->coef = Eigen::Vector3d(
      x[0], x[1] / length, terms == 3 ? x[2] / (length * length) : 0.0);
  return curve->coef.allFinite();
}

// Intersection of the end of `in` (near s = its length) with the start of
// `out` (near s = 0), by Newton's method from the nominal corner.
bool Intersect(const EdgeCurve& in,
               double in_length,
               const EdgeCurve& out,
               Eigen::Vector2d* corner) {
  double s1 = in_length, s2 = 0.0;
  for (int iteration = 0; iteration < 20; ++iteration) {
    const Eigen::Vector2d f = in.At(s1) - out.At(s2);
    Eigen::Matrix2d jac;
    jac.col(0) = in.Tangent(s1);
    jac.col(1) = -out.Tangent(s2);
    if (!(std::abs(jac.determinant()) > 1e-9)) return false;
    const Eigen::Vector2d delta = jac.inverse() * f;
    s1 -= delta[0];
    s2 -= delta[1];
    if (delta.norm() < 1e-10) break;
  }
  *corner = 0.5 * (in.At(s1) + out.At(s2));
  return corner->allFinite() && std::abs(s2) < 0.2 * in_length;
}

}  // namespace

bool RefineMarkerEdges(const cv::Mat& gray,
                       int bits_per_side,
                       std::vector<Eigen::Vector2d>* quad) {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : *quad) centre += 0.25 * p;
  EdgeCurve curves[4];
  double lengths[4];
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d& a = (*quad)[i];
    const Eigen::Vector2d& b = (*quad)[(i + 1) % 4];
    lengths[i] = (b - a).norm();
    const Eigen::Vector2d t = (b - a) / lengths[i];
    Eigen::Vector2d n(-t.y(), t.x());
    if (n.dot(centre - 0.5 * (a + b)) < 0.0) n = -n;
    if (!FitEdge(gray, a, b, n, lengths[i] / bits_per_side, &curves[i])) {
      return false;
    }
  }
  std::vector<Eigen::Vector2d> refined(4);
  for (int i = 0; i < 4; ++i) {
    // Corner i ends side i - 1 and starts side i.
    const int prev = (i + 3) % 4;
    if (!Intersect(curves[prev], lengths[prev], curves[i], &refined[i])) {
      return false;
    }
    if ((refined[i] - (*quad)[i]).norm() > 0.25 * lengths[i] /
                                               bits_per_side) {
      return false;
    }
  }
  *quad = refined;
  return true;
}

}  // namespace handeye
