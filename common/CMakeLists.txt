# Floor 0: header-only facilities every floor may use (standard library only), such as the
# enum name tables of gazed/common/enum_names.hpp; and, in cli/, gazed::cli (CLI11): the one rule
# for bad command lines every program follows (docs/command-lines.md).
add_library(gazed_common INTERFACE)
add_library(gazed::common ALIAS gazed_common)
target_include_directories(gazed_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
add_subdirectory(cli)
