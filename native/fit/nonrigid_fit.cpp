#include "fit/nonrigid_fit.h"

#include <Eigen/LU>  // determinant
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "rig/muscle_placement.h"  // vertex_normals

namespace fapmuscle {
namespace {

// Pulls every vertex weakly toward where it is, so parts of the template with neither data nor
// landmarks keep the system definite (relative to the membrane weight).
constexpr double kAnchorFraction = 1e-6;

void check_polygons(const std::vector<std::vector<int>>& polygons, Eigen::Index n,
                    const char* what) {
  for (size_t p = 0; p < polygons.size(); ++p) {
    if (polygons[p].size() < 3)
      throw std::invalid_argument(std::string(what) + ": polygon " + std::to_string(p) +
                                  " has fewer than 3 corners");
    for (int v : polygons[p])
      if (v < 0 || v >= n)
        throw std::invalid_argument(std::string(what) + ": polygon " + std::to_string(p) +
                                    " uses vertex " + std::to_string(v) + ", the mesh has " +
                                    std::to_string(n));
  }
}

double lerp_geometric(double a, double b, double t) {
  return a > 0 && b > 0 ? a * std::pow(b / a, t) : a + (b - a) * t;
}

struct Match {
  int vertex;
  Eigen::Vector3d point;
  double weight;
};

// For each data vertex: the nearest target vertex, moved onto its tangent plane (at most one
// local edge away), kept when near enough, facing the same way and not on an open boundary.
std::vector<Match> correspondences(const NonrigidFitData& d, const RowPoints& x,
                                   const RowPoints& normals, double reject) {
  const double cos_max = std::cos(d.settings.reject_angle_deg * M_PI / 180.0);
  std::vector<Match> out;
  out.reserve(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    if (!d.data_mask[i]) continue;
    const Eigen::Vector3d q = x.row(i).transpose();
    if (d.template_boundary[i]) {
      const int r = d.rim_grid ? d.rim_grid->nearest(q, reject) : -1;
      if (r >= 0)
        out.push_back(
            {static_cast<int>(i), d.target_rims.row(r).transpose(), d.settings.rim_weight});
      continue;
    }
    const int v = d.grid->nearest(q, reject);
    if (v < 0 || d.target_boundary[v]) continue;
    const Eigen::Vector3d n = d.target_normals.row(v).transpose();
    if (n.dot(normals.row(i).transpose()) < cos_max) continue;
    const Eigen::Vector3d t = d.target.row(v).transpose();
    Eigen::Vector3d slide = (q - t) - (q - t).dot(n) * n;
    const double reach = d.target_spacing[v];
    if (slide.norm() > reach) slide *= reach / slide.norm();
    const Eigen::Vector3d c = t + slide;
    if ((c - q).norm() > reject) continue;
    out.push_back({static_cast<int>(i), c, 1.0});
  }
  return out;
}

// Weighted similarity (Umeyama) taking src onto dst: dst ~= s R src + t.
void weighted_similarity(const std::vector<Eigen::Vector3d>& src,
                         const std::vector<Eigen::Vector3d>& dst, const std::vector<double>& w,
                         double& s, Eigen::Matrix3d& r, Eigen::Vector3d& t) {
  double wsum = 0;
  Eigen::Vector3d ms = Eigen::Vector3d::Zero(), md = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < src.size(); ++k) wsum += w[k], ms += w[k] * src[k], md += w[k] * dst[k];
  ms /= wsum, md /= wsum;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double var = 0;
  for (size_t k = 0; k < src.size(); ++k) {
    cov += w[k] * (dst[k] - md) * (src[k] - ms).transpose();
    var += w[k] * (src[k] - ms).squaredNorm();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) fix(2, 2) = -1;
  r = svd.matrixU() * fix * svd.matrixV().transpose();
  s = var > 0 ? (svd.singularValues().asDiagonal() * fix).trace() / var : 1.0;
  t = md - s * r * ms;
}

double rms(const std::vector<Match>& m, const RowPoints& x) {
  if (m.empty()) return 0;
  double sum = 0;
  for (const Match& k : m) sum += (x.row(k.vertex).transpose() - k.point).squaredNorm();
  return std::sqrt(sum / m.size());
}

// The similarity stage: global ICP rounds of one scaled rotation for the whole template.
void similarity_stage(const NonrigidFitData& d, const std::vector<FitLandmark>& lms, double size,
                      RowPoints& x, NonrigidFitReport& report) {
  const double reject = d.settings.reject_distance_start * size;
  for (int it = 0; it < d.settings.similarity_iterations; ++it) {
    const std::vector<Match> m =
        correspondences(d, x, vertex_normals(x, d.template_polygons), reject);
    std::vector<Eigen::Vector3d> src, dst;
    std::vector<double> w;
    for (const Match& k : m)
      src.push_back(x.row(k.vertex)), dst.push_back(k.point), w.push_back(k.weight);
    // Landmarks together weigh as much as the whole surface: they place it, the surface
    // refines. Each the same here, whatever its weight in the bending stage: one point the
    // user fixed must not swing the whole template about itself.
    const double lw =
        m.empty() ? 1.0 : static_cast<double>(m.size()) / std::max<size_t>(1, lms.size());
    for (const FitLandmark& l : lms)
      src.push_back(x.row(l.vertex)), dst.push_back(l.target), w.push_back(lw);
    if (src.size() < 3) break;
    double s;
    Eigen::Matrix3d r;
    Eigen::Vector3d t;
    weighted_similarity(src, dst, w, s, r, t);
    x = ((s * x * r.transpose()).rowwise() + t.transpose()).eval();
    report.similarity_scale *= s;
    ++report.iterations;
  }
}

// Per-vertex scaled rotations best taking the rest edges onto the current ones.
std::vector<Eigen::Matrix3d> local_similarities(const NonrigidFitData& d, const RowPoints& rest,
                                                const RowPoints& x) {
  const Eigen::Index n = x.rows();
  std::vector<Eigen::Matrix3d> cov(n, Eigen::Matrix3d::Zero());
  std::vector<double> var(n, 0.0);
  for (const auto& [i, j] : d.edges) {
    const Eigen::Vector3d e0 = (rest.row(i) - rest.row(j)).transpose();
    const Eigen::Vector3d e = (x.row(i) - x.row(j)).transpose();
    const Eigen::Matrix3d c = e * e0.transpose();
    cov[i] += c, cov[j] += c;
    var[i] += e0.squaredNorm(), var[j] += e0.squaredNorm();
  }
  const double lo = 1.0 / d.settings.max_scale, hi = d.settings.max_scale;
  std::vector<Eigen::Matrix3d> out(n, Eigen::Matrix3d::Identity());
  for (Eigen::Index i = 0; i < n; ++i) {
    if (var[i] <= 0) continue;
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov[i], Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
    if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) fix(2, 2) = -1;
    const Eigen::Matrix3d r = svd.matrixU() * fix * svd.matrixV().transpose();
    const double s = std::clamp((svd.singularValues().asDiagonal() * fix).trace() / var[i], lo, hi);
    out[i] = s * r;
  }
  return out;
}

}  // namespace

