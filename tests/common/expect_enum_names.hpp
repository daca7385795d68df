#pragma once
// A test of an enum's name table (gazed/common/enum_names.hpp) against the test's own naming
// of every enumerator. `expected` is a function (a lambda) with a switch over the enum that
// has no default and returns nullptr after it: -Wswitch (an error in this build) then fails the
// test's compilation when an enumerator is added and the test does not name it, and the checks
// below fail when the table does not. Checked, for an enum whose enumerators are 0, 1, 2, ...:
//  - the table lists the values 0 .. N-1 in order (dense), and the value N is no enumerator;
//  - every value's name is the expected one, byte for byte (logs, JSON, captures and docs
//    rely on them), and reads back to the value (no two values share a name);
//  - a name with a trailing space, an extra letter or the case changed, and "", read as nothing.

#include "gazed/common/enum_names.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cstddef>
#include <string>
#include <string_view>

namespace gazed::common::testing {

template <common::NamedEnum Enum, class Expected>
void expect_enum_names(Expected expected) {
  const std::size_t n = enum_count<Enum>();
  EXPECT_TRUE(common::enum_names_dense<Enum>()) << "the table does not list 0 .. N-1 in order";
  for (std::size_t i = 0; i < n; ++i) {
    const auto value = static_cast<Enum>(i);
    const char* want = expected(value);
    ASSERT_NE(want, nullptr) << "the table names the value " << i << ", which is no enumerator";
    const std::string_view got = common::enum_name(value);
    if (got != want) {
      ADD_FAILURE() << "value " << i << " is named \"" << got << "\", expected \"" << want << "\"";
      continue;
    }
    EXPECT_STREQ(common::enum_c_str(value), want) << "value " << i;
    EXPECT_EQ(common::enum_from_name<Enum>(want), value) << want;
    const std::string name(want);
    EXPECT_FALSE(common::enum_from_name<Enum>(name + " ")) << want;
    EXPECT_FALSE(common::enum_from_name<Enum>(name + "x")) << want;
    std::string upper = name;
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (upper != name) {
      EXPECT_FALSE(common::enum_from_name<Enum>(upper)) << want;
    }
  }
  EXPECT_EQ(expected(static_cast<Enum>(n)), nullptr)
      << "the enumerator " << n << " (" << expected(static_cast<Enum>(n))
      << ") is missing from the table";
  EXPECT_FALSE(common::enum_from_name<Enum>(""));
}

}  // namespace gazed::common::testing
