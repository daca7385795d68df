#pragma once
// The names of an enum's values, written once: a constexpr table beside the enum, found by
// argument-dependent lookup, and templates that read it both ways (issue 9 item 5: one table
// helper instead of a switch per enum). Header-only, standard library only: every floor may
// use it (CMake target gazed::common).
//
// Adopting it for an enum, in the enum's namespace, right after it (the names in the order of
// the enumerators, whose values are 0, 1, 2, ...):
//
//   enum class Parity : std::uint8_t { none, even, odd };
//   constexpr auto enum_names(Parity) { return common::make_enum_names<Parity>({"none", "even", "odd"}); }
//
// For an enum whose values are not 0, 1, 2, ..., give {value, name} pairs instead:
//
//   constexpr auto enum_names(Level) {
//     return common::make_enum_names<Level>({{Level::low, "low"}, {Level::high, "high"}});
//   }
//
// and then, from anywhere:
//
//   common::enum_name(Parity::even)          "even" (std::string_view)
//   common::enum_c_str(Parity::even)         "even" (const char*, NUL-terminated, for printf)
//   common::enum_from_name<Parity>("odd")    Parity::odd; nullopt for a name not in the table
//   common::enum_name_list<Parity>()         "none, even, odd" (for error messages)
//   common::enum_name_error<Parity>("mark")  "must be one of: none, even, odd" ("" for a name)
//   common::enum_count<Parity>()             3
//   common::enum_table<Parity>()             the table: for (auto [value, name] : ...), [i]
//
// The table is built once, at compile time (enum_table_v): read it through enum_table(), not by
// calling the hook. A value outside the table (an integer cast to the enum) gets the fallback
// given to enum_name / enum_c_str. An existing `to_string(Parity)` stays as a one-line wrapper,
// so its callers do not change. A table with an empty or repeated name, or a repeated value,
// does not compile (make_enum_names checks it while the table is built): every value in the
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

template <class Enum, std::size_t N>
constexpr EnumNames<Enum, N> checked(const EnumNames<Enum, N>& table) {
  for (std::size_t i = 0; i < N; ++i) {
    const EnumName<Enum>& e = table.entries[i];
    bool ok = e.name != nullptr && e.name[0] != '\0';
    for (std::size_t j = 0; ok && j < i; ++j) {
      ok = table.entries[j].value != e.value && !same_text(table.entries[j].name, e.name);
    }
    if (!ok) enum_table_has_an_empty_or_repeated_name_or_value();
  }
  return table;
}

}  // namespace detail

/// A table from the names of the values 0, 1, 2, ... in order: make_enum_names<E>({"a", "b"}).
template <class Enum, std::size_t N>
constexpr EnumNames<Enum, N> make_enum_names(const char* const (&names)[N]) {
  EnumNames<Enum, N> table;
  for (std::size_t i = 0; i < N; ++i) table.entries[i] = {static_cast<Enum>(i), names[i]};
  return detail::checked(table);
}

/// A table from {value, name} pairs: make_enum_names<E>({{E::a, "a"}, {E::c, "c"}}).
template <class Enum, std::size_t N>
constexpr EnumNames<Enum, N> make_enum_names(const EnumName<Enum> (&list)[N]) {
  EnumNames<Enum, N> table;
  for (std::size_t i = 0; i < N; ++i) table.entries[i] = list[i];
  return detail::checked(table);
}

/// An enum with a table: `enum_names(Enum{})`, found by argument-dependent lookup in the
/// enum's namespace, returns it.
template <class Enum>
concept NamedEnum = std::is_enum_v<Enum> && requires { enum_names(Enum{}); };

/// The table of a named enum, built once, at compile time.
template <NamedEnum Enum>
inline constexpr auto enum_table_v = enum_names(Enum{});

template <NamedEnum Enum>
constexpr const auto& enum_table() {
  return enum_table_v<Enum>;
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
