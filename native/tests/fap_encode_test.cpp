// The encoder: players' layout, exact numbers, and decode(encode(t)) == t.
#include "fap/fap_encode.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "fap/fap_decode.h"
#include "fap_test_util.h"

namespace fapmuscle {
namespace {

bool same(const FapTrack& a, const FapTrack& b) {
  return a.version == b.version && a.name == b.name && a.fps == b.fps && a.frames == b.frames &&
         a.values == b.values && a.mask == b.mask && a.viseme == b.viseme &&
         a.expression == b.expression && a.frame_numbers == b.frame_numbers;
}

FapTrack small_track() {
  FapTrack t;
  t.name = "hand made";
  t.fps = 29.97;
  t.resize(2);
  t.mask[2] = 1;  // FAP 3
  t.values[2] = 100;
  t.mask[30] = 1;  // FAP 31
  t.values[30] = -0.1;
  t.mask[kNumFaps + 0] = 1;  // frame 1: viseme
  t.viseme[kVisemeFields + 0] = 3;
  t.viseme[kVisemeFields + 1] = 7;
  t.viseme[kVisemeFields + 2] = 12.5;
  t.values[kNumFaps + 2] = 100;  // held
  t.values[kNumFaps + 30] = -0.1;
  return t;
}

TEST(FapEncode, WritesPlayersLayout) {
  std::string s = encode_fap(small_track());
  std::string m0 = test::mask_line({3, 31}), m1 = test::mask_line({1});
  EXPECT_EQ(s, "2.1 hand made 29.97 2\n" + m0 + "\n0 100 -0.1\n" + m1 + "\n1 3 7 12.5 0\n");
}

TEST(FapEncode, ExpressionSubFields) {
  FapTrack t;
  t.resize(1);
  t.mask[1] = 1;
  t.expression = {1, 63, 6, 10};
  EXPECT_EQ(encode_fap(t), "2.1 track 25 1\n" + test::mask_line({2}) + "\n0 1 63 6 10 0 0\n");
}

TEST(FapEncode, RoundTripsHandMadeTrack) {
  FapTrack t = small_track();
  EXPECT_TRUE(same(decode_fap_text(encode_fap(t)), t));
}

TEST(FapEncode, NumbersReadBackExactly) {
  FapTrack t;
  t.resize(1);
  const double vals[] = {0.1, 1.0 / 3.0, -1e-7, 123456789.125, 1e20, -0.0};
  for (int i = 0; i < 6; ++i) t.mask[2 + i] = 1, t.values[2 + i] = vals[i];
  DecodeOptions every_value;  // 1e20 is far past any FAP's range
  every_value.value_limit = 0;
  FapTrack back = decode_fap_text(encode_fap(t), "<text>", every_value);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(back.values[2 + i], vals[i]) << i;
}

TEST(FapEncode, NameKeepsOneHeaderField) {
  FapTrack t;
  t.name = "  two\twords\n#x ";
  t.resize(0);
  FapTrack back = decode_fap_text(encode_fap(t));
  EXPECT_EQ(back.name, "two words _#x");
}

TEST(FapEncode, RejectsTracksTheDecoderWouldNot) {
  FapTrack t;
  t.resize(1);
  t.mask[0] = 1;
  t.viseme = {15, 0, 0};
  EXPECT_THROW(encode_fap(t), std::invalid_argument);
  t.viseme = {1, 0, 64};
  EXPECT_THROW(encode_fap(t), std::invalid_argument);
  t.mask[0] = 0;  // not transmitted: not written, not checked
  EXPECT_NO_THROW(encode_fap(t));
  t.values.resize(3);
  EXPECT_THROW(encode_fap(t), std::invalid_argument);
}

TEST(FapEncode, WriteFileThenDecode) {
  auto path = std::filesystem::temp_directory_path() / "fapmuscle_encode_test.fap";
  FapTrack t = small_track();
  write_fap_file(t, path.string());
  EXPECT_TRUE(same(decode_fap_file(path.string()), t));
  std::filesystem::remove(path);
  EXPECT_THROW(write_fap_file(t, "/nonexistent/dir/x.fap"), FapIoError);
}

TEST(FapEncode, RoundTripsEverySharedFile) {
  auto files = test::shared_fap_files();
  if (files.empty()) GTEST_SKIP() << "../shared/data/fap is absent";
  for (const auto& p : files) {
    SCOPED_TRACE(p.string());
    FapTrack t = decode_fap_file(p.string());
    FapTrack back = decode_fap_text(encode_fap(t));
    EXPECT_TRUE(same(back, t));
    // Without pair filling too: the encoder writes only what was transmitted.
    DecodeOptions raw;
    raw.fill_pairs = false;
    FapTrack r = decode_fap_file(p.string(), raw);
    EXPECT_TRUE(same(decode_fap_text(encode_fap(r), "x", raw), r));
  }
}

}  // namespace
}  // namespace fapmuscle
