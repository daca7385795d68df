# The fault soak and the control socket under abuse (issue 15, docs/reliability.md): the real
# gazed, gazesim-serve and gazectl over ptys, as the e2e tests (their harness). Labels e2e-soak
# and e2e-abuse (one label each: gtest_discover_tests takes no list; `ctest -L e2e` and
# `-L soak` both match), RUN_SERIAL like the e2e tests: a parallel ctest must not disturb them.
#
#   ctest --preset ci -L soak            the two-minute soak
#   ctest --preset ci -L abuse           the control socket under abuse, the disk filling up
#   scripts/soak                         the one-hour soak (GAZED_SOAK_S=3600)
foreach(suite soak abuse disk_full)
  add_executable(${suite}_tests ${suite}_test.cpp)
  target_link_libraries(${suite}_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest
    GTest::gtest_main gazed_warnings)
  target_compile_definitions(${suite}_tests PRIVATE
    GAZED_SOAK_GAZED="$<TARGET_FILE:gazed>"
    GAZED_SOAK_SIM="$<TARGET_FILE:gazesim-serve>"
    GAZED_SOAK_GAZECTL="$<TARGET_FILE:gazectl>")
  add_dependencies(${suite}_tests gazed gazesim-serve gazectl)
endforeach()
# The soak: 120 s of faults plus start-up and the stop; its ceiling is for a loaded machine.
gtest_discover_tests(soak_tests PROPERTIES LABELS e2e-soak RUN_SERIAL TRUE TIMEOUT 240
  DISCOVERY_TIMEOUT 60)
# The abuse cases share one gazed (a start-up each would add 10 s): one ctest test runs them all
# (7 cases, 12-48 s each in paired slots, plus start-up: ~3 min).
add_test(NAME abuse.ControlSocket COMMAND abuse_tests)
set_tests_properties(abuse.ControlSocket PROPERTIES LABELS e2e-abuse RUN_SERIAL TRUE TIMEOUT 300)
target_link_libraries(disk_full_tests PRIVATE gazed::drivers)
gtest_discover_tests(disk_full_tests PROPERTIES LABELS e2e-abuse RUN_SERIAL TRUE TIMEOUT 120
  DISCOVERY_TIMEOUT 60)
