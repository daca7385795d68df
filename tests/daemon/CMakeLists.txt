file(GLOB daemon_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
gazed_add_gtest(daemon_tests SOURCES ${daemon_test_sources} LIBS gazed::daemon gazed::closed_loop)
