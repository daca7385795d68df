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
inline constexpr auto kColourNames = common::make_enum_names<Colour>(
    {{Colour::red, "red"}, {Colour::green, "green"}, {Colour::blue, "light blue"}});
constexpr const auto& enum_names(Colour) { return kColourNames; }

// Not dense: values that are not 0, 1, 2 (and one negative), written out of order.
enum class Level : int { low = -1, high = 10, mid = 5 };
inline constexpr auto kLevelNames = common::make_enum_names<Level>(
    {{Level::low, "low"}, {Level::high, "high"}, {Level::mid, "mid"}});
constexpr const auto& enum_names(Level) { return kLevelNames; }

// A member enum: its table sits in the enclosing namespace, found all the same.
struct Event {
  enum class Kind : std::uint8_t { opened, closed };
};
inline constexpr auto kEventKindNames = common::make_enum_names<Event::Kind>(
    {{Event::Kind::opened, "opened"}, {Event::Kind::closed, "closed"}});
constexpr const auto& enum_names(Event::Kind) { return kEventKindNames; }

// Tables the helper must refuse: one enumerator missing, one misspelt.
enum class Partial : std::uint8_t { one, two, three };
inline constexpr auto kPartialNames =
    common::make_enum_names<Partial>({{Partial::one, "one"}, {Partial::two, "two"}});
constexpr const auto& enum_names(Partial) { return kPartialNames; }
enum class Misspelt : std::uint8_t { one, two };
inline constexpr auto kMisspeltNames =
    common::make_enum_names<Misspelt>({{Misspelt::one, "one"}, {Misspelt::two, "Two"}});
constexpr const auto& enum_names(Misspelt) { return kMisspeltNames; }

}  // namespace gazed::example

namespace {

using gazed::common::enum_c_str;
using gazed::common::enum_count;
using gazed::common::enum_from_name;
using gazed::common::enum_name;
using gazed::common::enum_name_list;
using gazed::common::enum_names_dense;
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
static_assert(gazed::common::NamedEnum<Colour>);
enum class Unnamed { a, b };
static_assert(!gazed::common::NamedEnum<Unnamed>);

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
  EXPECT_EQ(gazed::common::enum_name_error<Colour>("green"), "");
  EXPECT_EQ(gazed::common::enum_name_error<Colour>("blue"),
            "must be one of: red, green, light blue");
  EXPECT_EQ(gazed::example::kColourNames[1], "green");
  std::string joined;
  for (const auto& e : gazed::example::kLevelNames)
    joined += std::to_string(static_cast<int>(e.value)) + e.name;
  EXPECT_EQ(joined, "-1low10high5mid");
}

// The test helper itself, on an enum whose table is complete.
TEST(EnumNames, ExpectEnumNamesAcceptsACompleteTable) {
  gazed::testing::expect_enum_names<Colour>([](Colour c) -> const char* {
    switch (c) {
      case Colour::red: return "red";
      case Colour::green: return "green";
      case Colour::blue: return "light blue";
    }
    return nullptr;
  });
}

void expect_partial() {
  using gazed::example::Partial;
  gazed::testing::expect_enum_names<Partial>([](Partial p) -> const char* {
    switch (p) {
      case Partial::one: return "one";
      case Partial::two: return "two";
      case Partial::three: return "three";
    }
    return nullptr;
  });
}

void expect_misspelt() {
  using gazed::example::Misspelt;
  gazed::testing::expect_enum_names<Misspelt>([](Misspelt m) -> const char* {
    switch (m) {
      case Misspelt::one: return "one";
      case Misspelt::two: return "two";
    }
    return nullptr;
  });
}

TEST(EnumNames, ExpectEnumNamesCatchesAMissingOrMisspeltName) {
  EXPECT_NONFATAL_FAILURE(expect_partial(), "enumerator 2 (three) is missing from the table");
  EXPECT_NONFATAL_FAILURE(expect_misspelt(), "value 1 is named \"Two\", expected \"two\"");
}

}  // namespace
