#pragma once
// The one rule for bad command lines, shared by gazed, gazectl, gazesim (and gazesim serve),
// gazereplay, gazekin and gazeplot (docs/command-lines.md):
//
//   - a usage error exits 2 with ONE line on stderr, "PROGRAM: WHAT (see PROGRAM --help)", that
//     names the option or word and says what is accepted (never an internal limit such as the
//     largest double);
//   - --help exits 0;
//   - numbers are checked where they are parsed: finite, within their range, whole where they
//     count something (a seed of -1 is refused, not wrapped to 2^64 - 1);
//   - a path that must be a file is checked to be an existing regular file.
//
// The validators below are CLI11 validators (option->check(...)): they see the text as typed,
// before CLI11 converts it, and their message becomes "OPTION: must be ..., not 'TEXT'".

#include <CLI/CLI.hpp>

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace gazed::cli {

inline constexpr int kExitUsage = 2;

/// A finite number with min <= x <= max (min < x when `min_exclusive`, x < max when
/// `max_exclusive`). An infinite bound is no bound and is not written in the message.
CLI::Validator number(double min = -std::numeric_limits<double>::infinity(),
                      double max = std::numeric_limits<double>::infinity(),
                      bool min_exclusive = false, bool max_exclusive = false);
/// A finite number > 0 (and <= max).
CLI::Validator positive(double max = std::numeric_limits<double>::infinity());
/// A finite number >= 0 (and <= max).
CLI::Validator non_negative(double max = std::numeric_limits<double>::infinity());
/// A finite number in [0, 1].
CLI::Validator probability();

/// A whole number (decimal digits, an optional sign) in [min, max]. A bound marked as the
/// type's limit is checked but not written in the message ("a whole number >= 0", not "a
/// whole number in [0, 2147483647]"); a number beyond it is "out of range".
CLI::Validator whole(std::int64_t min, std::int64_t max, bool min_is_limit, bool max_is_limit);
/// A whole number >= 0 that fits in 64 bits (a seed).
CLI::Validator whole_unsigned();

/// A whole number that fits in `Int`, within [min, max] when they are given.
template <class Int>
CLI::Validator whole(Int min = std::numeric_limits<Int>::min(),
                     Int max = std::numeric_limits<Int>::max()) {
  static_assert(std::is_integral_v<Int>);
  if constexpr (std::is_unsigned_v<Int> && sizeof(Int) >= sizeof(std::int64_t)) {
    return whole_unsigned();
  } else {
    return whole(static_cast<std::int64_t>(min), static_cast<std::int64_t>(max),
                 min == std::numeric_limits<Int>::min(), max == std::numeric_limits<Int>::max());
  }
}

/// One of `names` ("must be one of: a, b, c, not 'x'").
CLI::Validator one_of(std::vector<std::string> names);

/// An existing regular file (not a folder, not missing).
CLI::Validator regular_file();

/// The one line a parse error gets, without the program's name: CLI11's message made one line,
/// an unknown subcommand named with the subcommands there are.
std::string usage_message(const CLI::App& app, const CLI::ParseError& e);

/// Prints "PROGRAM: MESSAGE (see PROGRAM --help)" on stderr, returns kExitUsage.
int usage_error(std::string_view program, std::string_view message);

/// app.parse(argc, argv) under the rule: -1 when the command line is good (go on), 0 after
/// --help (printed on stdout), kExitUsage after a usage error (one line on stderr). PROGRAM is
/// argv[0]'s last path component.
int parse(CLI::App& app, int argc, const char* const* argv);

/// The program's name as messages give it: argv[0]'s last path component.
std::string program_name(const char* argv0);

}  // namespace gazed::cli
