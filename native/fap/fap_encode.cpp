#include "fap/fap_encode.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "fap/fap_error.h"
#include "fap/fap_number.h"
#include "fap/fap_track_check.h"

namespace fapmuscle {
namespace {

void put_number(std::string& out, double v) { append_number(out, v); }

// The header's NAME is one or more tokens: keep it so, as the decoder will read it.
std::string header_name(const std::string& name) {
  std::string out;
  bool space = false;
  for (char c : name) {
    bool ws = c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
    if (ws) {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    if (c == '#' && (out.empty() || out.back() == ' ')) out += '_';  // '#' would start a comment
    out += c;
  }
  return out;
}

}  // namespace

std::string encode_fap(const FapTrack& t) {
  check_track_values(t);
  std::string out;
  out.reserve(64 + static_cast<size_t>(t.frames) * (2 * kNumFaps + 8 * kNumFaps));
  out += t.version;
  out += ' ';
  out += header_name(t.name);
  out += ' ';
  put_number(out, t.fps);
  out += ' ';
  put_number(out, t.frames);
  out += '\n';
  for (int f = 0; f < t.frames; ++f) {
    const size_t row = static_cast<size_t>(f) * kNumFaps;
    const std::uint8_t* m = &t.mask[row];
    for (int i = 0; i < kNumFaps; ++i) {
      if (i) out += ' ';
      out += m[i] ? '1' : '0';
    }
    out += '\n';
    put_number(out, static_cast<double>(t.frame_numbers[f]));
    if (m[0]) {
      const double* s = &t.viseme[static_cast<size_t>(f) * kVisemeFields];
      for (int k = 0; k < kVisemeFields; ++k) out += ' ', put_number(out, s[k]);
      out += " 0";  // viseme_def
    }
    if (m[1]) {
      const double* s = &t.expression[static_cast<size_t>(f) * kExpressionFields];
      for (int k = 0; k < kExpressionFields; ++k) out += ' ', put_number(out, s[k]);
      out += " 0 0";  // init_face, expression_def
    }
    for (int i = 2; i < kNumFaps; ++i) {
      if (m[i]) out += ' ', put_number(out, t.values[row + i]);
    }
    out += '\n';
  }
  return out;
}

void write_fap_file(const FapTrack& track, const std::string& path) {
  std::string text = encode_fap(track);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw FapIoError(path, std::string("cannot write: ") + std::strerror(errno), errno);
  size_t n = std::fwrite(text.data(), 1, text.size(), f);
  int err = errno;
  bool closed = std::fclose(f) == 0;
  if (!closed && n == text.size()) err = errno;
  if (n != text.size() || !closed)
    throw FapIoError(path, std::string("cannot write: ") + std::strerror(err), err);
}

}  // namespace fapmuscle
