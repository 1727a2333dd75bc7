// The decoder against the forms real players write, and against bad input.
#include "fap/fap_decode.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#include "fap_test_util.h"

namespace fapmuscle {
namespace {

using test::mask_line;

// Two frames: FAP 3 and 19 in the first, FAP 3 alone in the second.
std::string two_frames(int mask_tokens = 68) {
  return "2.1 joy.fap 25 2\n" + mask_line({3, 19}, mask_tokens) + "\n0 120 -30\n" +
         mask_line({3}, mask_tokens) + "\n1 240\n";
}

TEST(FapDecode, ReadsHeaderMaskAndValues) {
  FapTrack t = decode_fap_text(two_frames());
  EXPECT_EQ(t.version, "2.1");
  EXPECT_EQ(t.name, "joy.fap");
  EXPECT_DOUBLE_EQ(t.fps, 25);
  ASSERT_EQ(t.frames, 2);
  EXPECT_EQ(t.value(0, 3), 120);
  EXPECT_EQ(t.value(0, 19), -30);
  EXPECT_EQ(t.value(1, 3), 240);
  EXPECT_EQ(t.mask[0 * kNumFaps + 2], 1);
  EXPECT_EQ(t.mask[0 * kNumFaps + 18], 1);
  EXPECT_EQ(t.mask[1 * kNumFaps + 18], 0);
  EXPECT_EQ(t.frame_numbers, (std::vector<std::int64_t>{0, 1}));
}

TEST(FapDecode, UntransmittedFapsKeepTheirLastValue) {
  FapTrack t = decode_fap_text(two_frames());
  EXPECT_EQ(t.value(1, 19), -30);  // frame 1 does not transmit FAP 19
  EXPECT_EQ(t.value(0, 4), 0);     // never transmitted: neutral
}

TEST(FapDecode, SixtyNineTokenMasksReadLikeSixtyEight) {
  FapTrack a = decode_fap_text(two_frames(68));
  FapTrack b = decode_fap_text(two_frames(69));
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.mask, b.mask);
}

TEST(FapDecode, AcceptsCommentsTabsCrlfBlankLinesAndNoFinalNewline) {
  std::string m1 = mask_line({3, 19}), m2 = mask_line({3});
  for (char& c : m2)
    if (c == ' ') c = '\t';
  std::string text = "# written by hand\r\n\r\n2.1 joy.fap 25 2   # header\r\n" + m1 +
                     "\r\n  # between mask and values\r\n0\t120  -30 \r\n\t\n" + m2 + "\r\n1 240";
  FapTrack a = decode_fap_text(text);
  FapTrack b = decode_fap_text(two_frames());
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.mask, b.mask);
  EXPECT_EQ(a.name, "joy.fap");
}

TEST(FapDecode, DecimalAndSignedValues) {
  FapTrack t =
      decode_fap_text("2.1 d 30.5 1\n" + mask_line({3, 4, 5, 6}) + "\n0 12.5 -0.25 +7 1e2\n");
  EXPECT_DOUBLE_EQ(t.fps, 30.5);
  EXPECT_EQ(t.value(0, 3), 12.5);
  EXPECT_EQ(t.value(0, 4), -0.25);
  EXPECT_EQ(t.value(0, 5), 7);
  EXPECT_EQ(t.value(0, 6), 100);
}

