// Visemes and expressions as compositions of low-level FAPs (high_level.h).
#include <gtest/gtest.h>

#include <stdexcept>

#include "rig/high_level.h"

namespace fapmuscle {
namespace {

TEST(HighLevel, EveryVisemeButNoneMovesTheJawOrLips) {
  EXPECT_TRUE(viseme_composition(0).empty());
  for (int v = 1; v < kNumVisemes; ++v) {
    const auto& c = viseme_composition(v);
    ASSERT_FALSE(c.empty()) << viseme_name(v);
    for (auto [fap, value] : c) {
      EXPECT_GE(fap, 3);
      EXPECT_LE(fap, kNumFaps);
      EXPECT_NE(value, 0.0);
    }
  }
}

TEST(HighLevel, CompositionsAreSymmetric) {
  for (int e = 1; e < kNumExpressions; ++e) {
    double faps[kNumFaps] = {};
    const double expr[4] = {double(e), 63, 0, 0};
    add_high_level(nullptr, expr, faps);
    for (int i = 0; i < kNumFaps; ++i) {
      const int mirror = fap_info(i + 1).mirror;
      if (mirror)
        EXPECT_DOUBLE_EQ(faps[i], faps[mirror - 1]) << expression_name(e) << " FAP " << i + 1;
    }
  }
}

TEST(HighLevel, VisemeBlendWeighsTheTwoSelections) {
  double a[kNumFaps] = {}, b[kNumFaps] = {}, mix[kNumFaps] = {};
  const double only10[3] = {10, 10, 63};
  const double only13[3] = {13, 13, 63};
  add_high_level(only10, nullptr, a);
  add_high_level(only13, nullptr, b);
  const double blend[3] = {10, 13, 21};  // 1/3 of viseme 10, 2/3 of viseme 13
  add_high_level(blend, nullptr, mix);
  for (int i = 0; i < kNumFaps; ++i) EXPECT_NEAR(mix[i], a[i] / 3 + 2 * b[i] / 3, 1e-9);
}

TEST(HighLevel, ExpressionIntensitiesScaleAndAdd) {
  double full[kNumFaps] = {}, two[kNumFaps] = {};
  const double joy[4] = {1, 63, 0, 0};
  add_high_level(nullptr, joy, full);
  const double joy_half_twice[4] = {1, 31.5, 1, 31.5};
  add_high_level(nullptr, joy_half_twice, two);
  for (int i = 0; i < kNumFaps; ++i) EXPECT_NEAR(two[i], full[i], 1e-9);
  EXPECT_GT(full[11], 0);  // raise_l_cornerlip: joy lifts the corners
  double faps[kNumFaps] = {};
  faps[11] = 100;  // low-level values in the same frame add
  add_high_level(nullptr, joy, faps);
  EXPECT_NEAR(faps[11], full[11] + 100, 1e-9);
}

TEST(HighLevel, BadFieldsThrowNamingTheField) {
  double faps[kNumFaps] = {};
  const double bad_select[3] = {15, 0, 63};
  EXPECT_THROW(add_high_level(bad_select, nullptr, faps), std::invalid_argument);
  const double bad_blend[3] = {1, 0, 64};
  try {
    add_high_level(bad_blend, nullptr, faps);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("viseme_blend"), std::string::npos);
  }
  const double bad_intensity[4] = {1, -1, 0, 0};
  EXPECT_THROW(add_high_level(nullptr, bad_intensity, faps), std::invalid_argument);
}

}  // namespace
}  // namespace fapmuscle