void nonrigid_fit_precomputation(const RowPoints& template_vertices,
                                 const std::vector<std::vector<int>>& template_polygons,
                                 const std::vector<char>& data_mask,
                                 const RowPoints& target_vertices,
                                 const std::vector<std::vector<int>>& target_polygons,
                                 const NonrigidFitSettings& settings, NonrigidFitData& data) {
  const Eigen::Index nt = template_vertices.rows(), nv = target_vertices.rows();
  if (nt < 3 || nv < 3)
    throw std::invalid_argument("fit: the template and the target need vertices");
  if (!template_vertices.allFinite() || !target_vertices.allFinite())
    throw std::invalid_argument("fit: a vertex position is not finite");
  if (!data_mask.empty() && static_cast<Eigen::Index>(data_mask.size()) != nt)
    throw std::invalid_argument("fit: the data mask has " + std::to_string(data_mask.size()) +
                                " entries for " + std::to_string(nt) + " template vertices");
  check_polygons(template_polygons, nt, "fit template");
  check_polygons(target_polygons, nv, "fit target");
  if (settings.stiffness_steps < 1 || settings.iterations_per_step < 1 ||
      !(settings.max_scale >= 1))
    throw std::invalid_argument("fit: the stiffness schedule needs a step and an iteration");

  data.settings = settings;
  data.template_rest = template_vertices;
  data.template_polygons = template_polygons;
  data.data_mask = data_mask.empty() ? std::vector<char>(nt, 1) : data_mask;
  data.target = target_vertices;
  data.size =
      (template_vertices.colwise().maxCoeff() - template_vertices.colwise().minCoeff()).norm();

  std::map<std::pair<int, int>, int> edge_uses;
  for (const auto& p : template_polygons)
    for (size_t k = 0; k < p.size(); ++k) {
      const int a = p[k], b = p[(k + 1) % p.size()];
      edge_uses[{std::min(a, b), std::max(a, b)}]++;
    }
  data.edges.clear();
  for (const auto& [e, uses] : edge_uses) data.edges.push_back(e);
  std::vector<Eigen::Triplet<double>> trip;
  for (const auto& [i, j] : data.edges) {
    trip.emplace_back(i, i, 1.0), trip.emplace_back(j, j, 1.0);
    trip.emplace_back(i, j, -1.0), trip.emplace_back(j, i, -1.0);
  }
  data.laplacian.resize(nt, nt);
  data.laplacian.setFromTriplets(trip.begin(), trip.end());

  data.target_normals = vertex_normals(target_vertices, target_polygons);
  data.target_boundary.assign(nv, 0);
  std::vector<double> length(nv, 0.0);
  std::vector<int> count(nv, 0);
  std::map<std::pair<int, int>, int> target_edges;
  for (const auto& p : target_polygons)
    for (size_t k = 0; k < p.size(); ++k) {
      const int a = p[k], b = p[(k + 1) % p.size()];
      target_edges[{std::min(a, b), std::max(a, b)}]++;
    }
  for (const auto& [e, uses] : target_edges) {
    const double l = (target_vertices.row(e.first) - target_vertices.row(e.second)).norm();
    for (int v : {e.first, e.second}) {
      length[v] += l, ++count[v];
      if (uses == 1) data.target_boundary[v] = 1;
    }
  }
  data.target_spacing.assign(nv, 0.0);
  for (Eigen::Index v = 0; v < nv; ++v)
    if (count[v]) data.target_spacing[v] = length[v] / count[v];
  data.grid = std::make_unique<PointGrid>(data.target, settings.reject_distance_end * data.size);
  data.target_rim_index.clear();
  for (Eigen::Index v = 0; v < nv; ++v)
    if (data.target_boundary[v]) data.target_rim_index.push_back(static_cast<int>(v));
  data.target_rims.resize(data.target_rim_index.size(), 3);
  for (size_t k = 0; k < data.target_rim_index.size(); ++k)
    data.target_rims.row(k) = target_vertices.row(data.target_rim_index[k]);
  data.rim_grid.reset();
  if (data.target_rims.rows())
    data.rim_grid =
        std::make_unique<PointGrid>(data.target_rims, settings.reject_distance_end * data.size);
  data.template_boundary.assign(nt, 0);
  for (const auto& [e, uses] : edge_uses)
    if (uses == 1) data.template_boundary[e.first] = data.template_boundary[e.second] = 1;
}

