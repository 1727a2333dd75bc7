#include "rig/skin_solver.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <thread>

#include "rig/mesh_topology.h"
#include "rig/virtual_threads.h"
#include "skin_test_meshes.h"

namespace fapmuscle {
namespace {

using testing::grid;
using testing::uv_sphere;

// The settings these tests are written for: a unit data weight and every vertex solved (the
// rig's defaults weigh the data 100 times and hold skin far from driven skin).
SkinSettings bare_settings() {
  SkinSettings s;
  s.data_weight = 1.0;
  s.free_radius = 0.0;
  return s;
}

MatX3 perturbed(const MatX3& rest, double amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  MatX3 x = rest;
  for (int i = 0; i < x.rows(); ++i)
    for (int c = 0; c < 3; ++c) x(i, c) += u(rng);
  return x;
}

// Threads around the z axis (along the sphere's latitude rings).
std::vector<Thread> ring_threads(const SkinMesh& mesh) {
  MeshTopology topo(mesh);
  MatX3 dir = MatX3::Zero(mesh.rest.rows(), 3);
  for (int v = 0; v < dir.rows(); ++v) dir.row(v) << -mesh.rest(v, 1), mesh.rest(v, 0), 0.0;
  return virtual_threads(topo, mesh.rest, dir, 0.7);
}

struct Rig {
  SkinMesh mesh;
  Eigen::VectorXi region;
  Eigen::VectorXd weight;
  std::vector<int> pinned;
  std::vector<Thread> threads;
  SkinSettings settings = bare_settings();
  SkinSolver make() const { return SkinSolver(mesh, region, weight, pinned, threads, settings); }
};

// A sphere with mixed regions, a few weighted (muscle-driven) and pinned vertices, and threads.
Rig sphere_setup() {
  Rig s;
  s.mesh = uv_sphere(16, 12, 2.0);
  const int n = static_cast<int>(s.mesh.rest.rows());
  s.region = Eigen::VectorXi::Zero(n);
  for (int v = 0; v < n; ++v) s.region[v] = v % 3 == 0 ? kLips : (v % 3 == 1 ? kCheeks : kOther);
  s.settings.regions[kLips] = {2.0, 0.7, 0.4, 1.0};
  s.settings.regions[kCheeks] = {0.5, 0.3, 0.1, 1.0};
  s.weight = Eigen::VectorXd::Zero(n);
  for (int v = 0; v < n; v += 7) s.weight[v] = 1.0 + (v % 5);
  s.pinned = {n - 1, n - 2};  // both poles
  s.threads = ring_threads(s.mesh);
  EXPECT_GT(s.threads.size(), 100u);
  return s;
}

TEST(SkinSolver, GradientMatchesCentralDifferences) {
  Rig s = sphere_setup();
  s.settings.regions[kOther].rest_scale = 1.1;  // off-rest lengths somewhere
  const SkinSolver solver = s.make();
  const MatX3 target = perturbed(s.mesh.rest, 0.3, 1);
  MatX3 x = perturbed(s.mesh.rest, 0.2, 2);
  MatX3 g;
  solver.energy(target, x, &g);
  const double h = 1e-6;
  for (int v = 0; v < x.rows(); v += 5)
    for (int c = 0; c < 3; ++c) {
      const double keep = x(v, c);
      x(v, c) = keep + h;
      const double ep = solver.energy(target, x);
      x(v, c) = keep - h;
      const double em = solver.energy(target, x);
      x(v, c) = keep;
      const double fd = (ep - em) / (2 * h);
      EXPECT_NEAR(g(v, c), fd, 1e-6 * (1 + std::abs(fd))) << "vertex " << v << " coord " << c;
    }
}

TEST(SkinSolver, RestIsAZeroEnergyFixedPoint) {
  const Rig s = sphere_setup();
  const SkinSolver solver = s.make();
  MatX3 g;
  EXPECT_NEAR(solver.energy(s.mesh.rest, s.mesh.rest, &g), 0.0, 1e-20);
  EXPECT_LT(g.cwiseAbs().maxCoeff(), 1e-12);
  MatX3 x = s.mesh.rest;
  const SolveReport r = solver.solve(s.mesh.rest, x);
  EXPECT_EQ(r.iterations, 0);  // converged before any solve
  EXPECT_LT((x - s.mesh.rest).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(r.energy, 1e-20);
}

TEST(SkinSolver, PinnedVerticesLandExactlyOnTarget) {
  const Rig s = sphere_setup();
  const SkinSolver solver = s.make();
  MatX3 target = s.mesh.rest;
  for (int v : s.pinned) target.row(v) += Eigen::RowVector3d(0.1, -0.2, 0.3);
  MatX3 x = s.mesh.rest;
  solver.solve(target, x);
  for (int v : s.pinned) EXPECT_EQ(x.row(v), target.row(v)) << "pinned vertex " << v;
  for (int v : s.pinned) EXPECT_FALSE(solver.is_free(v));
  // The skin follows: the pinned pole's neighbours moved toward its displacement.
  EXPECT_GT((x - s.mesh.rest).row(0).dot(Eigen::RowVector3d(0.1, -0.2, 0.3)), 0.0);
}

TEST(SkinSolver, ConvergesToAStationaryPointAndEnergyDecreases) {
  Rig s = sphere_setup();
  s.settings.tolerance = 0;
  s.settings.max_iterations = 1;
  const SkinSolver one_step = s.make();
  const MatX3 target = perturbed(s.mesh.rest, 0.3, 3);
  MatX3 x = s.mesh.rest;
  double previous = one_step.energy(target, x);
  for (int it = 0; it < 50; ++it) {
    one_step.solve(target, x);
    const double e = one_step.energy(target, x);
    EXPECT_LE(e, previous * (1 + 1e-12)) << "iteration " << it;
    previous = e;
  }
  s.settings.max_iterations = 20000;
  s.settings.tolerance = 1e-11;
  const SkinSolver solver = s.make();
  const SolveReport r = solver.solve(target, x);
  EXPECT_LT(r.iterations, 20000);
  MatX3 g;
  const double e = solver.energy(target, x, &g);
  EXPECT_NEAR(r.energy, e, 1e-12 * (1 + e));
  for (int v = 0; v < x.rows(); ++v)
    if (solver.is_free(v)) EXPECT_LT(g.row(v).norm(), 1e-7) << "vertex " << v;
}

// A cold frame that takes the plain iteration many steps: every 7th vertex pulled outward, from
// rest.
MatX3 bulge_target(const SkinMesh& mesh) {
  MatX3 target = mesh.rest;
  for (int v = 0; v < target.rows(); v += 7) target.row(v) *= 1.3;
  return target;
}

TEST(SkinSolver, AndersonReachesThePlainAnswerInFewerIterations) {
  Rig s = sphere_setup();
  const MatX3 target = bulge_target(s.mesh);
  s.settings.anderson_window = 0;
  s.settings.max_iterations = 3000;
  s.settings.tolerance = 1e-12;
  MatX3 reference = s.mesh.rest;
  const SolveReport converged = s.make().solve(target, reference);
  ASSERT_LT(converged.iterations, 3000);

  s.settings.max_iterations = 500;
  s.settings.tolerance = 1e-5;
  MatX3 plain = s.mesh.rest;
  const SolveReport p = s.make().solve(target, plain);
  s.settings.anderson_window = 4;
  MatX3 accelerated = s.mesh.rest;
  const SolveReport a = s.make().solve(target, accelerated);
  const double diagonal =
      (s.mesh.rest.colwise().maxCoeff() - s.mesh.rest.colwise().minCoeff()).norm();
  const double plain_error = (plain - reference).rowwise().norm().maxCoeff() / diagonal;
  const double accelerated_error = (accelerated - reference).rowwise().norm().maxCoeff() / diagonal;
  EXPECT_GT(p.iterations, 20);
  EXPECT_LT(a.iterations, p.iterations / 2) << "plain " << p.iterations;
  // Both stop on the same rule; the accelerated answer is no farther from the converged one.
  EXPECT_LT(plain_error, 1e-2);
  EXPECT_LT(accelerated_error, plain_error) << "plain " << plain_error;
  EXPECT_LE(a.energy, p.energy * (1 + 1e-9));
}

TEST(SkinSolver, AndersonNeverRaisesTheEnergy) {
  // The energy after k iterations, for each k: an extrapolation that raised it was refused.
  Rig s = sphere_setup();
  const MatX3 target = bulge_target(s.mesh);
  s.settings.tolerance = 0;
  double previous = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= 30; ++k) {
    s.settings.max_iterations = k;
    MatX3 x = s.mesh.rest;
    const SkinSolver solver = s.make();
    const SolveReport r = solver.solve(target, x);
    EXPECT_EQ(r.iterations, k);
    EXPECT_NEAR(r.energy, solver.energy(target, x), 1e-12 * (1 + r.energy));
    EXPECT_LE(r.energy, previous) << "after " << k << " iterations";
    previous = r.energy;
  }
}

TEST(SkinSolver, AndersonWorkspaceIsReused) {
  // Repeated solves with one workspace give the same answer as fresh ones (no stale history).
  const Rig s = sphere_setup();
  const SkinSolver solver = s.make();
  const MatX3 target = bulge_target(s.mesh);
  SkinSolver::Workspace ws;
  MatX3 first = s.mesh.rest, again = s.mesh.rest, fresh = s.mesh.rest;
  solver.solve(target, first, ws);
  const double* history = ws.df.data();
  solver.solve(perturbed(s.mesh.rest, 0.2, 9), again, ws);
  again = s.mesh.rest;
  solver.solve(target, again, ws);
  SkinSolver::Workspace other;
  solver.solve(target, fresh, other);
  EXPECT_EQ(ws.df.data(), history);
  EXPECT_EQ(again, fresh);
  EXPECT_EQ(first, fresh);
}

TEST(SkinSolver, WarmStartNeedsFewerIterations) {
  Rig s = sphere_setup();
  s.settings.max_iterations = 500;
  s.settings.tolerance = 1e-6;
  const SkinSolver solver = s.make();
  MatX3 target = s.mesh.rest;
  for (int v = 0; v < target.rows(); v += 7) target.row(v) *= 1.15;
  MatX3 cold = s.mesh.rest;
  const SolveReport first = solver.solve(target, cold);
  // The next frame moves a little further: start from the previous frame's answer.
  for (int v = 0; v < target.rows(); v += 7) target.row(v) *= 1.01;
  MatX3 warm = cold, fresh = s.mesh.rest;
  const SolveReport w = solver.solve(target, warm);
  const SolveReport c = solver.solve(target, fresh);
  EXPECT_GT(first.iterations, 2);
  EXPECT_LT(w.iterations, c.iterations);
  EXPECT_LT((warm - fresh).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(SkinSolver, DataTermIsScaleFree) {
  // The same shape at two scales, driven the same way, deforms the same way (scaled).
  Rig a = sphere_setup(), b = sphere_setup();
  b.mesh.rest *= 37.0;
  a.settings.tolerance = b.settings.tolerance = 1e-12;
  a.settings.max_iterations = b.settings.max_iterations = 2000;
  MatX3 ta = perturbed(a.mesh.rest, 0.2, 4), tb = 37.0 * ta;
  MatX3 xa = a.mesh.rest, xb = b.mesh.rest;
  a.make().solve(ta, xa);
  b.make().solve(tb, xb);
  EXPECT_LT((xb / 37.0 - xa).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(SkinSolver, FreeRadiusHoldsFarVerticesAtTarget) {
  Rig s;
  s.mesh = grid(40, 40, 0.1);
  const int n = static_cast<int>(s.mesh.rest.rows());
  s.region = Eigen::VectorXi::Zero(n);
  s.weight = Eigen::VectorXd::Zero(n);
  const int centre = 20 * 40 + 20;
  s.weight[centre] = 10.0;
  for (int i = 0; i < 40; ++i) s.pinned.push_back(i);  // bottom row
  s.settings.max_iterations = 1000;
  s.settings.tolerance = 1e-10;
  MatX3 target = s.mesh.rest;
  target.row(centre) += Eigen::RowVector3d(0, 0, 0.3);
  MatX3 full = s.mesh.rest;
  s.make().solve(target, full);

  s.settings.free_radius = 0.25;  // x diagonal 5.5: about 14 edges around the driven vertex
  const SkinSolver restricted = s.make();
  EXPECT_LT(restricted.free_count(), n / 2);
  EXPECT_GT(restricted.free_count(), 100);
  MatX3 x = s.mesh.rest;
  restricted.solve(target, x);
  for (int v = 0; v < n; ++v)
    if (!restricted.is_free(v)) EXPECT_EQ(x.row(v), target.row(v)) << "held vertex " << v;
  // Inside the zone the answer is close to the full solve: the motion has decayed at its edge.
  EXPECT_NEAR(x(centre, 2), full(centre, 2), 0.05 * full(centre, 2));
  EXPECT_GT(x(centre, 2), 0.1);
}

TEST(SkinSolver, ConcurrentSolvesAgree) {
  // solve() is const: two threads with their own workspaces get the serial answer.
  const Rig s = sphere_setup();
  const SkinSolver solver = s.make();
  const MatX3 t1 = perturbed(s.mesh.rest, 0.2, 7), t2 = perturbed(s.mesh.rest, 0.2, 8);
  MatX3 serial1 = s.mesh.rest, serial2 = s.mesh.rest;
  solver.solve(t1, serial1);
  solver.solve(t2, serial2);
  MatX3 a = s.mesh.rest, b = s.mesh.rest;
  std::thread ta([&] {
    SkinSolver::Workspace ws;
    for (int i = 0; i < 20; ++i) a = s.mesh.rest, solver.solve(t1, a, ws);
  });
  std::thread tb([&] {
    SkinSolver::Workspace ws;
    for (int i = 0; i < 20; ++i) b = s.mesh.rest, solver.solve(t2, b, ws);
  });
  ta.join();
  tb.join();
  EXPECT_EQ(a, serial1);
  EXPECT_EQ(b, serial2);
}

TEST(SkinSolver, FreeZoneDoesNotCrossTheSlit) {
  // Drive the lower lip only: with a free radius shorter than the way round the slit corners, the
  // upper lip is held, although it touches the lower lip in space.
  const testing::SlitGrid g = testing::slit_grid(41, 21, 5, 35);
  const int n = static_cast<int>(g.mesh.rest.rows());
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(n);
  weight[g.below(20)] = 1.0;
  SkinSettings settings = bare_settings();
  settings.free_radius = 8.0 / 44.7;  // 8 edges (the rest diagonal is 44.7 edges)
  const SkinSolver solver(g.mesh, Eigen::VectorXi::Zero(n), weight, {}, {}, settings);
  EXPECT_TRUE(solver.is_free(g.below(20)));
  EXPECT_TRUE(solver.is_free(g.below(20) - 41 * 5));  // 5 rows down, same side
  EXPECT_FALSE(solver.is_free(g.above(20)));          // touching, but across the slit
  EXPECT_FALSE(solver.is_free(g.below(20) + 41));     // the row above the upper lip's copy
}

TEST(SkinSolver, EmptyAndFullyPinnedMeshes) {
  const SkinSolver empty(SkinMesh{}, Eigen::VectorXi(), Eigen::VectorXd(), {}, {}, bare_settings());
  MatX3 none(0, 3);
  EXPECT_EQ(empty.solve(none, none).iterations, 0);
  const SkinMesh g = grid(3, 3);
  std::vector<int> all(9);
  for (int v = 0; v < 9; ++v) all[v] = v;
  const SkinSolver pinned(g, Eigen::VectorXi::Zero(9), Eigen::VectorXd::Zero(9), all, {},
                          bare_settings());
  EXPECT_EQ(pinned.free_count(), 0);
  MatX3 target = g.rest * 2.0, x = g.rest;
  pinned.solve(target, x);
  EXPECT_EQ(x, target);
}

TEST(SkinSolver, UndrivenComponentIsHeldAtTarget) {
  SkinMesh two = grid(4, 4);
  SkinMesh other = grid(3, 3);
  const int n0 = static_cast<int>(two.rest.rows());
  two.rest.conservativeResize(n0 + other.rest.rows(), 3);
  two.rest.bottomRows(other.rest.rows()) = other.rest.rowwise() + Eigen::RowVector3d(10, 0, 0);
  for (auto p : other.polys) {
    for (int& v : p) v += n0;
    two.polys.push_back(p);
  }
  const int n = static_cast<int>(two.rest.rows());
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(n);
  weight[5] = 1.0;
  const SkinSolver solver(two, Eigen::VectorXi::Zero(n), weight, {}, {}, bare_settings());
  EXPECT_EQ(solver.free_count(), n0);
  MatX3 target = two.rest;
  target.row(n - 1) += Eigen::RowVector3d(0, 0, 1);
  MatX3 x = two.rest;
  solver.solve(target, x);
  EXPECT_EQ(x.row(n - 1), target.row(n - 1));
}

TEST(SkinSolver, RejectsBadInputNamingTheElement) {
  const Rig s = sphere_setup();
  const int n = static_cast<int>(s.mesh.rest.rows());
  auto throws_with = [&](const Rig& bad, const std::string& text) {
    try {
      bad.make();
      ADD_FAILURE() << "no exception, expected one mentioning '" << text << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  Rig bad = s;
  bad.pinned.push_back(n + 3);
  throws_with(bad, "pinned[2] = " + std::to_string(n + 3));
  bad = s;
  bad.threads.push_back({0, 1, n});
  throws_with(bad, "thread " + std::to_string(s.threads.size()));
  bad = s;
  bad.region[4] = 99;
  throws_with(bad, "vertex 4 has region id 99");
  bad = s;
  bad.weight[6] = -1;
  throws_with(bad, "vertex 6 has weight");
  bad = s;
  bad.settings.anderson_window = kMaxAndersonWindow + 1;
  throws_with(bad, "anderson_window must be in 0..");
  bad = s;
  bad.mesh.polys[3][1] = n + 1;
  throws_with(bad, "polygon 3 uses vertex " + std::to_string(n + 1));
  bad = s;
  bad.mesh.rest.row(bad.mesh.polys[20][1]) = bad.mesh.rest.row(bad.mesh.polys[20][0]);
  throws_with(bad, "zero-length edge");
  bad = s;
  bad.weight.resize(n - 1);
  throws_with(bad, "weights for");

  const SkinSolver solver = s.make();
  MatX3 small(3, 3), x = s.mesh.rest;
  small.setZero();
  EXPECT_THROW(solver.solve(small, x), std::invalid_argument);
}

TEST(SkinSolver, ThreadsStiffenBending) {
  // Lift the middle of a strip: with threads along it the bend spreads wider (smoother profile).
  SkinMesh strip = grid(31, 2, 0.1);
  const int n = static_cast<int>(strip.rest.rows());
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(n);
  weight[15] = weight[15 + 31] = 5.0;
  std::vector<int> pinned = {0, 31, 30, 61};
  MatX3 target = strip.rest;
  target(15, 2) = target(15 + 31, 2) = 0.5;
  SkinSettings settings = bare_settings();
  settings.max_iterations = 3000;
  settings.tolerance = 1e-12;
  for (auto& r : settings.regions) r.k_b = 0;
  MatX3 loose = strip.rest, stiff = strip.rest;
  SkinSolver(strip, Eigen::VectorXi::Zero(n), weight, pinned, {}, settings).solve(target, loose);
  for (auto& r : settings.regions) r.k_b = 5.0;
  std::vector<Thread> threads;
  for (int i = 1; i < 30; ++i)
    threads.push_back({i - 1, i, i + 1}), threads.push_back({i + 30, i + 31, i + 32});
  SkinSolver(strip, Eigen::VectorXi::Zero(n), weight, pinned, threads, settings)
      .solve(target, stiff);
  // The kink at the lifted vertex is smaller with bending resistance.
  auto kink = [](const MatX3& x) { return std::abs(x(14, 2) - 2 * x(15, 2) + x(16, 2)); };
  EXPECT_LT(kink(stiff), 0.8 * kink(loose));
}

TEST(SkinSolver, CanonicalFaceModelSolves) {
  SkinMesh face;
  const std::string path = testing::shared_dir() + "/data/faces/mediapipe/canonical_face_model.obj";
  if (!testing::read_obj(path, face)) GTEST_SKIP() << "no face model at " << path;
  const int n = static_cast<int>(face.rest.rows());
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(n);
  for (int v = 0; v < n; v += 17) weight[v] = 1.0;
  SkinSettings settings = bare_settings();
  settings.max_iterations = 200;
  settings.tolerance = 1e-8;
  const SkinSolver solver(face, Eigen::VectorXi::Zero(n), weight, {}, {}, settings);
  MatX3 target = face.rest, x = face.rest;
  for (int v = 0; v < n; v += 17) target.row(v) += Eigen::RowVector3d(0, -0.3, 0);
  const SolveReport r = solver.solve(target, x);
  EXPECT_GE(r.iterations, 1);
  EXPECT_TRUE(x.allFinite());
  EXPECT_LT(r.energy, solver.energy(target, face.rest));
}

}  // namespace
}  // namespace fapmuscle
