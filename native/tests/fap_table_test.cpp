#include "fap/fap_table.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

using namespace fapmuscle;

TEST(FapTable, RowsAreNumberedInOrder) {
  for (int i = 0; i < kNumFaps; ++i) EXPECT_EQ(fap_table()[i].number, i + 1);
  EXPECT_THROW(fap_info(0), std::out_of_range);
  EXPECT_THROW(fap_info(69), std::out_of_range);
}

TEST(FapTable, MirrorsAndCounterpartsArePairs) {
  for (const FapInfo& f : fap_table()) {
    if (f.mirror) {
      EXPECT_EQ(fap_info(f.mirror).mirror, f.number) << f.name;
      EXPECT_EQ(fap_info(f.mirror).unit, f.unit) << f.name;
    }
    if (f.counterpart) EXPECT_EQ(fap_info(f.counterpart).counterpart, f.number) << f.name;
  }
}

TEST(FapTable, LowLevelFapsHaveAUnitAndAFeaturePoint) {
  std::set<std::string> names;
  for (const FapInfo& f : fap_table()) {
    EXPECT_TRUE(names.insert(f.name).second) << "duplicate name " << f.name;
    if (f.number <= 2) continue;
    EXPECT_NE(f.unit, Fapu::None) << f.name;
    EXPECT_STRNE(f.fdp, "") << f.name;
    EXPECT_LE(f.range_min, 0);
    EXPECT_GT(f.range_max, 0);
    EXPECT_EQ(f.bidirectional, f.range_min < 0) << f.name;
  }
}

TEST(FapTable, LeftSideMovesTowardPlusX) {
  EXPECT_EQ(fap_info(6).axis, 0);
  EXPECT_EQ(fap_info(6).sign, +1);   // stretch_l_cornerlip: outward on the left
  EXPECT_EQ(fap_info(7).sign, -1);   // stretch_r_cornerlip: outward on the right
  EXPECT_EQ(fap_info(3).axis, 2);
  EXPECT_EQ(fap_info(3).sign, -1);   // open_jaw moves the chin down
  EXPECT_EQ(fap_info(14).axis, 1);
  EXPECT_EQ(fap_info(14).sign, -1);  // thrust_jaw: forward is -Y
}
