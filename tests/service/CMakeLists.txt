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

# The man pages of the build against the programs' --help and docs/config.md (quick), and the
# Debian package: built with cpack, lintian, installed into a scratch root and checked there
# (tests/service/package_check.sh; needs every installed program built: ctest after a full build).
find_program(GAZED_BASH bash REQUIRED)
add_test(NAME ServiceManPages
  COMMAND ${GAZED_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/man_pages.sh ${CMAKE_BINARY_DIR}/man
          ${CMAKE_CURRENT_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}/docs)
set_tests_properties(ServiceManPages PROPERTIES LABELS "service" TIMEOUT 60)
# The programs under their own names, as man_pages.sh looks for them.
set(service_links)
foreach(program gazed gazectl gazesim gazereplay gazekin)
  list(APPEND service_links COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:${program}>
       ${CMAKE_CURRENT_BINARY_DIR}/bin/${program})
endforeach()
add_custom_target(service_man_bin ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/bin ${service_links}
  DEPENDS man VERBATIM)
add_test(NAME ServicePackage
  COMMAND ${GAZED_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/package_check.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(ServicePackage PROPERTIES LABELS "service;systemd" TIMEOUT 300 RUN_SERIAL TRUE)
