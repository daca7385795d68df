file(GLOB control_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
gazed_add_gtest(control_tests SOURCES ${control_test_sources} LIBS gazed::control)
