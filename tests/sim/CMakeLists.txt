# Unit tests of the simulated devices and the closed loop (also under the sanitizers), and the
# acceptance runs with the issue's bounds (label "sim": long closed-loop runs, Release speed).
gazed_add_gtest(sim_tests
  SOURCES motor_controller_test.cpp val_sensor_test.cpp wire_format_test.cpp truth_test.cpp
          scenario_test.cpp closed_loop_test.cpp run_record_test.cpp fault_windows_test.cpp
          arm_joints_test.cpp
          tracked_loop_test.cpp
  LIBS gazed::closed_loop)
gazed_add_gtest(sim_acceptance_tests SOURCES acceptance_test.cpp LIBS gazed::closed_loop LABELS sim)
# The gazesim program (plain form and `gazesim serve`): subprocesses and ptys, so label e2e.
if(TARGET gazesim)
  gazed_add_gtest(gazesim_cli_test SOURCES gazesim_cli_test.cpp
    LIBS gazed::closed_loop nlohmann_json::nlohmann_json LABELS e2e)
  target_compile_definitions(gazesim_cli_test PRIVATE GAZESIM_PATH="$<TARGET_FILE:gazesim>")
  add_dependencies(gazesim_cli_test gazesim)
endif()

# The docs' gazesim tables against their commands (scripts/check-doc-commands): the SHORT
# sections (120 s simulations, ~25 s); the 10-minute ones are run by hand with --long. The
# figures are a Release build's (label "sim": not under the sanitizers).
find_program(GAZED_PYTHON3 python3)
if(TARGET gazesim AND GAZED_PYTHON3)
  add_test(NAME Docs.GazesimTablesMatchTheirCommands
    COMMAND ${GAZED_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check-doc-commands
            --gazesim $<TARGET_FILE:gazesim>)
  set_tests_properties(Docs.GazesimTablesMatchTheirCommands PROPERTIES LABELS sim TIMEOUT 180)
endif()
