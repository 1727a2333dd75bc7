// The exact bake's streaming basis (against the in-memory SVD of all frames at once) and the
// basis bake's mix error on a 1,000-frame sequence of a
// 20k-vertex head's displacements (synthetic: 12 smooth shapes plus small noise).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>

#include "bake/streaming_basis.h"
#include "bake/svd_basis.h"
#include "bake/vertex_error.h"

using namespace fapmuscle;

namespace {
RowMatrixXd frames(int f, int n, int rank) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  RowMatrixXd shapes(rank, 3 * n), w(f, rank);
  for (int i = 0; i < shapes.size(); ++i) shapes.data()[i] = 1e-3 * g(rng);
  for (int i = 0; i < f; ++i)
    for (int k = 0; k < rank; ++k) w(i, k) = std::sin(0.01 * (k + 1) * i + k);
  RowMatrixXd d = w * shapes;
  for (int i = 0; i < d.size(); ++i) d.data()[i] += 1e-6 * g(rng);
  return d;
}
}  // namespace

static void BM_SvdBasis(benchmark::State& state) {
  const int f = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  const RowMatrixXf d = frames(f, n, 12).cast<float>();
  for (auto _ : state) benchmark::DoNotOptimize(svd_basis(d, 1e-4, 64));
  state.counters["frames"] = f;
  state.counters["vertices"] = n;
}
BENCHMARK(BM_SvdBasis)->Args({100, 20000})->Args({1000, 20000})->Unit(benchmark::kMillisecond);

static void BM_StreamingBasis(benchmark::State& state) {
  const int f = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  const RowMatrixXf d = frames(f, n, 12).cast<float>();
  StreamingBasisSettings s;
  s.bound = 1e-4;
  s.max_rank = 64;
  constexpr int kFeed = 16;  // frames per add, as the bake feeds them
  for (auto _ : state) {
    StreamingBasis b(d.cols(), s);
    for (Eigen::Index r = 0; r < d.rows(); r += kFeed)
      b.add(d.middleRows(r, std::min<Eigen::Index>(kFeed, d.rows() - r)));
    benchmark::DoNotOptimize(b.finish());
  }
  state.counters["frames"] = f;
  state.counters["vertices"] = n;
}
BENCHMARK(BM_StreamingBasis)
    ->Args({100, 20000})
    ->Args({1000, 20000})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();  // the analysis runs on a second thread

static void BM_MixError(benchmark::State& state) {
  const int f = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  const int k = 30;
  const RowMatrixXd exact = frames(f, n, k);
  const RowMatrixXd basis = frames(k, n, k);
  const RowMatrixXd coeffs = RowMatrixXd::Random(f, k);
  const Eigen::VectorXd neutral = Eigen::VectorXd::Zero(3 * n);
  for (auto _ : state) benchmark::DoNotOptimize(mix_error(exact, neutral, basis, coeffs));
}
BENCHMARK(BM_MixError)->Args({1000, 20000})->Unit(benchmark::kMillisecond);
