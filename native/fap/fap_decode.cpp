#include "fap/fap_decode.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "fap/fap_number.h"
#include "fap/fap_pairs.h"
#include "fap/fap_table.h"
#include "fap/fap_text.h"

namespace fapmuscle {
namespace {

// The shortest frame is a 68-token mask line ("0 0 ... 0\n", 136 bytes) plus a value line
// holding just the frame number ("0\n"): reserve no more frames than the bytes allow, whatever
// the header claims.
constexpr size_t kMinBytesPerFrame = 138;

constexpr int kVisemeTokens = 4;      // Xface: select1 select2 blend def
constexpr int kExpressionTokens = 6;  // Xface: select1 int1 select2 int2 init_face def

struct Token {
  const char* b = nullptr;
  const char* e = nullptr;
  std::string str() const { return std::string(b, e); }
};

// Token separators: space, tab, and the CR of CRLF (plus \v, \f). '\n' ends a line.
struct SpaceTable {
  bool table[256] = {};
  constexpr SpaceTable() {
    for (char c : {' ', '\t', '\r', '\v', '\f'}) table[static_cast<unsigned char>(c)] = true;
  }
};
constexpr SpaceTable kSpace;
inline bool is_space(char c) { return kSpace.table[static_cast<unsigned char>(c)]; }
inline bool is_bit(char c) { return c == '0' || c == '1'; }
inline std::uint64_t load8(const char* p) {
  std::uint64_t w;
  std::memcpy(&w, p, 8);
  return w;
}

// Counts the digits at the start of the 8 bytes at p and, when fewer than 8, converts them into
// `value` without a loop (SWAR: the bytes of one 64-bit word as eight lanes). Returns 8 (and
// leaves `value`) when all 8 bytes are digits or the machine is not little-endian.
inline int leading_digits8(const char* p, std::uint64_t& value) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  const std::uint64_t w = load8(p);
  std::uint64_t x = w - 0x3030303030303030ull;  // each lane minus '0'
  // A lane's top bit is set when it is below '0' (the subtraction wrapped) or above '9' (adding
  // 0x46 carries it past 0x7F). Borrows and carries only run upward from a non-digit lane, so
  // the lowest flagged lane is exactly the first non-digit.
  const std::uint64_t flags = (x | (w + 0x4646464646464646ull)) & 0x8080808080808080ull;
  if (flags == 0) return 8;
  const int n = __builtin_ctzll(flags) >> 3;
  if (n == 0) return 0;
  // Keep the n digit lanes as the low-order digits of an 8-digit number (leading zeros), then
  // combine lanes pairwise: 8 x 1 digit -> 4 x 2 -> 2 x 4 -> one 8-digit value.
  x <<= 8 * (8 - n);
  x = x * 10 + (x >> 8);
  x = (((x & 0x000000FF000000FFull) * 0x000F424000000064ull) +
       (((x >> 16) & 0x000000FF000000FFull) * 0x0000271000000001ull)) >>
      32;
  value = static_cast<std::uint32_t>(x);
  return n;
#else
  (void)p;
  (void)value;
  return 8;
#endif
}

// Walks the text line by line and token by token; `#` at the start of a token comments out the
// rest of its line.
class Scanner {
 public:
  Scanner(std::string_view text, const std::string& name)
      : p_(text.data()), end_(text.data() + text.size()), name_(name) {}

  /// Moves to the next line holding a token; false at the end of the text.
  bool next_line() {
    while (p_ < end_) {
      ++line_;
      const char* nl = static_cast<const char*>(std::memchr(p_, '\n', end_ - p_));
      lb_ = p_;
      le_ = nl ? nl : end_;
      p_ = nl ? nl + 1 : end_;
      cur_ = lb_;
      skip_space();
      if (cur_ < le_) return true;
    }
    return false;
  }

  /// Next token of the current line; false when the line has no more.
  bool token(Token& t) {
    skip_space();
    if (cur_ >= le_) return false;
    t.b = cur_;
    while (cur_ < le_ && !is_space(*cur_)) ++cur_;
    t.e = cur_;
    return true;
  }

