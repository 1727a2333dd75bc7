#include "rig/skin_anderson.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

namespace fapmuscle::skin {
namespace {

// A slowly contracting linear map G(x) = A x + b (spectral radius 0.95), fixed point x*.
struct LinearMap {
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
  explicit LinearMap(int n) : a(n, n), b(n) {
    a.setZero();
    for (int i = 0; i < n; ++i) {
      a(i, i) = 0.95 - 0.4 * i / n;
      if (i + 1 < n) a(i, i + 1) = 0.02;
      b[i] = 1.0 + 0.1 * i;
    }
  }
  Eigen::VectorXd operator()(const Eigen::VectorXd& x) const { return a * x + b; }
  Eigen::VectorXd fixed_point() const {
    return (Eigen::MatrixXd::Identity(a.rows(), a.cols()) - a).lu().solve(b);
  }
};

int iterations_to(const LinearMap& map, int window, double tolerance) {
  const int n = static_cast<int>(map.b.size());
  const Eigen::VectorXd star = map.fixed_point();
  Anderson anderson;
  anderson.reset(n, window);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n), next(n);
  for (int it = 1; it <= 10000; ++it) {
    const Eigen::VectorXd g = map(x);
    anderson.step(x.data(), g.data(), next.data());
    x = next;
    if ((x - star).lpNorm<Eigen::Infinity>() < tolerance) return it;
  }
  return 10000;
}

TEST(Anderson, FirstStepIsThePlainStep) {
  const LinearMap map(6);
  Anderson anderson;
  anderson.reset(6, 2);
  const Eigen::VectorXd x = Eigen::VectorXd::Ones(6), g = map(x);
  Eigen::VectorXd out(6);
  EXPECT_FALSE(anderson.step(x.data(), g.data(), out.data()));
  EXPECT_EQ(out, g);
}

TEST(Anderson, AcceleratesASlowContraction) {
  const LinearMap map(40);
  const int plain = iterations_to(map, 0, 1e-8);
  const int accelerated = iterations_to(map, 2, 1e-8);
  EXPECT_GT(plain, 100);
  EXPECT_LT(accelerated, plain / 2);
}

TEST(Anderson, ResetForgetsTheHistory) {
  // The same iteration twice on one object gives the same iterates (the solver reuses
  // workspaces across solves and must stay deterministic).
  const LinearMap map(10);
  Anderson anderson;
  auto run = [&] {
    anderson.reset(10, 2);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(10), next(10);
    for (int it = 0; it < 7; ++it) {
      const Eigen::VectorXd g = map(x);
      anderson.step(x.data(), g.data(), next.data());
      x = next;
    }
    return x;
  };
  const Eigen::VectorXd first = run();
  EXPECT_EQ(run(), first);
}

}  // namespace
}  // namespace fapmuscle::skin
