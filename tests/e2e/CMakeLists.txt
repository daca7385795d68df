# End-to-end tests (docs/testing.md): the real gazed, gazesim-serve and gazectl binaries over
# ptys and the control socket, on the real clock. Label e2e (not unit: no sanitizer run), one at
# a time (RUN_SERIAL: a parallel ctest must not disturb their timing), each with its timeout.
#
#   ctest --preset ci -L e2e
add_executable(e2e_tests e2e_test.cpp record_test.cpp calibration_test.cpp embedded_test.cpp
  timing_test.cpp
  wiring_test.cpp)
target_link_libraries(e2e_tests PRIVATE gazed::closed_loop gazed::drivers gazed::config
  nlohmann_json::nlohmann_json
  GTest::gtest GTest::gtest_main gazed_warnings)
target_compile_definitions(e2e_tests PRIVATE
  GAZED_E2E_GAZED="$<TARGET_FILE:gazed>"
  GAZED_E2E_SIM="$<TARGET_FILE:gazesim-serve>"
  GAZED_E2E_GAZECTL="$<TARGET_FILE:gazectl>")
add_dependencies(e2e_tests gazed gazesim-serve gazectl)
# Each run takes 15-25 s of real time (the scenario's seconds); 60 s is the ceiling on a
# loaded machine.
# The corrupted-frames test runs six worlds of 20 s (about 90 s): 150 s leaves room for a slow
# machine.
gtest_discover_tests(e2e_tests PROPERTIES LABELS e2e RUN_SERIAL TRUE TIMEOUT 150 DISCOVERY_TIMEOUT 60)
