#include "gazed/drivers/wire_text.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

namespace gazed::drivers {

std::optional<Decimal> parse_decimal(std::string_view text) {
  std::size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) {
    negative = text[i] == '-';
    ++i;
  }
  const std::size_t body = i;
  int digits = 0;
  Decimal d;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (c >= '0' && c <= '9') {
      ++digits;
      if (d.has_point) ++d.fraction_digits;
    } else if (c == '.' && !d.has_point) {
      d.has_point = true;
    } else {
      return std::nullopt;
    }
  }
  if (digits == 0) return std::nullopt;
  // from_chars takes no '+'; the sign is applied afterwards (so "-0" stays -0.0).
  double magnitude = 0;
  const char* first = text.data() + body;
  const char* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, magnitude, std::chars_format::fixed);
  if (ec != std::errc() || ptr != last || !std::isfinite(magnitude)) return std::nullopt;
  d.value = negative ? -magnitude : magnitude;
  return d;
}

char* format_fixed(char* first, char* last, double value, int decimals) {
  if (!std::isfinite(value) || decimals < 0 || decimals > 9) return nullptr;
  const auto [ptr, ec] = std::to_chars(first, last, value, std::chars_format::fixed, decimals);
  if (ec != std::errc()) return nullptr;
  if (*first == '-') {
    bool all_zero = true;
    for (const char* p = first + 1; p != ptr; ++p) {
      if (*p != '0' && *p != '.') all_zero = false;
    }
    if (all_zero) {  // "-0.0" -> "0.0"
      for (char* p = first; p + 1 != ptr; ++p) *p = *(p + 1);
      return ptr - 1;
    }
  }
  return ptr;
}

char* format_rounded_integer(char* first, char* last, double value) {
  if (!std::isfinite(value) || std::fabs(value) >= 9007199254740992.0) return nullptr;  // 2^53
  const long long rounded = std::llround(value);  // halves away from zero; -0.4 -> 0, never -0
  const auto [ptr, ec] = std::to_chars(first, last, rounded);
  return ec == std::errc() ? ptr : nullptr;
}

char* format_thousandths(char* first, char* last, std::int64_t thousandths) {
  // |INT64_MIN| has no positive counterpart; no wire value comes near it.
  if (thousandths == INT64_MIN) return nullptr;
  const bool negative = thousandths < 0;
  const std::uint64_t magnitude = static_cast<std::uint64_t>(negative ? -thousandths : thousandths);
  char* p = first;
  if (negative) {
    if (p == last) return nullptr;
    *p++ = '-';
  }
  const auto [ptr, ec] = std::to_chars(p, last, magnitude / 1000U);
  if (ec != std::errc()) return nullptr;
  p = ptr;
  if (last - p < 4) return nullptr;
  const auto frac = static_cast<unsigned>(magnitude % 1000U);
  *p++ = '.';
  *p++ = static_cast<char>('0' + frac / 100U);
  *p++ = static_cast<char>('0' + (frac / 10U) % 10U);
  *p++ = static_cast<char>('0' + frac % 10U);
  return p;
}

}  // namespace gazed::drivers
