#include "rig/skin_terms.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <cstdlib>
#include <functional>
#include <random>

#include "rig/skin_factor.h"

namespace fapmuscle::skin {
namespace {

using Points = std::vector<Vec3>;

// Compares an analytic gradient with central differences at random points, for each vertex.
void check_gradient(int count, const std::function<double(const Points&, Points*)>& term,
                    unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    Points p(count);
    for (auto& v : p) v = Vec3(u(rng), u(rng), u(rng));
    Points g(count, Vec3::Zero());
    term(p, &g);
    const double h = 1e-6;
    for (int i = 0; i < count; ++i)
      for (int c = 0; c < 3; ++c) {
        Points q = p;
        q[i][c] += h;
        const double ep = term(q, nullptr);
        q[i][c] -= 2 * h;
        const double em = term(q, nullptr);
        const double fd = (ep - em) / (2 * h);
        EXPECT_NEAR(g[i][c], fd, 1e-6 * (1 + std::abs(fd))) << "vertex " << i << " coord " << c;
      }
  }
}

TEST(SkinTerms, StretchGradient) {
  check_gradient(
      2,
      [](const Points& p, Points* g) {
        return spring_energy(p[0], p[1], 1.7, 0.6, g ? &(*g)[0] : nullptr, g ? &(*g)[1] : nullptr);
      },
      1);
}

TEST(SkinTerms, BendGradient) {
  for (double r : {0.0, 0.4})
    check_gradient(
        3,
        [r](const Points& p, Points* g) {
          return bend_energy(p[0], p[1], p[2], 2.3, r, g ? &(*g)[0] : nullptr,
                             g ? &(*g)[1] : nullptr, g ? &(*g)[2] : nullptr);
        },
        2);
}

TEST(SkinTerms, DataGradient) {
  const Vec3 target(0.3, -0.2, 0.5);  // a constant: only x varies
  check_gradient(
      1,
      [&](const Points& p, Points* g) {
        return data_energy(p[0], target, 0.8, g ? &(*g)[0] : nullptr);
      },
      3);
}

TEST(SkinTerms, StretchIsThePaperEquationFour) {
  // k/2 (|p1 - p2| / L - 1)^2 with w = k / L^2, r = L.
  const double k = 3.0, L = 2.0;
  const Vec3 a(0, 0, 0), b(3, 0, 0);
  EXPECT_DOUBLE_EQ(spring_energy(a, b, k / (L * L), L), k / 2 * std::pow(3.0 / L - 1, 2));
  EXPECT_DOUBLE_EQ(spring_energy(a, Vec3(0, 2, 0), k / (L * L), L), 0.0);
}

TEST(SkinTerms, BentThreadWithEqualSegmentsHasPositiveEnergy) {
  // Rest: straight thread, unit segments. Bent at 60 degrees, segments still of length 1: the
  // printed eq. 6 gives 0 here; our second-difference form must not.
  const Vec3 p1(-1, 0, 0), p2(0, 0, 0), straight(1, 0, 0);
  const Vec3 bent(std::cos(M_PI / 3), std::sin(M_PI / 3), 0);
  const double rest = (p1 - 2 * p2 + straight).norm();
  ASSERT_DOUBLE_EQ(rest, 0.0);
  EXPECT_DOUBLE_EQ(bend_energy(p1, p2, straight, 1.0, rest), 0.0);
  EXPECT_DOUBLE_EQ((bent - p2).norm(), (p2 - p1).norm());
  const double e = bend_energy(p1, p2, bent, 1.0, rest);
  EXPECT_GT(e, 0.1);
  // More bend, more energy; a rigid motion of the thread costs nothing.
  const Vec3 sharper(std::cos(M_PI / 2), std::sin(M_PI / 2), 0);
  EXPECT_GT(bend_energy(p1, p2, sharper, 1.0, rest), e);
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NEAR(bend_energy(rot * p1, rot * p2, rot * bent, 1.0, rest), e, 1e-12);
}

TEST(SkinTerms, ProjectionIsTheNearestZeroEnergyPoint) {
  const Vec3 d(3, 4, 0);
  const Vec3 q = project_to_length(d, 2.0, Vec3::UnitX());
  EXPECT_NEAR(q.norm(), 2.0, 1e-15);
  EXPECT_NEAR(q.normalized().dot(d.normalized()), 1.0, 1e-15);
  EXPECT_EQ(project_to_length(Vec3::Zero(), 2.0, Vec3::UnitY()), Vec3(0, 2, 0));
}

// f's solve of K X = b, b #n by 3.
Eigen::MatrixXd solve3(const Ldlt3& f, const Eigen::MatrixXd& b,
                       Ldlt3::Kernel kernel = Ldlt3::Kernel::kAuto) {
  const int n = static_cast<int>(b.rows());
  std::vector<double> x(3 * n), scratch(Ldlt3::kScratchPerRow * n);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) x[3 * i + c] = b(i, c);
  f.solve_in_place(x.data(), scratch.data(), kernel);
  Eigen::MatrixXd out(n, 3);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) out(i, c) = x[3 * i + c];
  return out;
}

