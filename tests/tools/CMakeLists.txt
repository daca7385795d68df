# Tests of the floor-3 programs in tools/: each runs the built binary (path passed in as a
# compile definition) and checks its output, exit status and messages.
if(TARGET gazekin)
  gazed_add_gtest(gazekin_test SOURCES gazekin_test.cpp LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(gazekin_test PRIVATE GAZEKIN_PATH="$<TARGET_FILE:gazekin>")
  add_dependencies(gazekin_test gazekin)
endif()

# The one rule for bad command lines (docs/command-lines.md): a table of bad lines across the
# six programs, each exit 2 with one line naming the culprit; --help exits 0.
if(TARGET gazed AND TARGET gazectl AND TARGET gazesim AND TARGET gazereplay AND TARGET gazekin
   AND TARGET gazeplot)
  gazed_add_gtest(cli_rule_test SOURCES cli_rule_test.cpp)
  target_compile_definitions(cli_rule_test PRIVATE
    GAZED_PATH="$<TARGET_FILE:gazed>" GAZECTL_PATH="$<TARGET_FILE:gazectl>"
    GAZESIM_PATH="$<TARGET_FILE:gazesim>" GAZEREPLAY_PATH="$<TARGET_FILE:gazereplay>"
    GAZEKIN_PATH="$<TARGET_FILE:gazekin>" GAZEPLOT_PATH="$<TARGET_FILE:gazeplot>")
  add_dependencies(cli_rule_test gazed gazectl gazesim gazereplay gazekin gazeplot)
endif()
if(TARGET gazeplot)
  gazed_add_gtest(gazeplot_test SOURCES gazeplot_test.cpp LIBS gazed::plot gazed::closed_loop)
  target_compile_definitions(gazeplot_test PRIVATE GAZEPLOT_PATH="$<TARGET_FILE:gazeplot>")
  add_dependencies(gazeplot_test gazeplot)
endif()
