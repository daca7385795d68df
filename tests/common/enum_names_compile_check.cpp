// Compiled by tests/common/CMakeLists.txt with -fsyntax-only: as it is it must compile; with
// -DREPEATED_NAME, -DREPEATED_VALUE or -DEMPTY_NAME the table is wrong and must not (the
// error names detail::enum_table_has_an_empty_or_repeated_name_or_value).
#include "gazed/common/enum_names.hpp"

namespace check {

enum class E { a, b };
#if defined(REPEATED_NAME)
inline constexpr auto kENames = gazed::common::make_enum_names<E>({{E::a, "a"}, {E::b, "a"}});
#elif defined(REPEATED_VALUE)
inline constexpr auto kENames = gazed::common::make_enum_names<E>({{E::a, "a"}, {E::a, "b"}});
#elif defined(EMPTY_NAME)
inline constexpr auto kENames = gazed::common::make_enum_names<E>({{E::a, "a"}, {E::b, ""}});
#else
inline constexpr auto kENames = gazed::common::make_enum_names<E>({{E::a, "a"}, {E::b, "b"}});
#endif
constexpr const auto& enum_names(E) { return kENames; }
static_assert(gazed::common::enum_count<E>() == 2);

}  // namespace check