  /// The next token parsed as a finite number; false at the end of the line. On a token that
  /// is no number, `bad` is set to it and `out` is untouched.
  bool number(double& out, Token& bad) {
    skip_space();
    if (cur_ >= le_) return false;
    const char* b = cur_;
    // Fast path: a plain integer, the common case, converted while it is scanned.
    const char* c = b;
    bool neg = *c == '-';
    if (neg || *c == '+') ++c;
    const char* d = c;
    std::uint64_t v = 0;
    int n = end_ - d >= 8 ? leading_digits8(d, v) : 8;
    if (n < 8) {
      c = d + n;
    } else {  // near the end of the text, or 8+ digits: one digit at a time
      const char* lim = le_ - d > 18 ? d + 18 : le_;  // 18 digits cannot overflow 64 bits
      for (unsigned digit; c < lim && (digit = static_cast<unsigned>(*c - '0')) < 10u; ++c)
        v = v * 10 + digit;
    }
    if (c > d && (c == le_ || is_space(*c))) {
      cur_ = c;
      out = neg ? -static_cast<double>(v) : static_cast<double>(v);
      return true;
    }
    while (c < le_ && !is_space(*c)) ++c;
    cur_ = c;
    if (!parse_number(b, c, out)) bad = Token{b, c};
    return true;
  }

  /// Reads a mask line written the usual way (single 0/1 tokens, single spaces, 68 or 69 of
  /// them, then only whitespace or a comment). False, with nothing consumed, for anything else:
  /// the caller then takes the general path, which also explains errors.
  bool usual_mask(std::uint8_t* mask) {
    const char* c = cur_;
    if (le_ - c < 2 * kNumFaps - 1) return false;
    // Four "b " pairs per 64-bit word: every even byte '0' or '1', every odd byte ' '.
    static const std::uint64_t kPattern = load8("0 0 0 0 "),
                               kKeep = load8("\xFE\xFF\xFE\xFF\xFE\xFF\xFE\xFF");
    for (int w = 0; w < kNumFaps / 4 - 1; ++w)
      if ((load8(c + 8 * w) & kKeep) != kPattern) return false;
    for (int i = 4 * (kNumFaps / 4 - 1); i < kNumFaps; ++i) {  // the last 4 tokens
      if (!is_bit(c[2 * i]) || (i + 1 < kNumFaps && c[2 * i + 1] != ' ')) return false;
    }
    const char* rest = c + 2 * kNumFaps - 1;
    if (rest + 1 < le_ && rest[0] == ' ' && is_bit(rest[1]) &&
        (rest + 2 == le_ || is_space(rest[2])))
      rest += 2;  // Greta's 69th token
    else if (rest < le_ && !is_space(*rest))
      return false;
    const char* save = cur_;
    cur_ = rest;
    skip_space();
    if (cur_ < le_) {
      cur_ = save;
      return false;
    }
    for (int i = 0; i < kNumFaps; ++i) mask[i] = c[2 * i] == '1';
    return true;
  }

  int line() const { return line_; }
  [[noreturn]] void fail(const std::string& reason) const {
    throw FapFormatError(name_, line_, reason);
  }
  [[noreturn]] void fail_at(int line, const std::string& reason) const {
    throw FapFormatError(name_, line, reason);
  }