namespace {
double diagonal(const RowPoints& x) {
  return (x.colwise().maxCoeff() - x.colwise().minCoeff()).norm();
}

const RowPoints& start_of(const NonrigidFitData& d, const RowPoints* start) {
  if (!start) return d.template_rest;
  if (start->rows() != d.template_rest.rows() || !start->allFinite())
    throw std::invalid_argument("fit: the start has " + std::to_string(start->rows()) +
                                " positions for " + std::to_string(d.template_rest.rows()) +
                                " template vertices, or one is not finite");
  return *start;
}

void check_landmarks(const NonrigidFitData& d, const std::vector<FitLandmark>& landmarks) {
  for (const FitLandmark& l : landmarks)
    if (l.vertex < 0 || l.vertex >= d.template_rest.rows() || !l.target.allFinite())
      throw std::invalid_argument("fit: landmark on template vertex " + std::to_string(l.vertex) +
                                  " is out of range or not finite");
}

void final_report(const NonrigidFitData& d, const RowPoints& x, double size,
                  NonrigidFitReport& report) {
  const double reach = d.settings.reject_distance_end * size;
  const std::vector<Match> m = correspondences(d, x, vertex_normals(x, d.template_polygons), reach);
  report.residual = rms(m, x);
  const long data_count = std::count(d.data_mask.begin(), d.data_mask.end(), 1);
  report.accepted = data_count ? static_cast<double>(m.size()) / data_count : 0.0;
  // The other way round: how much of the target the template reaches (a template too small
  // matches well but covers little).
  const PointGrid fitted(x, reach);
  long covered = 0;
  for (Eigen::Index v = 0; v < d.target.rows(); ++v)
    covered += fitted.nearest(d.target.row(v).transpose(), reach) >= 0;
  report.coverage = static_cast<double>(covered) / d.target.rows();
}
}  // namespace

