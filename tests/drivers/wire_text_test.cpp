// The strict decimal parser, the fixed-point formatters and the line framer under every codec.
#include "gazed/drivers/line_framer.hpp"
#include "gazed/drivers/wire_text.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace gazed::drivers {
namespace {

TEST(ParseDecimal, AcceptsWhatVALAndModifiedRobotalkWrite) {
  struct Case {
    const char* text;
    double value;  // the decimal read by hand
    int fraction_digits;
  };
  const Case cases[] = {
      {"1300.0", 1300.0, 1}, {"-98.0", -98.0, 1}, {"-6.4", -6.4, 1},   {"+0.0001", 0.0001, 4},
      {"780", 780.0, 0},     {"5.", 5.0, 0},      {".5", 0.5, 1},      {"-.25", -0.25, 2},
      {"007.50", 7.5, 2},    {"-0", 0.0, 0},      {"3000.0000", 3000.0, 4},
  };
  for (const auto& c : cases) {
    const auto d = parse_decimal(c.text);
    ASSERT_TRUE(d.has_value()) << c.text;
    EXPECT_EQ(d->value, c.value) << c.text;
    EXPECT_EQ(d->fraction_digits, c.fraction_digits) << c.text;
  }
  EXPECT_TRUE(std::signbit(parse_decimal("-0.0")->value));
}

TEST(ParseDecimal, RefusesAnythingThatIsNotAPlainFiniteDecimal) {
  for (const char* text : {"", "+", "-", ".", "+.", "1e3", "1E3", "inf", "-inf", "nan", "NaN", "0x10", "1,5",
                           "1.2.3", " 1", "1 ", "--1", "+-1", "1-", "1.0f", "١"}) {
    EXPECT_FALSE(parse_decimal(text).has_value()) << '"' << text << '"';
  }
  // A digit string too long for a double is not finite: refused rather than read as inf.
  EXPECT_FALSE(parse_decimal(std::string(400, '9')).has_value());
  EXPECT_TRUE(parse_decimal(std::string(300, '9')).has_value());
}

std::string fixed(double v, int decimals) {
  FixedText<64> out;
  EXPECT_TRUE(append_fixed(out, v, decimals));
  return std::string(out.view());
}

TEST(FormatFixed, OneDecimalLikeVALAndNoNegativeZero) {
  EXPECT_EQ(fixed(1300.0, 1), "1300.0");
  EXPECT_EQ(fixed(-6.4, 1), "-6.4");
  EXPECT_EQ(fixed(-6.44, 1), "-6.4");
  EXPECT_EQ(fixed(-6.46, 1), "-6.5");
  EXPECT_EQ(fixed(-0.04, 1), "0.0");
  EXPECT_EQ(fixed(-0.0, 1), "0.0");
  EXPECT_EQ(fixed(-0.0, 0), "0");
  EXPECT_EQ(fixed(2.5, 0), "2");  // ties to even, on the exact binary value
  EXPECT_EQ(fixed(0.125, 2), "0.12");
  EXPECT_EQ(fixed(-90.0, 4), "-90.0000");
  FixedText<64> out;
  EXPECT_FALSE(append_fixed(out, std::numeric_limits<double>::infinity(), 1));
  EXPECT_FALSE(append_fixed(out, std::nan(""), 1));
  EXPECT_FALSE(append_fixed(out, 1.0, 10));
  EXPECT_EQ(out.size(), 0U);
}

TEST(FormatRoundedInteger, ProbocomsNearestIntegerHalvesAwayFromZero) {
  // drivers/val/probocom.pg, pbfield: INT(value+0.5) for value >= 0, -INT(-value+0.5) below.
  // By hand: 2.5+0.5 = 3 -> 3; -(2.5+0.5) -> -3; 0.5 -> INT(1.0) = 1; -0.4 -> -INT(0.9) = 0.
  auto text = [](double v) {
    std::array<char, 32> buf{};
    char* end = format_rounded_integer(buf.data(), buf.data() + buf.size(), v);
    EXPECT_NE(end, nullptr) << v;
    return end == nullptr ? std::string() : std::string(buf.data(), end);
  };
  EXPECT_EQ(text(2.5), "3");  // not "2": the tie goes away from zero, unlike append_fixed(v, 0)
  EXPECT_EQ(text(-2.5), "-3");
  EXPECT_EQ(text(0.5), "1");
  EXPECT_EQ(text(-0.5), "-1");
  EXPECT_EQ(text(1.5), "2");
  EXPECT_EQ(text(2.49), "2");
  EXPECT_EQ(text(-0.4), "0");  // no negative zero
  EXPECT_EQ(text(-0.0), "0");
  EXPECT_EQ(text(1299.5), "1300");
  EXPECT_EQ(text(-97.5), "-98");
  EXPECT_EQ(text(-3000.0), "-3000");
  std::array<char, 32> buf{};
  char* b = buf.data();
  EXPECT_EQ(format_rounded_integer(b, b + buf.size(), std::nan("")), nullptr);
  EXPECT_EQ(format_rounded_integer(b, b + buf.size(), std::numeric_limits<double>::infinity()), nullptr);
  EXPECT_EQ(format_rounded_integer(b, b + buf.size(), 1e300), nullptr);
  EXPECT_EQ(format_rounded_integer(b, b + 2, -300.0), nullptr);  // "-300" needs 4 bytes
}

TEST(FormatThousandths, AlwaysThreeFractionDigits) {
  auto text = [](std::int64_t t) {
    FixedText<32> out;
    EXPECT_TRUE(append_thousandths(out, t));
    return std::string(out.view());
  };
  EXPECT_EQ(text(-5730), "-5.730");
  EXPECT_EQ(text(0), "0.000");
  EXPECT_EQ(text(1), "0.001");
  EXPECT_EQ(text(-1), "-0.001");
  EXPECT_EQ(text(90000), "90.000");
  EXPECT_EQ(text(-99999999), "-99999.999");
}

TEST(SplitFields, RunsOfSpacesAndTabs) {
  const auto f = split_fields<8>(" \tC  1300.0\t-98.0 \t");
  ASSERT_EQ(f.count, 3U);
  EXPECT_EQ(f.field[0], "C");
  EXPECT_EQ(f.field[1], "1300.0");
  EXPECT_EQ(f.field[2], "-98.0");
  EXPECT_EQ(split_fields<2>("a b c d").count, 4U);  // counted beyond what is kept
  EXPECT_EQ(split_fields<2>("").count, 0U);
}

TEST(FixedText, AppendIsAllOrNothing) {
  FixedText<4> t;
  EXPECT_TRUE(t.append("abc"));
  EXPECT_FALSE(t.append("de"));
  EXPECT_EQ(t.view(), "abc");
  EXPECT_TRUE(t.push_back('d'));
  EXPECT_FALSE(t.push_back('e'));
  EXPECT_EQ(t.view(), "abcd");
}

// ---------------------------------------------------------------------------------------------

std::vector<std::string> frame(LineFramer<8>& f, std::string_view bytes, int* too_long = nullptr) {
  std::vector<std::string> lines;
  for (char c : bytes) {
    const auto e = f.push(c);
    if (e == FrameEvent::line) lines.emplace_back(f.line());
    if (e == FrameEvent::too_long && too_long != nullptr) ++*too_long;
  }
  return lines;
}

TEST(LineFramer, LfModeStripsOneCrAndSkipsTheFirstPartialLine) {
  LineFramer<8> f(LineEnd::lf, true);
  const auto lines = frame(f, "tail\r\nab\r\ncd\n\r\nx\r\r\n");
  // "tail" is before the first LF; "x\r" keeps its inner CR (only the one before LF goes).
  EXPECT_EQ(lines, (std::vector<std::string>{"ab", "cd", "", "x\r"}));
  EXPECT_EQ(f.skipped_bytes(), 6U);
}

TEST(LineFramer, EightBytesFitNineDoNotAndTheRestOfTheLineIsDropped) {
  LineFramer<8> f(LineEnd::lf, false);
  int too_long = 0;
  // 8 bytes + CR LF fit; 9 bytes + LF do not; 12 bytes overflow before the LF and the rest
  // up to the LF is discarded, so "next" is the following line.
  const auto lines = frame(f, "12345678\r\n123456789\n123456789012\nnext\n", &too_long);
  EXPECT_EQ(lines, (std::vector<std::string>{"12345678", "next"}));
  EXPECT_EQ(too_long, 2);
}

TEST(LineFramer, CrModeEndsAtCrOrLf) {
  LineFramer<8> f(LineEnd::cr_or_lf, false);
  EXPECT_TRUE(f.at_line_start());
  const auto lines = frame(f, "VL 1\rS\r\nQ\n");
  EXPECT_EQ(lines, (std::vector<std::string>{"VL 1", "S", "", "Q"}));
  frame(f, "P");
  EXPECT_FALSE(f.at_line_start());
  f.restart();
  EXPECT_TRUE(f.at_line_start());
}

}  // namespace
}  // namespace gazed::drivers
