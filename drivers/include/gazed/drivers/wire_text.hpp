#pragma once
// Building blocks shared by the codecs of shared/PROTOCOLS.md: a fixed-capacity text buffer
// (encoders never allocate), counters indexed by an enum, the strict decimal parser and the
// fixed-point formatter, and the splitting of a line into fields. Pure: no I/O, no locale.

#include "gazed/common/enum_names.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace gazed::drivers {

/// A string of at most Capacity bytes held in place: what every encoder returns.
template <std::size_t Capacity>
class FixedText {
 public:
  static constexpr std::size_t capacity() { return Capacity; }

  /// Appends s, or nothing at all (and returns false) when it would not fit.
  bool append(std::string_view s) {
    if (s.size() > Capacity - size_) return false;
    for (char c : s) data_[size_++] = c;
    return true;
  }
  bool push_back(char c) { return append(std::string_view(&c, 1)); }

  std::string_view view() const { return {data_.data(), size_}; }
  std::size_t size() const { return size_; }
  bool operator==(std::string_view other) const { return view() == other; }

 private:
  std::array<char, Capacity> data_{};
  std::size_t size_ = 0;
};

/// The name of a drivers/ enum with a table (common::enum_name): name(ValLineReject::too_long)
/// is "too_long", the word of the status output, the docs and the captures.
template <common::NamedEnum Enum>
constexpr std::string_view name(Enum value) {
  return common::enum_name(value);
}

/// One counter per value of an enum whose values are 0 .. N-1, N from the enum's table by
/// default. The names for status output are the table's (names[i] labels counts()[i]).
template <class Enum, std::size_t N = common::enum_count<Enum>()>
class Counters {
 public:
  static constexpr std::size_t size() { return N; }
  void add(Enum e, std::uint64_t n = 1) { counts_[index(e)] += n; }
  std::uint64_t operator[](Enum e) const { return counts_[index(e)]; }
  const std::array<std::uint64_t, N>& counts() const { return counts_; }
  std::uint64_t total() const {
    std::uint64_t sum = 0;
    for (auto c : counts_) sum += c;
    return sum;
  }

 private:
  static constexpr std::size_t index(Enum e) { return static_cast<std::size_t>(e); }
  std::array<std::uint64_t, N> counts_{};
};

/// A decimal number as written on a wire.
struct Decimal {
  double value = 0;
  int fraction_digits = 0;  ///< digits after the point (0 without a point)
  bool has_point = false;
};

/// Strict, locale-free decimal parser (PROTOCOLS.md "robotalk": "a finite decimal number").
///
/// Accepts exactly: an optional sign ('+' or '-'), then digits with at most one '.', with at
/// least one digit in all ("1300", "-6.4", "+0.0001", "5.", ".5"). Refuses everything else:
/// empty text, a lone sign or point, exponents ("1e3"), "inf", "nan", hex, spaces, commas,
/// and any value that is not finite once converted (an overlong digit string).
/// Conversion is std::from_chars (correctly rounded, never the C locale).
std::optional<Decimal> parse_decimal(std::string_view text);

/// Writes `value` with exactly `decimals` fraction digits (0 .. 9) into out: std::to_chars in
/// fixed notation, i.e. the decimal nearest to the double's exact binary value, ties to even.
/// A result that reads as negative zero ("-0.0") is written without its sign. Returns false
/// (and appends nothing) for a non-finite value, decimals out of range or too little room.
template <std::size_t Capacity>
bool append_fixed(FixedText<Capacity>& out, double value, int decimals);

/// The core of append_fixed: writes into [first, last), returns the end or nullptr.
char* format_fixed(char* first, char* last, double value, int decimals);

/// Writes `value` rounded to the nearest integer, halves away from zero (std::llround: 2.5 ->
/// "3", -2.5 -> "-3"), with no negative zero (-0.4 -> "0"): VAL's probocom field, as
/// drivers/val/probocom.pg's pbfield computes it (INT(value+0.5), or -INT(-value+0.5) below 0).
/// nullptr for a non-finite value, |value| >= 2^53, or too little room.
char* format_rounded_integer(char* first, char* last, double value);

/// Writes an integer in thousandths as a decimal with exactly three fraction digits:
/// -5730 -> "-5.730", 0 -> "0.000" (PROTOCOLS.md "Motor controller").
char* format_thousandths(char* first, char* last, std::int64_t thousandths);

template <std::size_t Capacity>
bool append_fixed(FixedText<Capacity>& out, double value, int decimals) {
  std::array<char, 48> buf{};
  char* end = format_fixed(buf.data(), buf.data() + buf.size(), value, decimals);
  if (end == nullptr) return false;
  return out.append(std::string_view(buf.data(), static_cast<std::size_t>(end - buf.data())));
}

template <std::size_t Capacity>
bool append_thousandths(FixedText<Capacity>& out, std::int64_t thousandths) {
  std::array<char, 32> buf{};
  char* end = format_thousandths(buf.data(), buf.data() + buf.size(), thousandths);
  if (end == nullptr) return false;
  return out.append(std::string_view(buf.data(), static_cast<std::size_t>(end - buf.data())));
}

/// Field separators of every line protocol here: one or more spaces or tabs.
constexpr bool is_blank(char c) { return c == ' ' || c == '\t'; }

/// The fields of a line, split at runs of spaces and tabs (leading and trailing blanks
/// ignored). At most Max fields are kept; `count` is the true number of fields.
template <std::size_t Max>
struct Fields {
  std::array<std::string_view, Max> field{};
  std::size_t count = 0;
};

template <std::size_t Max>
Fields<Max> split_fields(std::string_view line) {
  Fields<Max> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    if (i == line.size()) break;
    std::size_t start = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    if (out.count < Max) out.field[out.count] = line.substr(start, i - start);
    ++out.count;
  }
  return out;
}

}  // namespace gazed::drivers
