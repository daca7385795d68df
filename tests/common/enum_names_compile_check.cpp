// Compiled by tests/common/CMakeLists.txt with -fsyntax-only: as it is it must compile; with
// -DREPEATED_NAME, -DREPEATED_VALUE or -DEMPTY_NAME the table is wrong and must not (the
// error names detail::enum_table_has_an_empty_or_repeated_name_or_value).
#include "gazed/common/enum_names.hpp"

namespace check {

enum class E { a, b };
#if defined(REPEATED_NAME)
constexpr auto enum_names(E) { return gazed::common::make_enum_names<E>({"a", "a"}); }
#elif defined(REPEATED_VALUE)
constexpr auto enum_names(E) {
  return gazed::common::make_enum_names<E>({{E::a, "a"}, {E::a, "b"}});
}
#elif defined(EMPTY_NAME)
constexpr auto enum_names(E) { return gazed::common::make_enum_names<E>({"a", ""}); }
#else
constexpr auto enum_names(E) { return gazed::common::make_enum_names<E>({"a", "b"}); }
#endif
static_assert(gazed::common::enum_count<E>() == 2);

}  // namespace check
