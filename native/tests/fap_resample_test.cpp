// Resampling: linear low-level values and weights, nearest selects, same duration.
#include "fap/fap_resample.h"

#include <gtest/gtest.h>

#include "fap/fap_decode.h"
#include "fap/fap_encode.h"
#include "fap_test_util.h"

namespace fapmuscle {
namespace {

// Three frames at 10 fps: FAP 3 goes 0, 100, 50; viseme 1 -> 2 -> 3 with blend 0, 63, 0.
FapTrack ramp() {
  FapTrack t;
  t.fps = 10;
  t.resize(3);
  const double jaw[] = {0, 100, 50};
  for (int f = 0; f < 3; ++f) {
    t.mask[f * kNumFaps + 0] = 1;
    t.mask[f * kNumFaps + 2] = 1;
    t.values[f * kNumFaps + 2] = jaw[f];
    t.viseme[f * kVisemeFields + 0] = f + 1;
    t.viseme[f * kVisemeFields + 1] = f + 1;
    t.viseme[f * kVisemeFields + 2] = f == 1 ? 63 : 0;
  }
  return t;
}

TEST(FapResample, DoublingTheRateInterpolates) {
  FapTrack r = resample(ramp(), 20);
  ASSERT_EQ(r.frames, 5);  // 0.2 s at 20 fps
  EXPECT_DOUBLE_EQ(r.fps, 20);
  const double jaw[] = {0, 50, 100, 75, 50};
  for (int k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(r.value(k, 3), jaw[k]) << k;
  EXPECT_DOUBLE_EQ(r.viseme[1 * kVisemeFields + 2], 31.5);  // blend linear
  EXPECT_EQ(r.viseme[1 * kVisemeFields + 0], 2);            // select: nearest (0.5 rounds up)
  EXPECT_EQ(r.viseme[3 * kVisemeFields + 0], 3);
  EXPECT_EQ(r.frame_numbers, (std::vector<std::int64_t>{0, 1, 2, 3, 4}));
}

TEST(FapResample, SameRateIsIdentityOnValues) {
  FapTrack t = ramp();
  FapTrack r = resample(t, 10);
  EXPECT_EQ(r.values, t.values);
  EXPECT_EQ(r.mask, t.mask);
  EXPECT_EQ(r.viseme, t.viseme);
}

TEST(FapResample, HalvingTheRateSamples) {
  FapTrack r = resample(ramp(), 5);
  ASSERT_EQ(r.frames, 2);
  EXPECT_DOUBLE_EQ(r.value(1, 3), 50);
}

TEST(FapResample, OneFrameAndEmptyTracks) {
  FapTrack one = ramp();
  one.resize(1);
  EXPECT_EQ(resample(one, 60).frames, 1);
  FapTrack none;
  EXPECT_EQ(resample(none, 60).frames, 0);
  EXPECT_THROW(resample(one, 0), std::invalid_argument);
  EXPECT_THROW(resample(one, -1), std::invalid_argument);
}

TEST(FapResample, ResampledTrackSurvivesWriteAndRead) {
  // FAP 19 is sent once and then held; FAP 4 only on the inner lip (filled to 51).
  std::string text = "2.1 x 25 3\n" + test::mask_line({4, 19}) + "\n0 10 -30\n" +
                     test::mask_line({4}) + "\n1 40\n" + test::mask_line({}) + "\n2\n";
  FapTrack t = decode_fap_text(text);
  for (double fps : {7.0, 30.0, 60.0, 100.0}) {
    FapTrack r = resample(t, fps);
    FapTrack back = decode_fap_text(encode_fap(r));
    EXPECT_EQ(back.values, r.values) << fps;
    EXPECT_EQ(back.viseme, r.viseme) << fps;
  }
}

TEST(FapResample, SharedFilesKeepTheirDuration) {
  auto files = test::shared_fap_files();
  if (files.empty()) GTEST_SKIP() << "../shared/data/fap is absent";
  for (const auto& p : files) {
    FapTrack t = decode_fap_file(p.string());
    if (t.frames < 2) continue;
    FapTrack r = resample(t, 60);
    EXPECT_EQ(r.frames, static_cast<int>((t.frames - 1) / t.fps * 60 + 1e-9) + 1) << p;
    FapTrack back = decode_fap_text(encode_fap(r));
    EXPECT_EQ(back.values, r.values) << p;
  }
}

}  // namespace
}  // namespace fapmuscle
