#include "io/vision/internal/intrinsics_wide.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "core/camera_jacobian.h"
#include "core/rotation.h"
#include "io/vision/internal/pnp_rays.h"

namespace handeye {
namespace internal {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

struct ViewData {
  std::vector<Eigen::Vector3d> in_target;
  std::vector<Eigen::Vector2d> uv;
  std::vector<int> ids;
  Rigid3d pose;
};

// Sum of squared pixel residuals over all views (and per view); false when
// a corner leaves the model's valid region.
bool TotalCost(const CameraModel& camera, const std::vector<ViewData>& views,
               double* cost, std::vector<double>* per_view) {
  double total = 0.0;
  if (per_view != nullptr) per_view->clear();
  for (const ViewData& v : views) {
    double sum = 0.0;
    for (size_t i = 0; i < v.uv.size(); ++i) {
      Eigen::Vector2d uv;
      if (!Project(camera, v.pose * v.in_target[i], &uv)) return false;
      sum += (uv - v.uv[i]).squaredNorm();
    }
    total += sum;
    if (per_view != nullptr) per_view->push_back(sum);
  }
  *cost = total;
  return true;
}

// PnP of every view through `camera`; false when a view cannot be posed.
bool PoseViews(const CameraModel& camera, std::vector<ViewData>* views) {
  for (ViewData& v : *views) {
    std::string unused;
    if (!EstimatePoseFromRays(camera, v.in_target, v.uv, v.ids, &v.pose,
                              &unused)) {
      return false;
    }
  }
  return true;
}

// The image centre, camera->distortion and the focal length (fields of
// view of 60 to 240 deg over the image diagonal) whose PnP of the first
// views fits best.
bool InitialCamera(std::vector<ViewData>* views, CameraModel* camera) {
  CameraModel c = *camera;
  c.cx = 0.5 * (c.width - 1);
  c.cy = 0.5 * (c.height - 1);
  const double half_diagonal = 0.5 * std::hypot(c.width, c.height);
  std::vector<ViewData> probe(views->begin(),
                              views->begin() + std::min<size_t>(8, views->size()));
  double best = std::numeric_limits<double>::infinity(), best_f = 0.0;
  for (double half_fov = 30.0; half_fov <= 120.0; half_fov += 5.0) {
    CameraModel unit = c;
    unit.fx = unit.fy = 1.0;
    unit.cx = unit.cy = 0.0;
    const double a = half_fov * M_PI / 180.0;
    Eigen::Vector2d m;
    if (!Project(unit, Eigen::Vector3d(std::sin(a), 0.0, std::cos(a)), &m) ||
        !(m.x() > 0.0)) {
      continue;
    }
    c.fx = c.fy = half_diagonal / m.x();
    double cost;
    if (PoseViews(c, &probe) && TotalCost(c, probe, &cost, nullptr) &&
        cost < best) {
      best = cost;
      best_f = c.fx;
    }
  }
  if (!(best_f > 0.0)) return false;
  c.fx = c.fy = best_f;
  if (!PoseViews(c, views)) return false;
  *camera = c;
  return true;
}

// The normal equations of one Levenberg-Marquardt step, the camera's
// block (4 + n) kept and each view's pose (6) kept apart.
struct Normal {
  Eigen::MatrixXd a;
  Eigen::VectorXd g;
  std::vector<Eigen::MatrixXd> b;  // camera x pose, per view
  std::vector<Matrix6d> d;
  std::vector<Vector6d> gv;
};

bool BuildNormal(const CameraModel& camera, const std::vector<ViewData>& views,
                 int nc, Normal* n) {
  const double k[4] = {camera.fx, camera.fy, camera.cx, camera.cy};
  const Eigen::Matrix<double, 8, 1> dist = PaddedDistortion(camera);
  n->a = Eigen::MatrixXd::Zero(nc, nc);
  n->g = Eigen::VectorXd::Zero(nc);
  n->b.assign(views.size(), Eigen::MatrixXd::Zero(nc, 6));
  n->d.assign(views.size(), Matrix6d::Zero());
  n->gv.assign(views.size(), Vector6d::Zero());
  for (size_t v = 0; v < views.size(); ++v) {
    const ViewData& view = views[v];
    for (size_t i = 0; i < view.uv.size(); ++i) {
      const Eigen::Vector3d p = view.pose * view.in_target[i];
      double uv[2], d_intrinsics[8], d_distortion[16];
      ProjectionPointJacobian dp;
      if (!ProjectWithJacobian(camera.model, k, dist.data(), p, uv, &dp,
                               d_intrinsics, d_distortion)) {
        return false;
      }
      Eigen::MatrixXd jc(2, nc);
      for (int r = 0; r < 2; ++r) {
        for (int j = 0; j < 4; ++j) jc(r, j) = d_intrinsics[4 * r + j];
        for (int j = 4; j < nc; ++j) jc(r, j) = d_distortion[8 * r + j - 4];
      }
      Eigen::Matrix<double, 2, 6> jv;
      jv.leftCols<3>() = -dp * Hat(p - view.pose.translation);
      jv.rightCols<3>() = dp;
      const Eigen::Vector2d r(uv[0] - view.uv[i].x(), uv[1] - view.uv[i].y());
      n->a += jc.transpose() * jc;
      n->g += jc.transpose() * r;
      n->b[v] += jc.transpose() * jv;
      n->d[v] += jv.transpose() * jv;
      n->gv[v] += jv.transpose() * r;
    }
  }
  return true;
}

// The reduced camera system S = A - sum B D^-1 B^T (diagonals scaled by
// 1 + lambda) and its right-hand side; the view steps from the camera's.
void SolveStep(const Normal& n, double lambda, Eigen::VectorXd* dc,
               std::vector<Vector6d>* dv, Eigen::MatrixXd* reduced) {
  Eigen::MatrixXd s = n.a;
  s.diagonal() *= 1.0 + lambda;
  Eigen::VectorXd rhs = -n.g;
  std::vector<Matrix6d> d_inv(n.d.size());
  for (size_t v = 0; v < n.d.size(); ++v) {
    Matrix6d d = n.d[v];
    d.diagonal() *= 1.0 + lambda;
    d_inv[v] = d.inverse();
    s -= n.b[v] * d_inv[v] * n.b[v].transpose();
    rhs += n.b[v] * d_inv[v] * n.gv[v];
  }
  *dc = s.ldlt().solve(rhs);
  dv->resize(n.d.size());
  for (size_t v = 0; v < n.d.size(); ++v) {
    (*dv)[v] = d_inv[v] * (-n.gv[v] - n.b[v].transpose() * *dc);
  }
  if (reduced != nullptr) *reduced = s;
}

void Apply(const Eigen::VectorXd& dc, const std::vector<Vector6d>& dv,
           CameraModel* camera, std::vector<ViewData>* views) {
  camera->fx += dc[0];
  camera->fy += dc[1];
  camera->cx += dc[2];
  camera->cy += dc[3];
  for (int i = 4; i < dc.size(); ++i) camera->distortion[i - 4] += dc[i];
  for (size_t v = 0; v < views->size(); ++v) {
    Rigid3d& pose = (*views)[v].pose;
    pose.rotation = Eigen::Quaterniond(ExpSO3(dv[v].head<3>()) *
                                       pose.RotationMatrix());
    pose.translation += dv[v].tail<3>();
  }
}

// Levenberg-Marquardt from *camera and the views' poses; the final cost
// (infinite when the start is outside the model).
double Solve(CameraModel* c, std::vector<ViewData>* views) {
  std::vector<ViewData>& data = *views;
  const int nc = 4 + static_cast<int>(c->distortion.size());
  double cost;
  if (!TotalCost(*c, data, &cost, nullptr)) {
    return std::numeric_limits<double>::infinity();
  }
  double lambda = 1e-4;
  Normal n;
  for (int iteration = 0; iteration < 200 && lambda < 1e12; ++iteration) {
    if (!BuildNormal(*c, data, nc, &n)) break;
    bool improved = false;
    while (!improved && lambda < 1e12) {
      Eigen::VectorXd dc;
      std::vector<Vector6d> dv;
      SolveStep(n, lambda, &dc, &dv, nullptr);
      CameraModel next = *c;
      std::vector<ViewData> moved = data;
      Apply(dc, dv, &next, &moved);
      double next_cost;
      if (dc.allFinite() && TotalCost(next, moved, &next_cost, nullptr) &&
          next_cost < cost) {
        const bool converged = cost - next_cost <= 1e-12 * cost;
        *c = next;
        data.swap(moved);
        cost = next_cost;
        lambda = std::max(0.1 * lambda, 1e-12);
        improved = true;
        if (converged) lambda = 1e12;
      } else {
        lambda *= 10.0;
      }
    }
  }
  return cost;
}

}  // namespace

bool CalibrateWideAngle(const std::vector<Eigen::Vector3d>& points,
                        const std::vector<std::vector<CornerObservation>>& views,
                        CameraModel* camera, IntrinsicsSummary* summary,
                        std::string* error) {
  std::vector<ViewData> data;
  int corners = 0;
  for (const std::vector<CornerObservation>& view : views) {
    ViewData v;
    for (const CornerObservation& c : view) {
      if (c.id < 0 || c.id >= static_cast<int>(points.size())) continue;
      v.in_target.push_back(points[c.id]);
      v.uv.push_back(c.uv);
      v.ids.push_back(c.id);
    }
    corners += static_cast<int>(v.uv.size());
    data.push_back(v);
  }
  // From each start (the model's InitialDistortion; for the double
  // sphere, whose xi and alpha trade against the focal length, a few),
  // the solution of the lowest cost.
  std::vector<std::vector<double>> starts = {InitialDistortion(camera->model)};
  if (camera->model == CameraModelType::kDoubleSphere) {
    starts = {{0.0, 0.5}, {-0.3, 0.55}, {-0.3, 0.65}, {0.3, 0.55}, {0.3, 0.65}};
  }
  CameraModel c;
  double cost = std::numeric_limits<double>::infinity();
  for (const std::vector<double>& start : starts) {
    CameraModel trial = *camera;
    trial.distortion = start;
    std::vector<ViewData> posed = data;
    if (!InitialCamera(&posed, &trial)) continue;
    const double trial_cost = Solve(&trial, &posed);
    if (trial_cost < cost) {
      cost = trial_cost;
      c = trial;
      data.swap(posed);
    }
  }
  if (!std::isfinite(cost)) {
    *error = std::string("intrinsics calibration of the ") +
             CameraModelName(camera->model) +
             " camera found no focal length that poses every view";
    return false;
  }
  const int nc = 4 + static_cast<int>(c.distortion.size());
  Normal n;
  std::vector<double> per_view;
  if (!TotalCost(c, data, &cost, &per_view) || !BuildNormal(c, data, nc, &n) ||
      !(c.fx > 0.0) || !(c.fy > 0.0)) {
    *error = "intrinsics calibration did not converge (non-finite or "
             "non-positive focal length)";
    return false;
  }
  // The camera block of the inverse normal matrix is the reduced system's
  // inverse, scaled by the residual variance per degree of freedom.
  Eigen::VectorXd unused_dc;
  std::vector<Vector6d> unused_dv;
  Eigen::MatrixXd reduced;
  SolveStep(n, 0.0, &unused_dc, &unused_dv, &reduced);
  const int dof = 2 * corners - nc - 6 * static_cast<int>(data.size());
  const double variance = dof > 0 ? cost / dof : 0.0;
  const Eigen::MatrixXd covariance =
      variance * reduced.ldlt().solve(Eigen::MatrixXd::Identity(nc, nc));
  *camera = c;
  summary->rms_px = std::sqrt(cost / std::max(corners, 1));
  summary->per_view_rms_px.clear();
  for (size_t v = 0; v < data.size(); ++v) {
    summary->per_view_rms_px.push_back(
        std::sqrt(per_view[v] / std::max<size_t>(data[v].uv.size(), 1)));
  }
  summary->parameters.clear();
  const std::vector<std::string> names =
      DistortionNames(c.model, c.distortion.size());
  const char* const kIntrinsics[4] = {"fx", "fy", "cx", "cy"};
  const double values[4] = {c.fx, c.fy, c.cx, c.cy};
  for (int i = 0; i < nc; ++i) {
    IntrinsicUncertainty p;
    p.name = i < 4 ? kIntrinsics[i] : names[i - 4];
    p.value = i < 4 ? values[i] : c.distortion[i - 4];
    p.stddev = std::sqrt(std::max(covariance(i, i), 0.0));
    summary->parameters.push_back(p);
  }
  summary->covariance = covariance;
  return true;
}

}  // namespace internal
}  // namespace handeye
