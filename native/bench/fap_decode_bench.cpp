// Decoder and encoder throughput on a generated 100,000 frames x 66 FAPs track.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>

#include "fap/fap_decode.h"
#include "fap/fap_encode.h"

namespace {

constexpr int kFrames = 100000;

// Every low-level FAP (3..68) in every frame; values from a fixed linear congruential
// generator in -600..600 (integers) or with two decimals.
std::string generated_track(bool decimals) {
  std::uint64_t state = 12345;
  auto next = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<int>((state >> 33) % 1201) - 600;
  };
  std::string text = "2.1 bench.fap 25 " + std::to_string(kFrames) + "\n";
  std::string mask = "0 0";
  for (int i = 2; i < 68; ++i) mask += " 1";
  mask += '\n';
  for (int f = 0; f < kFrames; ++f) {
    text += mask;
    text += std::to_string(f);
    for (int i = 2; i < 68; ++i) {
      text += ' ';
      int v = next();
      text += std::to_string(v);
      if (decimals) text += "." + std::to_string(std::abs(v) % 100);
    }
    text += '\n';
  }
  return text;
}

void decode(benchmark::State& state, bool decimals) {
  const std::string text = generated_track(decimals);
  for (auto _ : state) {
    fapmuscle::FapTrack t = fapmuscle::decode_fap_text(text);
    benchmark::DoNotOptimize(t.values.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * text.size());
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(kFrames) * state.iterations(),
                                                  benchmark::Counter::kIsRate);
}

void BM_DecodeIntegers(benchmark::State& s) { decode(s, false); }
void BM_DecodeDecimals(benchmark::State& s) { decode(s, true); }

void BM_Encode(benchmark::State& state) {
  const fapmuscle::FapTrack t = fapmuscle::decode_fap_text(generated_track(false));
  size_t bytes = 0;
  for (auto _ : state) {
    std::string s = fapmuscle::encode_fap(t);
    bytes += s.size();
    benchmark::DoNotOptimize(s.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
}

BENCHMARK(BM_DecodeIntegers)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DecodeDecimals)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Encode)->Unit(benchmark::kMillisecond);

}  // namespace
