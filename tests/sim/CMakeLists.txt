# Unit tests of the simulated devices and the runner (also under the sanitizers), and the
# acceptance runs with the issue's bounds (label "sim": long closed-loop runs, Release speed).
gazed_add_gtest(sim_tests
  SOURCES motor_controller_test.cpp val_sensor_test.cpp wire_format_test.cpp truth_test.cpp
          scenario_test.cpp simulation_test.cpp
  LIBS gazed::sim)
gazed_add_gtest(sim_acceptance_tests SOURCES acceptance_test.cpp LIBS gazed::sim LABELS sim)
