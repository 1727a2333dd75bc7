// Number parsing for the FAP readers: an integer fast path, std::from_chars for the rest.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>

namespace fapmuscle {

/// Parses [b, e) as a finite decimal number (optional sign, integer or decimal, exponent).
/// Returns false for anything else, including "inf", "nan" and out-of-range values.
inline bool parse_number(const char* b, const char* e, double& out) {
  const char* p = b;
  bool neg = false;
  if (p < e && (*p == '-' || *p == '+')) {
    neg = *p == '-';
    ++p;
  }
  const char* digits = p;
  std::uint64_t v = 0;
  // Up to 18 digits cannot overflow 64 bits; most FAP values are short integers.
  while (p < e && p - digits < 18 && static_cast<unsigned>(*p - '0') < 10u) {
    v = v * 10 + static_cast<unsigned>(*p - '0');
    ++p;
  }
  if (p == e && p > digits) {
    out = neg ? -static_cast<double>(v) : static_cast<double>(v);
    return true;
  }
  // from_chars takes no leading '+' and parses "inf"/"nan": strip the one, reject the other.
  const char* s = (b < e && *b == '+') ? b + 1 : b;
  if (s == e || *s == '+' || (s != b && *s == '-')) return false;
  auto r = std::from_chars(s, e, out, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(out);
}

/// Appends the shortest text that reads back as `v`: whole values as integers ("15"), others
/// as std::to_chars gives them ("0.25", "1e+20"). Used by the encoder and in messages.
inline void append_number(std::string& out, double v) {
  char buf[32];
  std::to_chars_result r = (v == std::floor(v) && std::fabs(v) < 1e15)
                               ? std::to_chars(buf, buf + sizeof buf, static_cast<long long>(v))
                               : std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

inline std::string format_number(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

}  // namespace fapmuscle
