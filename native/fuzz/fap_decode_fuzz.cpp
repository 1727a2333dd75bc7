// libFuzzer target: the .fap decoder (and, for inputs starting with '<', the .fdp reader) must
// either succeed or throw FapFormatError, never crash; a decoded track must survive
// encode -> decode unchanged.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fap/fap_decode.h"
#include "fap/fap_encode.h"
#include "fap/fap_resample.h"
#include "fap/fdp_reader.h"

namespace {

bool same(const fapmuscle::FapTrack& a, const fapmuscle::FapTrack& b) {
  return a.version == b.version && a.name == b.name && a.fps == b.fps && a.frames == b.frames &&
         a.values == b.values && a.mask == b.mask && a.viseme == b.viseme &&
         a.expression == b.expression && a.frame_numbers == b.frame_numbers;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace fapmuscle;
  std::string text(reinterpret_cast<const char*>(data), size);
  if (!text.empty() && text[0] == '<') {
    try {
      read_fdp_text(text, "fuzz.fdp");
    } catch (const FapFormatError&) {
    }
    return 0;
  }
  // The first byte picks the options, so every combination gets explored.
  DecodeOptions o;
  unsigned char sel = size ? data[0] : 0;
  o.fill_pairs = !(sel & 1);
  o.fill_mirror = sel & 2;
  o.strict_frame_count = !(sel & 4);
  FapTrack t;
  try {
    t = decode_fap_text(text, "fuzz.fap", o);
  } catch (const FapFormatError&) {
    return 0;
  }
  FapTrack back = decode_fap_text(encode_fap(t), "re-encoded", o);
  if (!same(t, back)) {
    std::fprintf(stderr, "decode(encode(t)) != t\n");
    std::abort();
  }
  if (t.frames > 0 && t.frames < 2000 && t.fps > 1 && t.fps < 1000) {
    FapTrack r = resample(t, 60, o);
    if (!same(decode_fap_text(encode_fap(r), "resampled", o), r)) {
      std::fprintf(stderr, "resampled track does not survive encode/decode\n");
      std::abort();
    }
  }
  return 0;
}