TEST(SkinFactor, ThreeColumnSolveMatchesEigen) {
  // A random sparse SPD matrix: a path Laplacian plus random couplings and a diagonal shift.
  const int n = 300;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < 3 * n; ++k) {
    const int i = pick(rng), j = k < n - 1 ? k + 1 : pick(rng), a = k < n - 1 ? k : i;
    if (a == j) continue;
    const double w = u(rng);
    t.emplace_back(a, a, w), t.emplace_back(j, j, w), t.emplace_back(a, j, -w),
        t.emplace_back(j, a, -w);
  }
  for (int i = 0; i < n; ++i) t.emplace_back(i, i, 0.01);
  Eigen::SparseMatrix<double> k(n, n);
  k.setFromTriplets(t.begin(), t.end());
  Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, 3);
  const Eigen::MatrixXd expected = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>(k).solve(b);
  for (Ldlt3::Order order : {Ldlt3::Order::kAmd, Ldlt3::Order::kAsGiven, Ldlt3::Order::kSparser}) {
    EXPECT_LT((solve3(Ldlt3(k, order), b) - expected).cwiseAbs().maxCoeff(), 1e-9);
  }
  Eigen::SparseMatrix<double> indefinite = k;
  indefinite.coeffRef(7, 7) = -50;
  EXPECT_THROW(Ldlt3{indefinite}, std::runtime_error);
}

TEST(SkinFactor, BothKernelsGiveTheSameBits) {
  if (!Ldlt3::wide_supported()) GTEST_SKIP() << "this CPU has no AVX2: the wide kernel cannot run";
  // A grid's stiffness: runs of every width, 1-4 (unrolled) and wider.
  const int side = 40, n = side * side;
  std::vector<Eigen::Triplet<double>> t;
  auto spring = [&](int a, int b, double w) {
    t.emplace_back(a, a, w), t.emplace_back(b, b, w), t.emplace_back(a, b, -w),
        t.emplace_back(b, a, -w);
  };
  for (int v = 0; v < n; ++v) {
    t.emplace_back(v, v, 1e-3);
    if (v % side + 1 < side) spring(v, v + 1, 1.0 + 0.1 * (v % 7));
    if (v + side < n) spring(v, v + side, 1.0 + 0.1 * (v % 5));
  }
  Eigen::SparseMatrix<double> k(n, n);
  k.setFromTriplets(t.begin(), t.end());
  const Ldlt3 f(k);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, 3);
  const Eigen::MatrixXd portable = solve3(f, b, Ldlt3::Kernel::kPortable);
  EXPECT_EQ(portable, solve3(f, b, Ldlt3::Kernel::kWide));
  EXPECT_LT((k * portable - b).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(SkinFactor, DenseFactorIsSplitIntoRunsOfAtMostMaxWidth) {
  // A dense SPD matrix: its factor is one run of n columns, stored as runs of kMaxWidth and a rest.
  const int n = 2 * Ldlt3::kMaxWidth + 6;
  std::srand(3);
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n);
  const Eigen::MatrixXd dense = a.transpose() * a + n * Eigen::MatrixXd::Identity(n, n);
  const Eigen::SparseMatrix<double> k = dense.sparseView();
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, 3);
  const Eigen::MatrixXd expected = dense.llt().solve(b);
  const Ldlt3 f(k, Ldlt3::Order::kAsGiven);
  EXPECT_EQ(f.supernodes(), 3);
  EXPECT_EQ(f.factor_nonzeros(), n * (n - 1) / 2);
  EXPECT_LT((solve3(f, b) - expected).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace fapmuscle::skin
