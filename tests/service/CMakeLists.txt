# The service: the systemd lifecycle against a fake $NOTIFY_SOCKET, the control socket's
# ownership, two instances side by side, the Debian package and its man pages
# (docs/install.md, docs/testing.md "Service"). Real-time suites run alone (RUN_SERIAL).
add_executable(service_lifecycle_tests lifecycle_test.cpp)
target_link_libraries(service_lifecycle_tests PRIVATE gazed::daemon gazed::closed_loop
  GTest::gtest GTest::gtest_main gazed_warnings)
gtest_discover_tests(service_lifecycle_tests PROPERTIES LABELS "service" RUN_SERIAL TRUE TIMEOUT 60
  DISCOVERY_TIMEOUT 60)

gazed_add_gtest(service_unit_tests SOURCES socket_ownership_test.cpp instance_test.cpp LIBS gazed::daemon)

# Two instances at once over ptys (real clock, about 30 s).
add_executable(service_instances_tests instances_test.cpp)
target_link_libraries(service_instances_tests PRIVATE nlohmann_json::nlohmann_json
  GTest::gtest GTest::gtest_main gazed_warnings)
target_compile_definitions(service_instances_tests PRIVATE
  GAZED_E2E_GAZED="$<TARGET_FILE:gazed>"
  GAZED_E2E_SIM="$<TARGET_FILE:gazesim-serve>"
  GAZED_E2E_GAZECTL="$<TARGET_FILE:gazectl>")
add_dependencies(service_instances_tests gazed gazesim-serve gazectl)
gtest_discover_tests(service_instances_tests PROPERTIES LABELS "service;e2e" RUN_SERIAL TRUE TIMEOUT 120
  DISCOVERY_TIMEOUT 60)
