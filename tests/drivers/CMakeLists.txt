file(GLOB drivers_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
gazed_add_gtest(drivers_tests SOURCES ${drivers_test_sources} LIBS gazed::drivers)
