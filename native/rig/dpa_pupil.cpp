// Eyeball geometry (centre, radius, gaze, iris and pupil rings) and pupil dilation (eq. 7).
#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "rig/dpa_eyes.h"

namespace fapmuscle {

namespace {

/// Sorted distinct values (merged within tol).
std::vector<double> rings(std::vector<double> v, double tol) {
  std::sort(v.begin(), v.end());
  std::vector<double> out;
  for (double x : v)
    if (out.empty() || x - out.back() > tol) out.push_back(x);
  return out;
}

}  // namespace

EyeballShape eyeball_shape(const MatX3& verts, const std::vector<std::vector<int>>&) {
  EyeballShape s;
  const int n = static_cast<int>(verts.rows());
  if (n < 4) return s;
  // Least-squares sphere: |p|^2 = 2 c.p + (r^2 - |c|^2) is linear in c and that constant, and
  // unlike the centroid it is not pulled forward by the denser rings of the iris.
  Eigen::MatrixXd A(n, 4);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    A.row(i) << 2 * verts(i, 0), 2 * verts(i, 1), 2 * verts(i, 2), 1.0;
    b[i] = verts.row(i).squaredNorm();
  }
  const Eigen::Vector4d sol = A.colPivHouseholderQr().solve(b);
  s.centre = sol.head<3>();
  if (!s.centre.allFinite()) s.centre = verts.colwise().mean().transpose();
  // The front pole: the vertex farthest forward (-Y); the gaze runs from the centre to it.
  int front = 0;
  for (int i = 1; i < n; ++i)
    if (verts(i, 1) < verts(front, 1)) front = i;
  std::vector<double> dist(n), psi(n);
  for (int i = 0; i < n; ++i) dist[i] = (verts.row(i).transpose() - s.centre).norm();
  std::vector<double> sorted = dist;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  s.radius = sorted[n / 2];
  if (!(s.radius > 0)) return s;
  s.gaze = (verts.row(front).transpose() - s.centre).normalized();
  for (int i = 0; i < n; ++i) {
    const Vec3 d = verts.row(i).transpose() - s.centre;
    psi[i] = std::acos(std::clamp(d.normalized().dot(s.gaze), -1.0, 1.0));
  }

  // 1. A cornea bulge or a recessed iris disc: the front cap off the sphere ends at the iris edge.
  double off_edge = 0;
  for (int i = 0; i < n; ++i)
    if (psi[i] < 70 * M_PI / 180 && std::abs(dist[i] - s.radius) > 0.01 * s.radius)
      off_edge = std::max(off_edge, psi[i]);
  // 2. The rings of the front cap: the iris and pupil edges are where the ring spacing changes.
  std::vector<double> front_psi;
  for (int i = 0; i < n; ++i)
    if (psi[i] < 80 * M_PI / 180 && psi[i] > 1e-6) front_psi.push_back(psi[i]);
  const std::vector<double> r = rings(front_psi, 1e-4);
  double iris = off_edge, pupil = 0;
  if (r.size() >= 4) {
    // Spacing changes (> 10% between neighbouring gaps) mark region edges.
    std::vector<double> edges;
    for (size_t i = 1; i + 1 < r.size(); ++i) {
      const double before = r[i] - r[i - 1], after = r[i + 1] - r[i];
      const double ratio = std::max(before, after) / std::max(1e-12, std::min(before, after));
      if (ratio > 1.1) edges.push_back(r[i]);
    }
    if (iris == 0 && !edges.empty()) iris = edges.back() < 60 * M_PI / 180 ? edges.back() : 0;
    for (double e : edges)
      if (e < iris * 0.9) pupil = std::max(pupil, e);
  }
  if (iris > 0) {
    s.iris_radius = s.radius * std::sin(iris);
    s.pupil_radius = pupil > 0 ? s.radius * std::sin(pupil) : 0.4 * s.iris_radius;
    s.has_iris = true;
  }
  return s;
}

void dilate_pupil(const EyeballShape& eye, double new_pupil, const MatX3& rest, MatX3& out) {
  if (!eye.has_iris) return;
  const double Re = eye.radius;
  const double phi_i = std::asin(std::min(1.0, eye.iris_radius / Re));
  const double phi_p = std::asin(std::min(1.0, eye.pupil_radius / Re));
  const double rp = std::clamp(new_pupil, 0.02 * eye.iris_radius, 0.98 * eye.iris_radius);
  const double phi_q = std::asin(std::min(1.0, rp / Re));
  for (int v = 0; v < rest.rows(); ++v) {
    const Vec3 d = rest.row(v).transpose() - eye.centre;
    const double len = d.norm();
    if (len == 0) continue;
    const double psi = std::acos(std::clamp(d.dot(eye.gaze) / len, -1.0, 1.0));
    if (psi >= phi_i || psi == 0) continue;
    const double mapped = psi <= phi_p ? psi * phi_q / phi_p
                                       : phi_q + (psi - phi_p) * (phi_i - phi_q) / (phi_i - phi_p);
    // Turn d about (gaze x d) from psi to mapped, keeping its length.
    const Vec3 axis = eye.gaze.cross(d).normalized();
    const Vec3 turned = Eigen::AngleAxisd(mapped - psi, axis) * d;
    out.row(v) = (eye.centre + turned).transpose();
  }
}

}  // namespace fapmuscle
