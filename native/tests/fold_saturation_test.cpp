#include "rig/fold_saturation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "fap/fap_names.h"

namespace fapmuscle {
namespace {

// A rig whose open_jaw folds the skin past 60% of its range, and nothing else folds.
struct Fake {
  int trials = 0;
  FoldTrial trial() {
    return [this](const double* f) {
      ++trials;
      return fap_value(f, kOpenJaw) <= 0.6 * fap_info(kOpenJaw).range_max;
    };
  }
};

FoldSaturation saturation_data() {
  std::array<char, kNumFaps> moves{};
  moves[kOpenJaw - 1] = 1;
  FoldSaturation data;
  fold_saturation_precomputation(moves, RigSettings{}, data);
  return data;
}

TEST(FoldSaturation, TheLimitIsFoundOnceByBisection) {
  FoldSaturation data = saturation_data();
  Fake fake;
  const double limit = fold_limit_fraction(data, kOpenJaw, 0, fake.trial());
  EXPECT_LE(limit, 0.6);
  EXPECT_GT(limit, 0.6 - 1.0 / 256);
  EXPECT_EQ(fake.trials, 1 + RigSettings{}.fold_saturation_steps);
  EXPECT_EQ(fold_limit_fraction(data, kOpenJaw, 0, fake.trial()), limit);
  EXPECT_EQ(fake.trials, 1 + RigSettings{}.fold_saturation_steps);  // kept
  fold_saturation_forget(data);
  fold_limit_fraction(data, kOpenJaw, 0, fake.trial());
  EXPECT_EQ(fake.trials, 2 * (1 + RigSettings{}.fold_saturation_steps));
}

TEST(FoldSaturation, OnlyFapsPastLocalityThatMoveSkinAreClamped) {
  FoldSaturation data = saturation_data();
  Fake fake;
  const double end = fap_info(kOpenJaw).range_max;
  double f[kNumFaps] = {};
  std::array<char, kNumFaps> saturated{};
  fap_value(f, kOpenJaw) = 0.4 * end;  // under fold_locality: as it is
  EXPECT_FALSE(beyond_locality(data, f));
  EXPECT_EQ(fold_saturation_solve(data, fake.trial(), f, saturated), 1.0);
  EXPECT_EQ(fake.trials, 0);
  fap_value(f, kOpenJaw) = end;
  fap_value(f, kHeadYaw) = fap_info(kHeadYaw).range_max;  // moves no skin: never clamped
  EXPECT_TRUE(beyond_locality(data, f));
  const double kept = fold_saturation_solve(data, fake.trial(), f, saturated);
  EXPECT_NEAR(fap_value(f, kOpenJaw), 0.6 * end, end / 256);
  EXPECT_NEAR(kept, 0.6, 1.0 / 256);
  EXPECT_EQ(fap_value(f, kHeadYaw), fap_info(kHeadYaw).range_max);
  EXPECT_TRUE(saturated[kOpenJaw - 1]);
  EXPECT_FALSE(saturated[kHeadYaw - 1]);
}

}  // namespace
}  // namespace fapmuscle