TEST(FapDecode, NumbersOfEveryLengthMatchStrtod) {
  // The integer fast path converts up to 7 digits at once: check it against strtod on numbers
  // of 1..19 digits, signs, leading zeros, tabs, decimals, and a value at the very end.
  std::mt19937_64 rng(7);
  std::string all = mask_line({});
  for (int i = 3; i <= 68; ++i) all[2 * (i - 1)] = '1';
  for (int round = 0; round < 300; ++round) {
    std::string text = "2.1 x 25 1\n" + all + "\n0";
    std::vector<double> want;
    for (int i = 0; i < 66; ++i) {
      std::string digits = std::to_string(rng() % 10);
      for (int n = static_cast<int>(rng() % 19); n > 0; --n) digits += char('0' + rng() % 10);
      std::string tok = (rng() % 3 == 0 ? "-" : rng() % 5 == 0 ? "+" : "") + digits;
      if (rng() % 6 == 0) tok += "." + std::to_string(rng() % 1000);
      text += (rng() % 3 ? " " : "\t") + tok;
      want.push_back(std::strtod(tok.c_str(), nullptr));
    }
    if (round % 2) text += "\n";
    DecodeOptions every_value;  // 19 digits are far past any FAP's range
    every_value.value_limit = 0;
    FapTrack t = decode_fap_text(text, "<text>", every_value);
    for (int i = 0; i < 66; ++i) ASSERT_EQ(t.values[2 + i], want[i]) << "round " << round;
  }
}

TEST(FapDecode, NameWithSpacesAndVersionTwoZeroKeptAsWritten) {
  // Version 2.0 values are kept as written: no player documents a different unit (VREng's
  // extra 2.0 factor is unexplained by its own author), so the decoder does not rescale.
  std::string body = mask_line({3}) + "\n0 100\n";
  FapTrack a = decode_fap_text("2.0 AU Interpolation_2.fap 25 1\n" + body);
  FapTrack b = decode_fap_text("2.1 x 25 1\n" + body);
  EXPECT_EQ(a.version, "2.0");
  EXPECT_EQ(a.name, "AU Interpolation_2.fap");
  EXPECT_EQ(a.values, b.values);
}

TEST(FapDecode, VisemeAndExpressionLongAndShortForms) {
  // Xface: viseme select1 select2 blend def, expression select1 int1 select2 int2 init def.
  FapTrack x =
      decode_fap_text("2.1 x 25 1\n" + mask_line({1, 2, 3}) + "\n0 3 7 20 1 1 50 6 10 0 1 99\n");
  EXPECT_EQ(x.viseme, (std::vector<double>{3, 7, 20}));
  EXPECT_EQ(x.expression, (std::vector<double>{1, 50, 6, 10}));
  EXPECT_EQ(x.value(0, 3), 99);
  EXPECT_EQ(x.value(0, 1), 0);  // columns 0 and 1 stay unused
  // Greta: one integer each; the viseme fills both selects at full weight, the expression
  // select1 at full intensity.
  FapTrack g = decode_fap_text("2.1 x 25 1\n" + mask_line({1, 2, 3}, 69) + "\n0 5 2 99\n");
  EXPECT_EQ(g.viseme, (std::vector<double>{5, 5, 63}));
  EXPECT_EQ(g.expression, (std::vector<double>{2, 63, 0, 0}));
  EXPECT_EQ(g.value(0, 3), 99);
  // Mixed forms.
  FapTrack m1 = decode_fap_text("2.1 x 25 1\n" + mask_line({1, 2}) + "\n0 4 1 50 6 10 0 1\n");
  EXPECT_EQ(m1.viseme, (std::vector<double>{4, 4, 63}));
  EXPECT_EQ(m1.expression, (std::vector<double>{1, 50, 6, 10}));
  FapTrack m2 = decode_fap_text("2.1 x 25 1\n" + mask_line({1, 2}) + "\n0 3 7 20 1 6\n");
  EXPECT_EQ(m2.viseme, (std::vector<double>{3, 7, 20}));
  EXPECT_EQ(m2.expression, (std::vector<double>{6, 63, 0, 0}));
  // Only FAP 1, Greta's 1-Welcome form.
  FapTrack w = decode_fap_text("2.1 w 25 1\n" + mask_line({1}, 69) + "\n0 0\n");
  EXPECT_EQ(w.viseme, (std::vector<double>{0, 0, 63}));
}

TEST(FapDecode, VisemeHeldWhenNotTransmitted) {
  FapTrack t = decode_fap_text("2.1 x 25 2\n" + mask_line({1}) + "\n0 3 7 20 0\n" + mask_line({3}) +
                               "\n1 5\n");
  EXPECT_EQ(t.viseme, (std::vector<double>{3, 7, 20, 3, 7, 20}));
  EXPECT_EQ(t.mask[kNumFaps + 0], 0);
}

