#pragma once
// The names of an enum's values, written once: a constexpr table of {value, "name"} pairs
// beside the enum, found by argument-dependent lookup, and templates that read it both ways
// (issue 9 item 5: one table helper instead of a switch per enum). Header-only, standard
// library only: every floor may use it (CMake target gazed::common).
//
// Adopting it for an enum, in the enum's namespace, right after it:
//
//   enum class Parity : std::uint8_t { none, even, odd };
//   inline constexpr auto kParityNames = common::make_enum_names<Parity>(
//       {{Parity::none, "none"}, {Parity::even, "even"}, {Parity::odd, "odd"}});
//   constexpr const auto& enum_names(Parity) { return kParityNames; }  // found by ADL
//
// and then, from anywhere:
//
//   common::enum_name(Parity::even)         "even" (std::string_view)
//   common::enum_c_str(Parity::even)        "even" (const char*, NUL-terminated, for printf)
//   common::enum_from_name<Parity>("odd")   Parity::odd; nullopt for a name not in the table
//   common::enum_name_list<Parity>()        "none, even, odd" (for error messages)
//   common::enum_name_error<Parity>("mark")  "must be one of: none, even, odd" ("" for a name)
//   common::enum_count<Parity>()            3
//   kParityNames[i]                         the i-th name (the value i's in a dense table)
//
// A value outside the table (an integer cast to the enum) gets the fallback given to
// enum_name / enum_c_str. An existing `to_string(Parity)` stays as a one-line wrapper, so its
// callers do not change. A table with an empty or repeated name, or a repeated value, does not
// compile (make_enum_names checks it while the constexpr table is built): every value in the
// table has one name and reads back from it. Whether the table lists every enumerator is the
// tests' job (tests/common/expect_enum_names.hpp, with a switch the compiler checks).

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

namespace gazed::common {

template <class Enum>
struct EnumName {
  Enum value;
  const char* name;  ///< a string literal: NUL-terminated and static, so safe for printf's %s
};

/// The table of an enum: N {value, name} pairs, in the order written.
template <class Enum, std::size_t N>
struct EnumNames {
  static_assert(std::is_enum_v<Enum>, "EnumNames names the values of an enum");
  std::array<EnumName<Enum>, N> entries{};

  static constexpr std::size_t size() { return N; }
  constexpr const EnumName<Enum>* begin() const { return entries.data(); }
  constexpr const EnumName<Enum>* end() const { return entries.data() + N; }
  /// The i-th name (i < N). In a dense table (enum_names_dense) the name of the value i, so
  /// counters kept in an array indexed by value can be labelled by index.
  constexpr std::string_view operator[](std::size_t i) const { return entries[i].name; }
};

namespace detail {

constexpr bool same_text(const char* a, const char* b) {
  return std::string_view(a) == std::string_view(b);
}

// Not constexpr on purpose: reached while a constexpr table is built, it stops the compilation
// with its name in the message. At run time (a table that is not constexpr) it does nothing.
inline void enum_table_has_an_empty_or_repeated_name_or_value() {}

}  // namespace detail

/// Builds a table from a braced list, counting it: make_enum_names<E>({{E::a, "a"}, ...}).
/// Checks that every name is non-empty and unique and every value unique.
template <class Enum, std::size_t N>
constexpr EnumNames<Enum, N> make_enum_names(const EnumName<Enum> (&list)[N]) {
  EnumNames<Enum, N> table;
  for (std::size_t i = 0; i < N; ++i) {
    bool ok = list[i].name != nullptr && list[i].name[0] != '\0';
    for (std::size_t j = 0; ok && j < i; ++j) {
      ok = list[j].value != list[i].value && !detail::same_text(list[j].name, list[i].name);
    }
    if (!ok) detail::enum_table_has_an_empty_or_repeated_name_or_value();
    table.entries[i] = list[i];
  }
  return table;
}

/// An enum with a table: `enum_names(Enum{})`, found by argument-dependent lookup in the
/// enum's namespace, returns it.
template <class Enum>
concept NamedEnum = std::is_enum_v<Enum> && requires {
  enum_names(Enum{});
};

/// The table of a named enum.
template <NamedEnum Enum>
constexpr const auto& enum_table() {
  return enum_names(Enum{});
}

template <NamedEnum Enum>
constexpr std::size_t enum_count() {
  return enum_table<Enum>().size();
}

/// True when the table lists the values 0, 1, ..., N-1 in that order.
template <NamedEnum Enum>
constexpr bool enum_names_dense() {
  std::size_t i = 0;
  for (const auto& entry : enum_table<Enum>()) {
    if (static_cast<std::underlying_type_t<Enum>>(entry.value) !=
        static_cast<std::underlying_type_t<Enum>>(i)) {
      return false;
    }
    ++i;
  }
  return true;
}

/// The name of `value`, or `fallback` for a value not in the table.
template <NamedEnum Enum>
constexpr const char* enum_c_str(Enum value, const char* fallback = "(invalid)") {
  const auto& table = enum_table<Enum>();
  if constexpr (enum_names_dense<Enum>()) {
    // A negative value becomes a large unsigned one: outside the table as well.
    const auto i = static_cast<std::make_unsigned_t<std::underlying_type_t<Enum>>>(value);
    if (i < table.size()) return table.entries[i].name;
  } else {
    for (const auto& entry : table) {
      if (entry.value == value) return entry.name;
    }
  }
  return fallback;
}

template <NamedEnum Enum>
constexpr std::string_view enum_name(Enum value, const char* fallback = "(invalid)") {
  return enum_c_str(value, fallback);
}

/// The value named `name` exactly (case and spaces matter), or nullopt.
template <NamedEnum Enum>
constexpr std::optional<Enum> enum_from_name(std::string_view name) {
  for (const auto& entry : enum_table<Enum>()) {
    if (name == entry.name) return entry.value;
  }
  return std::nullopt;
}

/// The names in table order, joined: "none, even, odd".
template <NamedEnum Enum>
std::string enum_name_list(std::string_view separator = ", ") {
  std::string out;
  for (const auto& entry : enum_table<Enum>()) {
    if (!out.empty()) out += separator;
    out += entry.name;
  }
  return out;
}

/// For validators (CLI11's check(), a configuration's checks): "" when `name` names a value,
/// else "must be one of: none, even, odd".
template <NamedEnum Enum>
std::string enum_name_error(std::string_view name) {
  if (enum_from_name<Enum>(name)) return {};
  return "must be one of: " + enum_name_list<Enum>();
}

}  // namespace gazed::common