 private:
  void skip_space() {
    while (cur_ < le_ && is_space(*cur_)) ++cur_;
    if (cur_ < le_ && *cur_ == '#') cur_ = le_;
  }
  const char* p_;
  const char* end_;
  const char* lb_ = nullptr;
  const char* le_ = nullptr;
  const char* cur_ = nullptr;
  int line_ = 0;
  const std::string& name_;
};

std::string quote(const Token& t) {
  std::string s = t.str();
  if (s.size() > 24) s = s.substr(0, 21) + "...";
  return "'" + s + "'";
}

struct Header {
  std::string version, name;
  double fps = 0;
  long long frames = 0;
};

Header read_header(Scanner& sc) {
  if (!sc.next_line()) sc.fail_at(1, "empty file, expected a header 'VERSION NAME FPS NFRAMES'");
  std::vector<Token> tok;
  Token t;
  while (sc.token(t)) tok.push_back(t);
  if (tok.size() < 3)
    sc.fail("header has " + std::to_string(tok.size()) +
            " tokens, expected 'VERSION NAME FPS NFRAMES'");
  Header h;
  h.version = tok[0].str();
  if (h.version != "2.1" && h.version != "2.0")
    sc.fail("unsupported version " + quote(tok[0]) + ", expected 2.0 or 2.1");
  // NAME is everything between the version and the last two tokens (Greta writes names with
  // spaces, Xface writes Windows paths); its tokens are joined by single spaces.
  for (size_t i = 1; i + 2 < tok.size(); ++i) {
    if (i > 1) h.name += ' ';
    h.name.append(tok[i].b, tok[i].e);
  }
  h.name = printable_text(h.name);  // the name reaches Python as text
  const Token& f = tok[tok.size() - 2];
  const Token& n = tok[tok.size() - 1];
  if (!parse_number(f.b, f.e, h.fps) || !(h.fps > 0))
    sc.fail("frame rate " + quote(f) + " is not a positive number");
  double nf;
  if (!parse_number(n.b, n.e, nf) || nf < 0 || nf != std::floor(nf))
    sc.fail("frame count " + quote(n) + " is not a whole number >= 0");
  if (nf > INT_MAX) sc.fail("frame count " + quote(n) + " is too large");
  h.frames = static_cast<long long>(nf);
  return h;
}

// Parses a mask line into mask[0..67]; a 69th token (Greta's unused slot) must be 0/1 too.
void read_mask(Scanner& sc, std::uint8_t* mask) {
  if (sc.usual_mask(mask)) return;
  Token t;
  int n = 0;
  while (sc.token(t)) {
    bool ok = t.e - t.b == 1 && (*t.b == '0' || *t.b == '1');
    if (!ok)
      sc.fail("mask token " + std::to_string(n + 1) + " is " + quote(t) + ", expected 0 or 1");
    if (n < kNumFaps) mask[n] = *t.b == '1';
    ++n;
  }
  if (n != kNumFaps && n != kNumFaps + 1)
    sc.fail("mask has " + std::to_string(n) + " tokens, expected 68 or 69");
}

void check_select(Scanner& sc, double v, int max, const char* what) {
  if (v != std::floor(v) || v < 0 || v > max)
    sc.fail(std::string(what) + " is " + format_number(v) + ", expected a whole number 0.." +
            std::to_string(max));
}

void check_weight(Scanner& sc, double v, const char* what) {
  if (v < 0 || v > 63) sc.fail(std::string(what) + " is " + format_number(v) + ", expected 0..63");
}

// The far end of each FAP's range (index i: FAP i+1).
const std::array<double, kNumFaps>& range_ends() {
  static const std::array<double, kNumFaps> ends = [] {
    std::array<double, kNumFaps> e{};
    for (const FapInfo& f : fap_table())
      e[f.number - 1] = std::max(std::abs(f.range_min), std::abs(f.range_max));
    return e;
  }();
  return ends;
}

// `position` is the value's place on its line after the frame number (1-based).
[[noreturn]] void fail_value(Scanner& sc, double v, int fap, int position, double factor) {
  sc.fail("value " + std::to_string(position) + " (FAP " + std::to_string(fap) + " " +
          fap_info(fap).name + ") is " + format_number(v) + ", more than " + format_number(factor) +
          " times its range end " + format_number(range_ends()[fap - 1]) +
          ": no face moves that far; the file is damaged or not in FAPU");
}

}  // namespace

