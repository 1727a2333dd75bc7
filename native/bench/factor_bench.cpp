// The skin factor's solve alone (skin::Ldlt3, three right-hand sides): the global step's kernel,
// on a quad grid's stiffness (edges and diagonals) plus a small mass, side x side vertices.
#include <benchmark/benchmark.h>

#include <vector>

#include "rig/skin_factor.h"

namespace fapmuscle {
namespace {

constexpr double kMass = 1e-3;  // relative to one spring: a weakly tied sheet, as free skin is

Eigen::SparseMatrix<double> grid_stiffness(int side) {
  const int n = side * side;
  std::vector<Eigen::Triplet<double>> t;
  auto spring = [&](int a, int b) {
    t.emplace_back(a, a, 1.0), t.emplace_back(b, b, 1.0);
    t.emplace_back(a, b, -1.0), t.emplace_back(b, a, -1.0);
  };
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      const int v = j * side + i;
      t.emplace_back(v, v, kMass);
      if (i + 1 < side) spring(v, v + 1);
      if (j + 1 < side) spring(v, v + side);
      if (i + 1 < side && j + 1 < side) spring(v, v + side + 1), spring(v + 1, v + side);
    }
  Eigen::SparseMatrix<double> k(n, n);
  k.setFromTriplets(t.begin(), t.end());
  return k;
}

// Arguments: grid side; kernel (0: kAuto, the wide one on AVX2 CPUs; 1: kPortable).
void BM_FactorSolve(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const auto kernel = state.range(1) ? skin::Ldlt3::Kernel::kPortable : skin::Ldlt3::Kernel::kAuto;
  const skin::Ldlt3 factor(grid_stiffness(side));
  const int n = factor.size();
  std::vector<double> b(3 * n), scratch(skin::Ldlt3::kScratchPerRow * n);
  for (int i = 0; i < 3 * n; ++i) b[i] = 1.0 / (1 + i % 17);
  for (auto _ : state) {
    factor.solve_in_place(b.data(), scratch.data(), kernel);
    benchmark::DoNotOptimize(b.data());
  }
  state.counters["vertices"] = n;
  state.counters["factor_nnz"] = static_cast<double>(factor.factor_nonzeros());
  state.counters["supernodes"] = factor.supernodes();
  state.counters["ns_per_nnz"] = benchmark::Counter(
      static_cast<double>(factor.factor_nonzeros()) * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Sides: about the free skin of the 10k head (3k), 10k, and of the 100k head (30k), 100k.
BENCHMARK(BM_FactorSolve)
    ->ArgsProduct({{55, 100, 175, 316}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fapmuscle
