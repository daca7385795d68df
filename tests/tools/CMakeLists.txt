# Tests of the floor-3 programs in tools/: each runs the built binary (path passed in as a
# compile definition) and checks its output, exit status and messages.
if(TARGET gazekin)
  gazed_add_gtest(gazekin_test SOURCES gazekin_test.cpp LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(gazekin_test PRIVATE GAZEKIN_PATH="$<TARGET_FILE:gazekin>")
  add_dependencies(gazekin_test gazekin)
endif()
if(TARGET gazeplot)
  gazed_add_gtest(gazeplot_test SOURCES gazeplot_test.cpp LIBS gazed::plot gazed::closed_loop)
  target_compile_definitions(gazeplot_test PRIVATE GAZEPLOT_PATH="$<TARGET_FILE:gazeplot>")
  add_dependencies(gazeplot_test gazeplot)
endif()
