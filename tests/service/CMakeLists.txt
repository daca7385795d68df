# The service: the systemd lifecycle against a fake $NOTIFY_SOCKET, the control socket's
# ownership, two instances side by side, the Debian package and its man pages
# (docs/install.md, docs/testing.md "Service"). Real-time suites run alone (RUN_SERIAL).
add_executable(service_lifecycle_tests lifecycle_test.cpp)
target_link_libraries(service_lifecycle_tests PRIVATE gazed::daemon gazed::closed_loop
  GTest::gtest GTest::gtest_main gazed_warnings)
gtest_discover_tests(service_lifecycle_tests PROPERTIES LABELS "service" RUN_SERIAL TRUE TIMEOUT 60
  DISCOVERY_TIMEOUT 60)

gazed_add_gtest(service_socket_tests SOURCES socket_ownership_test.cpp LIBS gazed::daemon)
