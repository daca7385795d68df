// The enum name tables of gazed/common/enum_names.hpp, on enums of this test.
#include "gazed/common/enum_names.hpp"
#include "expect_enum_names.hpp"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace gazed::example {

enum class Colour : std::uint8_t { red, green, blue };
constexpr auto enum_names(Colour) {
  return common::make_enum_names<Colour>({"red", "green", "light blue"});
}

// Not dense: values that are not 0, 1, 2 (and one negative), written out of order as pairs.
enum class Level : int { low = -1, high = 10, mid = 5 };
constexpr auto enum_names(Level) {
  return common::make_enum_names<Level>(
      {{Level::low, "low"}, {Level::high, "high"}, {Level::mid, "mid"}});
}

// A member enum: its hook sits in the enclosing namespace, found all the same.
struct Event {
  enum class Kind : std::uint8_t { opened, closed };
};
constexpr auto enum_names(Event::Kind) {
  return common::make_enum_names<Event::Kind>({"opened", "closed"});
}

// Tables the helper must refuse, of two enums with the same enumerators: one enumerator
// missing, one misspelt.
enum class Partial : std::uint8_t { one, two, three };
constexpr auto enum_names(Partial) { return common::make_enum_names<Partial>({"one", "two"}); }
enum class Misspelt : std::uint8_t { one, two, three };
constexpr auto enum_names(Misspelt) {
  return common::make_enum_names<Misspelt>({"one", "Two", "three"});
}

}  // namespace gazed::example

namespace {

using namespace gazed::common;  // the facility under test
using gazed::example::Colour;
using gazed::example::Event;
using gazed::example::Level;

// Usable in constant expressions: the point of a constexpr table.
static_assert(enum_count<Colour>() == 3);
static_assert(enum_name(Colour::green) == "green");
static_assert(enum_from_name<Colour>("light blue") == Colour::blue);
static_assert(!enum_from_name<Colour>("blue").has_value());
static_assert(enum_names_dense<Colour>());
static_assert(!enum_names_dense<Level>());
static_assert(NamedEnum<Colour>);
enum class Unnamed { a, b };
static_assert(!NamedEnum<Unnamed>);

TEST(EnumNames, NamesAndReadsBackEveryValue) {
  EXPECT_EQ(enum_name(Colour::red), "red");
  EXPECT_EQ(enum_name(Colour::blue), "light blue");  // a name need not be the identifier
  EXPECT_EQ(enum_from_name<Colour>("green"), Colour::green);
  EXPECT_EQ(enum_from_name<Colour>("Green"), std::nullopt);  // exact: case matters
  EXPECT_EQ(enum_from_name<Colour>("light  blue"), std::nullopt);
  EXPECT_EQ(enum_name(Event::Kind::closed), "closed");
  EXPECT_EQ(enum_from_name<Event::Kind>("opened"), Event::Kind::opened);
}

TEST(EnumNames, ValuesOutsideTheTableGetTheFallback) {
  EXPECT_EQ(enum_name(static_cast<Colour>(3)), "(invalid)");
  EXPECT_EQ(enum_name(static_cast<Colour>(255)), "(invalid)");
  EXPECT_STREQ(enum_c_str(static_cast<Colour>(7), "(invalid colour)"), "(invalid colour)");
  EXPECT_EQ(enum_name(static_cast<Level>(0)), "(invalid)");
  EXPECT_EQ(enum_name(static_cast<Level>(-2)), "(invalid)");
}

TEST(EnumNames, ATableThatIsNotDenseIsSearched) {
  EXPECT_EQ(enum_name(Level::low), "low");  // a negative value
  EXPECT_EQ(enum_name(Level::mid), "mid");
  EXPECT_EQ(enum_name(Level::high), "high");
  EXPECT_EQ(enum_from_name<Level>("mid"), Level::mid);
}

TEST(EnumNames, CStringsArePrintable) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "[%s]", enum_c_str(Colour::blue));
  EXPECT_STREQ(buf, "[light blue]");
}

TEST(EnumNames, ListAndIndex) {
  EXPECT_EQ(enum_name_list<Colour>(), "red, green, light blue");
  EXPECT_EQ(enum_name_list<Level>(" | "), "low | high | mid");  // table order
  EXPECT_EQ(enum_name_error<Colour>("green"), "");
  EXPECT_EQ(enum_name_error<Colour>("blue"), "must be one of: red, green, light blue");
  EXPECT_EQ(enum_table<Colour>()[1], "green");
  std::string joined;
  for (const auto& e : enum_table<Level>())
    joined += std::to_string(static_cast<int>(e.value)) + e.name;
  EXPECT_EQ(joined, "-1low10high5mid");
}

// The test helper itself, on an enum whose table is complete.
TEST(EnumNames, ExpectEnumNamesAcceptsACompleteTable) {
  gazed::common::testing::expect_enum_names<Colour>([](Colour c) -> const char* {
    switch (c) {
      case Colour::red: return "red";
      case Colour::green: return "green";
      case Colour::blue: return "light blue";
    }
    return nullptr;
  });
}

// The test's naming of Partial's and Misspelt's enumerators.
template <class OneTwoThree>
const char* one_two_three(OneTwoThree e) {
  switch (e) {
    case OneTwoThree::one: return "one";
    case OneTwoThree::two: return "two";
    case OneTwoThree::three: return "three";
  }
  return nullptr;
}

void expect_partial() {
  using gazed::example::Partial;
  gazed::common::testing::expect_enum_names<Partial>(one_two_three<Partial>);
}

void expect_misspelt() {
  using gazed::example::Misspelt;
  gazed::common::testing::expect_enum_names<Misspelt>(one_two_three<Misspelt>);
}

TEST(EnumNames, ExpectEnumNamesCatchesAMissingOrMisspeltName) {
  EXPECT_NONFATAL_FAILURE(expect_partial(), "enumerator 2 (three) is missing from the table");
  EXPECT_NONFATAL_FAILURE(expect_misspelt(), "value 1 is named \"Two\", expected \"two\"");
}

}  // namespace
