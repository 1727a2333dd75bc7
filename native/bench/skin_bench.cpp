// Skin solver cost: building (topology + factorisation) and one frame's solve, at 10k and 100k
// vertices on a procedural quad grid (a face-sized patch: the muscle-driven vertices are a
// scattered tenth, the rim is pinned, threads run along x).
#include <benchmark/benchmark.h>

#include <cmath>

#include "../tests/skin_test_meshes.h"
#include "rig/mesh_topology.h"
#include "rig/skin_solver.h"
#include "rig/virtual_threads.h"

namespace fapmuscle {
namespace {

struct Problem {
  SkinMesh mesh;
  Eigen::VectorXi region;
  Eigen::VectorXd weight;
  std::vector<int> pinned;
  std::vector<Thread> threads;
  MatX3 target;
};

// side x side grid over a unit square; `driven_fraction` of the area (a centred disc) is driven.
Problem make_problem(int side, double driven_fraction) {
  Problem p;
  p.mesh = testing::grid(side, side, 1.0 / (side - 1));
  const int n = side * side;
  p.region = Eigen::VectorXi::Zero(n);
  p.weight = Eigen::VectorXd::Zero(n);
  p.target = p.mesh.rest;
  const double radius = std::sqrt(driven_fraction / M_PI);
  for (int v = 0; v < n; ++v) {
    const double x = p.mesh.rest(v, 0) - 0.5, y = p.mesh.rest(v, 1) - 0.5;
    const double r = std::hypot(x, y);
    p.region[v] = r < 0.2 ? kLips : kCheeks;
    // Every 10th vertex inside the disc is muscle-driven: a smooth bump.
    if (r < radius && v % 10 == 0) {
      p.weight[v] = 1.0;
      p.target(v, 2) = 0.05 * std::cos(M_PI / 2 * r / radius);
    }
    const int i = v % side, j = v / side;
    if (i == 0 || j == 0 || i == side - 1 || j == side - 1) p.pinned.push_back(v);
  }
  MeshTopology topo(p.mesh);
  MatX3 dir = MatX3::Zero(n, 3);
  dir.col(0).setOnes();
  p.threads = virtual_threads(topo, p.mesh.rest, dir);
  return p;
}

SkinSettings settings_for(double free_radius) {
  SkinSettings s;
  s.data_weight = 1.0;  // as docs/model.md's figures were measured
  s.free_radius = free_radius;
  return s;
}

void BM_SkinBuild(benchmark::State& state) {
  const Problem p = make_problem(static_cast<int>(state.range(0)), 0.5);
  const SkinSettings settings = settings_for(state.range(1) / 100.0);
  long nnz = 0;
  for (auto _ : state) {
    SkinSolver solver(p.mesh, p.region, p.weight, p.pinned, p.threads, settings);
    nnz = solver.factor_nonzeros();
    benchmark::DoNotOptimize(nnz);
  }
  state.counters["vertices"] = static_cast<double>(p.mesh.rest.rows());
  state.counters["factor_nnz"] = static_cast<double>(nnz);
}

// One animation frame: the targets move a little from the previous frame (warm start).
void BM_SkinSolveFrame(benchmark::State& state) {
  Problem p = make_problem(static_cast<int>(state.range(0)), 0.5);
  const SkinSettings settings = settings_for(state.range(1) / 100.0);
  const SkinSolver solver(p.mesh, p.region, p.weight, p.pinned, p.threads, settings);
  SkinSolver::Workspace ws;
  MatX3 x = p.mesh.rest;
  solver.solve(p.target, x, ws);
  const MatX3 base = p.target;
  int frame = 0;
  double iterations = 0;
  for (auto _ : state) {
    const double s = 1.0 + 0.3 * std::sin(0.5 * ++frame);  // a lively track
    p.target.col(2) = s * base.col(2);
    const SolveReport r = solver.solve(p.target, x, ws);
    iterations += r.iterations;
  }
  state.counters["vertices"] = static_cast<double>(p.mesh.rest.rows());
  state.counters["free"] = solver.free_count();
  state.counters["iterations"] = iterations / std::max(1, frame);
}

// A pose from the neutral face (no warm start), as `pose` does: up to max_iterations solves.
void BM_SkinSolvePose(benchmark::State& state) {
  const Problem p = make_problem(static_cast<int>(state.range(0)), 0.5);
  const SkinSettings settings = settings_for(state.range(1) / 100.0);
  const SkinSolver solver(p.mesh, p.region, p.weight, p.pinned, p.threads, settings);
  SkinSolver::Workspace ws;
  MatX3 x;
  double iterations = 0;
  for (auto _ : state) {
    x = p.mesh.rest;
    iterations = solver.solve(p.target, x, ws).iterations;
  }
  state.counters["vertices"] = static_cast<double>(p.mesh.rest.rows());
  state.counters["iterations"] = iterations;
}

// One local/global iteration alone, from the neutral face (a local step, a solve, a local step).
void BM_SkinIteration(benchmark::State& state) {
  const Problem p = make_problem(static_cast<int>(state.range(0)), 0.5);
  SkinSettings settings = settings_for(state.range(1) / 100.0);
  settings.max_iterations = 1;
  settings.tolerance = 0;
  const SkinSolver solver(p.mesh, p.region, p.weight, p.pinned, p.threads, settings);
  SkinSolver::Workspace ws;
  MatX3 x = p.mesh.rest;
  for (auto _ : state) {
    x = p.mesh.rest;
    benchmark::DoNotOptimize(solver.solve(p.target, x, ws).iterations);
  }
  state.counters["vertices"] = static_cast<double>(p.mesh.rest.rows());
}

// A frame that is already converged: one local step and the Jacobi test, no solve (as most
// frames of a slow track, and the benchmark's full frame).
void BM_SkinConverged(benchmark::State& state) {
  const Problem p = make_problem(static_cast<int>(state.range(0)), 0.5);
  const SkinSettings settings = settings_for(state.range(1) / 100.0);
  const SkinSolver solver(p.mesh, p.region, p.weight, p.pinned, p.threads, settings);
  SkinSolver::Workspace ws;
  MatX3 x = p.mesh.rest;
  solver.solve(p.target, x, ws);
  double iterations = 0;
  for (auto _ : state) iterations += solver.solve(p.target, x, ws).iterations;
  state.counters["vertices"] = static_cast<double>(p.mesh.rest.rows());
  state.counters["iterations"] = iterations / std::max<double>(1, state.iterations());
}

// Arguments: grid side (100 -> 10k vertices, 316 -> 100k), free_radius in percent (0 = all free).
BENCHMARK(BM_SkinBuild)
    ->Args({100, 0})
    ->Args({316, 0})
    ->Args({316, 5})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SkinSolveFrame)
    ->Args({100, 0})
    ->Args({100, 5})
    ->Args({316, 0})
    ->Args({316, 5})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SkinSolvePose)->Args({100, 0})->Args({316, 0})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SkinIteration)->Args({100, 0})->Args({316, 0})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SkinConverged)->Args({100, 0})->Args({316, 0})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fapmuscle
