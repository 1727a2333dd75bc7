// The decoder on bytes that are no text and on values no face can mean.
#include <gtest/gtest.h>

#include <random>

#include "fap/fap_decode.h"
#include "fap/fap_text.h"
#include "fap_test_util.h"

namespace fapmuscle {
namespace {

using test::mask_line;

// A track of one frame transmitting FAP 4 (range -600..600) with `value`.
std::string one_value(const std::string& value) {
  return "2.1 t 25 1\n" + mask_line({4}) + "\n0 " + value + "\n";
}

std::string message_of(const std::string& text) {
  try {
    decode_fap_text(text, "t.fap");
  } catch (const FapFormatError& e) {
    return e.what();
  }
  return "";
}

bool valid_utf8(const std::string& s) {
  for (size_t i = 0; i < s.size();) {
    size_t n = detail::utf8_length(s, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

TEST(FapText, KeepsUtf8AndEscapesTheRest) {
  EXPECT_EQ(printable_text("joy \xC3\xA9t\xC3\xA9"), "joy \xC3\xA9t\xC3\xA9");
  EXPECT_EQ(printable_text("a\xFF"
                           "b"),
            "a\\xFFb");
  EXPECT_EQ(printable_text("\xC3"), "\\xC3");                    // cut short
  EXPECT_EQ(printable_text("\xC0\xAF"), "\\xC0\\xAF");           // overlong
  EXPECT_EQ(printable_text("\xED\xA0\x80"), "\\xED\\xA0\\x80");  // a surrogate
  EXPECT_EQ(printable_text("a\x01"), "a\\x01");
}

TEST(FapDecodeBadBytes, MessagesAndNamesAreAlwaysUtf8) {
  std::mt19937 rng(15);
  for (int round = 0; round < 200; ++round) {
    std::string text(300, '\0');
    for (char& c : text) c = static_cast<char>(rng());
    if (round % 2) text = "2.1 " + text.substr(0, 20) + " 25 1\n" + text;  // a header first
    std::string m = message_of(text);
    ASSERT_FALSE(m.empty()) << "round " << round;
    EXPECT_TRUE(valid_utf8(m)) << m;
    EXPECT_EQ(m.rfind("t.fap:", 0), 0u) << m;
  }
  FapTrack t = decode_fap_text("2.1 n\xFF\xFE 25 0\n");
  EXPECT_EQ(t.name, "n\\xFF\\xFE");
}

TEST(FapDecodeBadBytes, RejectsValuesFarPastTheRange) {
  EXPECT_EQ(decode_fap_text(one_value("2760")).value(0, 4), 2760);  // 4.6x: real tracks go there
  EXPECT_EQ(decode_fap_text(one_value("-60000")).value(0, 4), -60000);  // 100x the range end
  std::string m = message_of(one_value("1e300"));
  EXPECT_NE(m.find("t.fap:3: value 1 (FAP 4 lower_t_midlip) is 1e+300"), std::string::npos) << m;
  EXPECT_NE(message_of(one_value("-60001")).find("t.fap:3:"), std::string::npos);
  EXPECT_NE(message_of(one_value("1e400")).find("not a finite number"), std::string::npos);
  EXPECT_NE(message_of(one_value("nan")).find("not a finite number"), std::string::npos);
}

}  // namespace
}  // namespace fapmuscle