TEST(FapDecode, FillsInnerOuterLipCounterpartsByDefault) {
  std::string text = "2.1 x 25 3\n" + mask_line({4}) + "\n0 50\n" + mask_line({52}) + "\n1 -20\n" +
                     mask_line({6, 53}) + "\n2 7 9\n";
  FapTrack t = decode_fap_text(text);
  EXPECT_EQ(t.value(0, 51), 50);  // outer upper midlip from the inner one
  EXPECT_EQ(t.mask[50], 0);       // the mask still says what the file sent
  EXPECT_EQ(t.value(1, 5), -20);  // inner lower midlip from the outer one
  EXPECT_EQ(t.value(1, 51), 50);  // held
  EXPECT_EQ(t.value(2, 6), 7);    // both given: each keeps its own
  EXPECT_EQ(t.value(2, 53), 9);
  DecodeOptions off;
  off.fill_pairs = false;
  FapTrack n = decode_fap_text(text, "x", off);
  EXPECT_EQ(n.value(0, 51), 0);
  EXPECT_EQ(n.value(1, 5), 0);
}

TEST(FapDecode, MirrorFillingIsAnOptionOffByDefault) {
  std::string text = "2.1 x 25 1\n" + mask_line({6, 31}) + "\n0 40 100\n";
  FapTrack t = decode_fap_text(text);
  EXPECT_EQ(t.value(0, 7), 0);
  EXPECT_EQ(t.value(0, 53), 40);  // counterpart still filled
  DecodeOptions o;
  o.fill_mirror = true;
  FapTrack m = decode_fap_text(text, "x", o);
  EXPECT_EQ(m.value(0, 7), 40);    // right lip corner from the left
  EXPECT_EQ(m.value(0, 54), 40);   // and its outer counterpart, via the filled 53
  EXPECT_EQ(m.value(0, 32), 100);  // right inner eyebrow
}

