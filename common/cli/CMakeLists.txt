# gazed::cli: the one rule for bad command lines (gazed/common/cli.hpp), CLI11 validators and
# the parse wrapper every program uses (gazed, gazectl, gazesim, gazesim serve, gazereplay,
# gazekin). docs/command-lines.md.
add_library(gazed_cli src/cli.cpp)
add_library(gazed::cli ALIAS gazed_cli)
target_include_directories(gazed_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gazed_cli PUBLIC CLI11::CLI11 PRIVATE gazed_warnings)
