// FaceRig: build and full frames (every supported FAP active) on the sample head.
//
//   /usr/bin/python3 native/bench/frame_bench_heads.py /tmp/heads 10000 100000
//   FAPMUSCLE_BENCH_HEADS=/tmp/heads build/rig_bench
// Heads are the sample head dumped by frame_bench_heads.py (the generator is Python).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "rig/face_rig.h"

namespace fapmuscle {
namespace {

struct Head {
  MatX3 verts;
  std::vector<std::vector<int>> polys;
  Eigen::VectorXi regions;
  std::map<std::string, FeaturePointInput> points;
  std::vector<RigPart> parts;
};

/// Reads DIR/head_N.rig (format in frame_bench_heads.py); nullptr when absent.
std::unique_ptr<Head> load_head(int n) {
  const char* dir = std::getenv("FAPMUSCLE_BENCH_HEADS");
  if (!dir) return nullptr;
  std::ifstream in(std::string(dir) + "/head_" + std::to_string(n) + ".rig");
  if (!in) return nullptr;
  auto h = std::make_unique<Head>();
  std::vector<Vec3> v;
  std::vector<std::vector<int>> f;
  std::vector<int> r;
  RigPart* part = nullptr;
  auto flush = [&] {
    MatX3 m(v.size(), 3);
    for (size_t i = 0; i < v.size(); ++i) m.row(i) = v[i].transpose();
    if (part) {
      part->rest = m;
      part->polys = f;
    } else {
      h->verts = m;
      h->polys = f;
    }
    v.clear();
    f.clear();
  };
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      Vec3 p;
      s >> p.x() >> p.y() >> p.z();
      v.push_back(p);
    } else if (tag == "f") {
      std::vector<int> poly;
      int i;
      while (s >> i) poly.push_back(i);
      f.push_back(poly);
    } else if (tag == "r") {
      int id;
      s >> id;
      r.push_back(id);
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
      h->points[id] = fp;
    } else if (tag == "p") {
      flush();
      h->parts.emplace_back();
      s >> h->parts.back().name;
      part = &h->parts.back();
    }
  }
  flush();
  h->regions = Eigen::Map<Eigen::VectorXi>(r.data(), static_cast<Eigen::Index>(r.size()));
  return h;
}

const Head* head(int n) {
  static std::map<int, std::unique_ptr<Head>> cache;
  auto it = cache.find(n);
  if (it == cache.end()) it = cache.emplace(n, load_head(n)).first;
  return it->second.get();
}

/// Every supported low-level FAP at 30% of its range's top (bottom for a 0 top).
std::array<double, kNumFaps> all_faps(const FaceRig& rig, double scale) {
  std::array<double, kNumFaps> f{};
  for (const FapInfo& info : fap_table()) {
    if (info.number < 3 || rig.unsupported().count(info.number)) continue;
    f[info.number - 1] = scale * 0.3 * (info.range_max ? info.range_max : info.range_min);
  }
  return f;
}

void BM_RigBuild(benchmark::State& state) {
  const Head* h = head(static_cast<int>(state.range(0)));
  if (!h) return state.SkipWithError("set FAPMUSCLE_BENCH_HEADS (see the file's header)");
  for (auto _ : state) {
    FaceRig rig(h->verts, h->polys, h->points, h->regions, h->parts, RigSettings{});
    benchmark::DoNotOptimize(rig.vertex_count());
  }
}

void BM_RigFrame(benchmark::State& state) {
  const Head* h = head(static_cast<int>(state.range(0)));
  if (!h) return state.SkipWithError("set FAPMUSCLE_BENCH_HEADS (see the file's header)");
  FaceRig rig(h->verts, h->polys, h->points, h->regions, h->parts, RigSettings{});
  // Two nearby frames alternating, as in a track, so the warm start is what is measured.
  const auto a = all_faps(rig, 1.0), b = all_faps(rig, 1.02);
  bool flip = false;
  for (auto _ : state) {
    rig.evaluate((flip = !flip) ? a.data() : b.data());
    benchmark::DoNotOptimize(rig.skin().data());
  }
  state.counters["iterations"] = rig.last_report().iterations;
}

BENCHMARK(BM_RigBuild)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_RigFrame)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fapmuscle
