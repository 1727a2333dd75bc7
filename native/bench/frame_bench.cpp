// A full rig frame and the rig build on the sample head at 10k and 100k vertices.
//
// The head comes from the Python generator, dumped beforehand (C++ cannot run it):
//   /usr/bin/python3 native/bench/frame_bench_heads.py /tmp/heads
//   FAPMUSCLE_BENCH_HEADS=/tmp/heads build/frame_bench
// A frame: every low-level FAP the rig supports, plus a viseme blend and an expression. Frames
// alternate between p% and 0.9 p% of each FAP's range maximum (p = third argument), like
// consecutive frames of a lively track: a repeated identical frame would be already converged and
// cost no solve, which would flatter the figure. Second argument 0: fold relaxation off
// (fold_rounds = 0, folds only counted), to time the muscles, DPA and skin solve alone.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "fap/fap_table.h"
#include "rig/face_rig.h"

namespace fapmuscle {
namespace {

struct Head {
  MatX3 rest;
  std::vector<std::vector<int>> polys;
  Eigen::VectorXi regions;
  std::map<std::string, FeaturePointInput> points;
  std::vector<RigPart> parts;
};

MatX3 to_matrix(const std::vector<double>& xyz) {
  MatX3 m(static_cast<Eigen::Index>(xyz.size() / 3), 3);
  std::copy(xyz.begin(), xyz.end(), m.data());
  return m;
}

// Reads frame_bench_heads.py's dump (format in its docstring).
Head read_head(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot open " + path + " (run native/bench/frame_bench_heads.py)");
  Head h;
  std::vector<double> skin, part;
  std::vector<int> regions;
  std::vector<std::vector<int>>* polys = &h.polys;
  std::vector<double>* verts = &skin;
  std::string line, tag;
  int lineno = 0;
  auto close_part = [&] {
    if (!h.parts.empty()) h.parts.back().rest = to_matrix(part);
  };
  while (std::getline(in, line)) {
    ++lineno;
    std::istringstream s(line);
    s >> tag;
    if (tag == "v") {
      double x, y, z;
      s >> x >> y >> z;
      verts->insert(verts->end(), {x, y, z});
    } else if (tag == "f") {
      std::vector<int> p;
      for (int i; s >> i;) p.push_back(i);
      if (!s.eof() || p.size() < 3)
        s.setstate(std::ios::failbit);
      else
        s.clear();
      polys->push_back(std::move(p));
    } else if (tag == "r") {
      int r;
      s >> r;
      regions.push_back(r);
    } else if (tag == "fp") {
      std::string id, kind;
      s >> id >> kind;
      FeaturePointInput fp;
      if (kind == "vertex") {
        s >> fp.vertex;
      } else {
        Vec3 c;
        s >> c.x() >> c.y() >> c.z();
        fp.co = c;
      }
      h.points[id] = fp;
    } else if (tag == "p") {
      close_part();
      part.clear();
      h.parts.push_back(RigPart{});
      s >> h.parts.back().name;
      verts = &part;
      polys = &h.parts.back().polys;
    }
    if (s.fail()) throw std::runtime_error(path + ":" + std::to_string(lineno) + ": bad record");
  }
  close_part();
  h.rest = to_matrix(skin);
  h.regions =
      Eigen::Map<Eigen::VectorXi>(regions.data(), static_cast<Eigen::Index>(regions.size()));
  return h;
}

const Head& head(int n) {
  static std::map<int, Head> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  const char* dir = std::getenv("FAPMUSCLE_BENCH_HEADS");
  if (!dir)
    throw std::runtime_error("set FAPMUSCLE_BENCH_HEADS (see native/bench/frame_bench.cpp)");
  return cache[n] = read_head(std::string(dir) + "/head_" + std::to_string(n) + ".rig");
}

FaceRig build(const Head& h, bool relax_folds = true) {
  RigSettings settings;
  if (!relax_folds) settings.fold_rounds = 0;
  return FaceRig(h.rest, h.polys, h.points, h.regions, h.parts, settings);
}

// Every low-level FAP at `fraction` of its range maximum (unsupported ones the rig zeroes).
std::array<double, kNumFaps> all_faps(double fraction) {
  std::array<double, kNumFaps> f{};
  for (int fap = 3; fap <= kNumFaps; ++fap) f[fap - 1] = fraction * fap_info(fap).range_max;
  return f;
}

// The head of state.range(0) vertices, or null with the benchmark skipped (no dump).
const Head* head_or_skip(benchmark::State& state) {
  try {
    return &head(static_cast<int>(state.range(0)));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return nullptr;
  }
}

void BM_RigFrame(benchmark::State& state) {
  const Head* h = head_or_skip(state);
  if (!h) return;
  FaceRig rig = build(*h, state.range(1) != 0);
  // Frames alternate between p% and 0.9 p% of every FAP's range maximum (range(2) = p): 10% is
  // what the shared tracks reach; at 50% the lips are driven through each other and fold
  // relaxation spends its budget on folds no face can undo.
  const double p = 0.01 * static_cast<double>(state.range(2));
  const auto a = all_faps(p), b = all_faps(0.9 * p);
  const double viseme[3] = {4, 9, 40}, expression[4] = {1, 40, 0, 0};  // blend of two, joy
  // Not timed: the jump from neutral, and the limits of FAPs past half their range, found
  // once per rig (face_rig.h, fold_limit).
  rig.evaluate(a.data(), viseme, expression);
  rig.evaluate(b.data(), viseme, expression);
  long frame = 0, iterations = 0, folds = 0;
  for (auto _ : state) {
    rig.evaluate((frame++ % 2 ? b : a).data(), viseme, expression);
    const FaceRig::FrameReport last = rig.last_frame();
    iterations += last.solve.iterations;
    folds += last.folds.found;
    benchmark::DoNotOptimize(rig.skin().data());
  }
  state.counters["vertices"] = rig.vertex_count();
  state.counters["solves_per_frame"] = static_cast<double>(iterations) / frame;
  state.counters["folds_per_frame"] = static_cast<double>(folds) / frame;
  state.counters["unsupported_faps"] = static_cast<double>(rig.unsupported().size());
}
BENCHMARK(BM_RigFrame)
    ->ArgNames({"vertices", "relax", "percent"})
    ->Args({10000, 1, 10})
    ->Args({10000, 0, 10})
    ->Args({10000, 1, 50})
    ->Args({10000, 0, 50})
    ->Args({100000, 1, 10})
    ->Args({100000, 0, 10})
    ->Args({100000, 1, 50})
    ->Args({100000, 0, 50})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

// A realistic expression solved cold, as `bench`'s expression_ms: the rig back at neutral, then
// joy with viseme 10 at full weight (range(1) = 0) or surprise (1). The neutral frame costs a copy.
void BM_ColdExpression(benchmark::State& state) {
  const Head* h = head_or_skip(state);
  if (!h) return;
  FaceRig rig = build(*h);
  constexpr double kFullWeight = 63, kVisemeA = 10, kJoy = 1, kSurprise = 6;
  const bool surprise = state.range(1) != 0;
  const double viseme_a[3] = {kVisemeA, kVisemeA, kFullWeight};
  const double* viseme = surprise ? nullptr : viseme_a;
  const double expression[4] = {surprise ? kSurprise : kJoy, kFullWeight, 0, 0};
  const std::array<double, kNumFaps> neutral{};
  long frames = 0, iterations = 0;
  for (auto _ : state) {
    rig.evaluate(neutral.data());
    rig.evaluate(neutral.data(), viseme, expression);
    iterations += rig.last_frame().solve.iterations;
    ++frames;
    benchmark::DoNotOptimize(rig.skin().data());
  }
  state.counters["vertices"] = rig.vertex_count();
  state.counters["solves_per_frame"] = static_cast<double>(iterations) / frames;
}
BENCHMARK(BM_ColdExpression)
    ->ArgNames({"vertices", "surprise"})
    ->Args({10000, 0})
    ->Args({10000, 1})
    ->Args({100000, 0})
    ->Args({100000, 1})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

void BM_RigBuild(benchmark::State& state) {
  const Head* h = head_or_skip(state);
  if (!h) return;
  for (auto _ : state) {
    FaceRig rig = build(*h);
    benchmark::DoNotOptimize(rig.skin().data());
  }
  state.counters["vertices"] = static_cast<double>(h->rest.rows());
}
BENCHMARK(BM_RigBuild)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

}  // namespace
}  // namespace fapmuscle