void expect_error(const std::string& text, const std::string& message,
                  const DecodeOptions& o = {}) {
  try {
    decode_fap_text(text, "joy.fap", o);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const FapFormatError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(FapDecode, ErrorsNameFileLineAndReason) {
  std::string m67 = mask_line({3}).substr(2);  // drop the first token
  expect_error("2.1 joy.fap 25 1\n" + m67 + "\n0 1\n",
               "joy.fap:2: mask has 67 tokens, expected 68 or 69");
  expect_error("# c\n2.1 joy.fap 25 1\n" + mask_line({3}) + " 1 1\n0 1\n",
               "joy.fap:3: mask has 70 tokens, expected 68 or 69");
  std::string m2 = mask_line({3});
  m2[4] = '2';
  expect_error("2.1 joy.fap 25 1\n" + m2 + "\n0 1\n",
               "joy.fap:2: mask token 3 is '2', expected 0 or 1");
  expect_error(
      "2.1 joy.fap 25 1\n" + mask_line({3, 4}) + "\n0 1\n",
      "joy.fap:3: value line has 1 values after the frame number, its mask (line 2) asks for 2");
  expect_error("2.1 joy.fap 25 1\n" + mask_line({1, 3}) + "\n0 1 2 3\n",
               "joy.fap:3: value line has 3 values after the frame number, its mask (line 2) asks "
               "for 2 or 5");
  expect_error("2.1 joy.fap 25 1\n" + mask_line({3}) + "\n0 abc\n",
               "joy.fap:3: value 1 'abc' is not a finite number");
  expect_error("2.1 joy.fap 25 1\n" + mask_line({3}) + "\n0 inf\n",
               "joy.fap:3: value 1 'inf' is not a finite number");
  expect_error("2.1 joy.fap 25 1\n" + mask_line({3}) + "\n0.5 1\n",
               "joy.fap:3: frame number '0.5' is not a whole number");
  expect_error("3.0 joy.fap 25 1\n", "joy.fap:1: unsupported version '3.0', expected 2.0 or 2.1");
  expect_error("2.1 joy.fap -25 1\n", "joy.fap:1: frame rate '-25' is not a positive number");
  expect_error("2.1 joy.fap 25 -1\n", "joy.fap:1: frame count '-1' is not a whole number >= 0");
  expect_error("2.1 25\n", "joy.fap:1: header has 2 tokens, expected 'VERSION NAME FPS NFRAMES'");
  expect_error("", "joy.fap:1: empty file, expected a header 'VERSION NAME FPS NFRAMES'");
  expect_error("2.1 joy.fap 25 1\n" + mask_line({3}) + "\n",
               "joy.fap:3: mask line 2 has no value line");
  expect_error("2.1 joy.fap 25 1\n" + mask_line({1}) + "\n0 15\n",
               "joy.fap:3: viseme is 15, expected a whole number 0..14");
  expect_error("2.1 joy.fap 25 1\n" + mask_line({2}) + "\n0 1 64 0 0 0 0\n",
               "joy.fap:3: expression_intensity1 is 64, expected 0..63");
}

TEST(FapDecode, HeaderFrameCountMustAgree) {
  std::string frame = mask_line({3}) + "\n0 1\n";
  expect_error("2.1 joy.fap 25 3\n" + frame + frame,
               "joy.fap:6: file ends after 2 frames, the header (line 1) says 3");
  expect_error("2.1 joy.fap 25 1\n" + frame + frame,
               "joy.fap:4: more frames than the header's 1 (line 1)");
  DecodeOptions lax;
  lax.strict_frame_count = false;
  EXPECT_EQ(decode_fap_text("2.1 joy.fap 25 3\n" + frame + frame, "x", lax).frames, 2);
  EXPECT_EQ(decode_fap_text("2.1 joy.fap 25 1\n" + frame + frame, "x", lax).frames, 2);
}

TEST(FapDecode, LyingHeaderDoesNotDriveAllocation) {
  DecodeOptions lax;
  lax.strict_frame_count = false;
  FapTrack t = decode_fap_text("2.1 x 25 2000000000\n" + mask_line({3}) + "\n0 1\n", "x", lax);
  EXPECT_EQ(t.frames, 1);
  EXPECT_LE(t.values.capacity(), 2u * kNumFaps);
  expect_error("2.1 x 25 1e12\n", "joy.fap:1: frame count '1e12' is too large");
}

TEST(FapDecode, MissingFileIsAnIoError) {
  EXPECT_THROW(decode_fap_file("/nonexistent/joy.fap"), FapIoError);
}

TEST(FapDecode, EverySharedFileDecodesWithTheHeadersFrameCount) {
  auto files = test::shared_fap_files();
  if (files.empty()) GTEST_SKIP() << "../shared/data/fap is absent";
  EXPECT_GT(files.size(), 150u);
  for (const auto& p : files) {
    SCOPED_TRACE(p.string());
    std::ifstream in(p);
    std::string header;
    std::getline(in, header);
    std::istringstream hs(header);
    std::vector<std::string> tok;
    for (std::string s; hs >> s;) tok.push_back(s);
    FapTrack t = decode_fap_file(p.string());
    EXPECT_EQ(t.frames, std::stoi(tok.back()));
    EXPECT_EQ(t.version, tok.front());
  }
}

TEST(FapDecode, XfaceJoyKnownValues) {
  auto p = test::shared_path("data/fap/xface/joy.fap");
  if (!std::filesystem::exists(p)) GTEST_SKIP() << p << " is absent";
  FapTrack t = decode_fap_file(p.string());
  ASSERT_EQ(t.frames, 108);
  // Frame 1 (third and fourth lines): "1 0 8 10 1 1 ..." for FAPs 3, 4, 5, 6, 7.
  EXPECT_EQ(t.value(1, 3), 0);
  EXPECT_EQ(t.value(1, 4), 8);
  EXPECT_EQ(t.value(1, 5), 10);
  EXPECT_EQ(t.value(1, 6), 1);
  EXPECT_EQ(t.frame_numbers[107], 107);
}

}  // namespace
}  // namespace fapmuscle