FapTrack decode_fap_text(std::string_view text, const std::string& name,
                         const DecodeOptions& options) {
  Scanner sc(text, name);
  Header h = read_header(sc);
  const int header_line = sc.line();

  FapTrack tr;
  tr.version = h.version;
  tr.name = h.name;
  tr.fps = h.fps;
  size_t cap = std::min<size_t>(static_cast<size_t>(h.frames), text.size() / kMinBytesPerFrame + 1);
  tr.values.reserve(cap * kNumFaps);
  tr.mask.reserve(cap * kNumFaps);
  tr.viseme.reserve(cap * kVisemeFields);
  tr.expression.reserve(cap * kExpressionFields);
  tr.frame_numbers.reserve(cap);

  // The state a frame starts from: untransmitted FAPs (and FAP 1/2 sub-fields) keep the value
  // of the last frame that transmitted them; before any frame did, they are 0 (neutral).
  double values[kNumFaps] = {};
  double vis[kVisemeFields] = {};
  double expr[kExpressionFields] = {};
  std::uint8_t mask[kNumFaps];
  // The value line's numbers after the frame number; a valid line has at most this many, a
  // longer one is only counted (it is an error).
  constexpr int kMaxValues = kNumFaps - 2 + kVisemeTokens + kExpressionTokens;
  double nums[kMaxValues];
  long long frames = 0;
  // The largest |value| each FAP may take, scaled once per track.
  std::array<double, kNumFaps> max_abs = range_ends();
  for (double& m : max_abs) m = options.value_limit > 0 ? m * options.value_limit : HUGE_VAL;

  while (sc.next_line()) {
    if (frames == h.frames && options.strict_frame_count)
      sc.fail("more frames than the header's " + std::to_string(h.frames) + " (line " +
              std::to_string(header_line) + ")");
    read_mask(sc, mask);
    const int mask_line = sc.line();
    if (!sc.next_line())
      sc.fail_at(mask_line + 1, "mask line " + std::to_string(mask_line) + " has no value line");

    Token bad;
    double fnum = 0;
    sc.number(fnum, bad);  // a line holding a token: there is a first one
    if (bad.b || fnum != std::floor(fnum) || std::fabs(fnum) > 9e15)
      sc.fail("frame number " + (bad.b ? quote(bad) : "'" + format_number(fnum) + "'") +
              " is not a whole number");
    int count = 0;
    for (double v; sc.number(v, bad); ++count) {
      if (bad.b)
        sc.fail("value " + std::to_string(count + 1) + " " + quote(bad) +
                " is not a finite number");
      if (count < kMaxValues) nums[count] = v;
    }
    int low = 0;
    for (int i = 2; i < kNumFaps; ++i) low += mask[i];
    // FAP 1 and FAP 2 each take their long (Xface) or short (Greta) form; the sums of the
    // possible forms are all distinct, so the token count tells them apart.
    int vis_n = -1, expr_n = -1;
    for (int a : {1, kVisemeTokens}) {
      for (int b : {1, kExpressionTokens}) {
        int va = mask[0] ? a : 0, eb = mask[1] ? b : 0;
        if (low + va + eb == count) vis_n = va, expr_n = eb;
      }
    }
    if (vis_n < 0) {
      std::string expect;
      for (int a : {1, kVisemeTokens}) {
        for (int b : {1, kExpressionTokens}) {
          std::string e = std::to_string(low + (mask[0] ? a : 0) + (mask[1] ? b : 0));
          if (expect.empty()) {
            expect = e;
          } else if (expect != e && expect.find(" or " + e) == std::string::npos &&
                     expect.rfind(e + " or ", 0) != 0) {
            expect += " or " + e;
          }
        }
      }
      sc.fail("value line has " + std::to_string(count) +
              " values after the frame number, its mask (line " + std::to_string(mask_line) +
              ") asks for " + expect);
    }
    const double* v = nums;
    if (vis_n == 1) {
      check_select(sc, v[0], kNumVisemes - 1, "viseme");
      vis[0] = vis[1] = v[0];  // Greta's single viseme: both selects, full weight
      vis[2] = 63;
    } else if (vis_n == kVisemeTokens) {
      check_select(sc, v[0], kNumVisemes - 1, "viseme_select1");
      check_select(sc, v[1], kNumVisemes - 1, "viseme_select2");
      check_weight(sc, v[2], "viseme_blend");
      vis[0] = v[0], vis[1] = v[1], vis[2] = v[2];  // v[3] viseme_def is ignored
    }
    v += vis_n;
    if (expr_n == 1) {
      check_select(sc, v[0], kNumExpressions - 1, "expression");
      expr[0] = v[0], expr[1] = 63, expr[2] = 0, expr[3] = 0;
    } else if (expr_n == kExpressionTokens) {
      check_select(sc, v[0], kNumExpressions - 1, "expression_select1");
      check_weight(sc, v[1], "expression_intensity1");
      check_select(sc, v[2], kNumExpressions - 1, "expression_select2");
      check_weight(sc, v[3], "expression_intensity2");
      for (int k = 0; k < kExpressionFields; ++k) expr[k] = v[k];  // init_face, def ignored
    }
    v += expr_n;
    for (int i = 2; i < kNumFaps; ++i) {
      if (!mask[i]) continue;
      if (std::fabs(*v) > max_abs[i])
        fail_value(sc, *v, i + 1, static_cast<int>(v - nums) + 1, options.value_limit);
      values[i] = *v++;
    }
    fill_pairs(values, mask, options);

    tr.values.insert(tr.values.end(), values, values + kNumFaps);
    tr.mask.insert(tr.mask.end(), mask, mask + kNumFaps);
    tr.viseme.insert(tr.viseme.end(), vis, vis + kVisemeFields);
    tr.expression.insert(tr.expression.end(), expr, expr + kExpressionFields);
    tr.frame_numbers.push_back(static_cast<std::int64_t>(fnum));
    ++frames;
  }
  if (frames != h.frames && options.strict_frame_count)
    sc.fail_at(sc.line() + 1, "file ends after " + std::to_string(frames) +
                                  " frames, the header (line " + std::to_string(header_line) +
                                  ") says " + std::to_string(h.frames));
  tr.frames = static_cast<int>(frames);
  return tr;
}

std::string read_text_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw FapIoError(path, std::string("cannot open: ") + std::strerror(errno), errno);
  std::string text;
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  bool bad = std::ferror(f);
  int err = errno;
  std::fclose(f);
  if (bad) throw FapIoError(path, std::string("cannot read: ") + std::strerror(err), err);
  return text;
}

FapTrack decode_fap_file(const std::string& path, const DecodeOptions& options) {
  return decode_fap_text(read_text_file(path), path, options);
}

}  // namespace fapmuscle