RowPoints similarity_fit(const NonrigidFitData& d, const std::vector<FitLandmark>& landmarks,
                         NonrigidFitReport& report, const RowPoints* start) {
  check_landmarks(d, landmarks);
  report = NonrigidFitReport{};
  RowPoints x = start_of(d, start);
  const double size = diagonal(x);
  similarity_stage(d, landmarks, size, x, report);
  final_report(d, x, size, report);
  return x;
}

RowPoints nonrigid_fit_solve(const NonrigidFitData& d, const std::vector<FitLandmark>& landmarks,
                             NonrigidFitReport& report, const RowPoints* start) {
  const Eigen::Index n = d.template_rest.rows();
  check_landmarks(d, landmarks);
  report = NonrigidFitReport{};
  RowPoints x = start_of(d, start);
  const double size = diagonal(x);
  similarity_stage(d, landmarks, size, x, report);
  const RowPoints rest = x;

  const NonrigidFitSettings& s = d.settings;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  Eigen::SparseMatrix<double> eye(n, n);
  eye.setIdentity();
  solver.analyzePattern(d.laplacian + eye);
  std::vector<Match> m;
  for (int step = 0; step < s.stiffness_steps; ++step) {
    const double t = s.stiffness_steps > 1 ? double(step) / (s.stiffness_steps - 1) : 1.0;
    const double alpha = lerp_geometric(s.stiffness_start, s.stiffness_end, t);
    const double reject = lerp_geometric(s.reject_distance_start, s.reject_distance_end, t) * size;
    const double lw = lerp_geometric(s.landmark_weight_start, s.landmark_weight_end, t);
    for (int it = 0; it < s.iterations_per_step; ++it) {
      m = correspondences(d, x, vertex_normals(x, d.template_polygons), reject);
      const std::vector<Eigen::Matrix3d> sim = local_similarities(d, rest, x);
      Eigen::VectorXd diag = Eigen::VectorXd::Constant(n, kAnchorFraction * alpha);
      RowPoints rhs = kAnchorFraction * alpha * x;
      for (const auto& [i, j] : d.edges) {
        const Eigen::Vector3d e0 = (rest.row(i) - rest.row(j)).transpose();
        const Eigen::Vector3d target_edge = 0.5 * (sim[i] + sim[j]) * e0;
        rhs.row(i) += alpha * target_edge.transpose();
        rhs.row(j) -= alpha * target_edge.transpose();
      }
      for (const Match& k : m)
        diag[k.vertex] += k.weight, rhs.row(k.vertex) += k.weight * k.point.transpose();
      for (const FitLandmark& l : landmarks) {
        const double w = l.weight * (l.fixed ? s.landmark_weight_start : lw);
        diag[l.vertex] += w, rhs.row(l.vertex) += w * l.target.transpose();
      }
      Eigen::SparseMatrix<double> a = alpha * d.laplacian;
      a += Eigen::SparseMatrix<double>(diag.asDiagonal());
      solver.factorize(a);
      if (solver.info() != Eigen::Success)
        throw std::runtime_error("fit: the system did not factor");
      x = solver.solve(Eigen::MatrixXd(rhs));
      ++report.iterations;
    }
  }
  final_report(d, x, size, report);
  return x;
}

}  // namespace fapmuscle
