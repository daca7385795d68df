# The stabilizer's tests take gazed's shipped configuration from config's parameter table
# through the engine's binding (shipped.hpp): control/ itself writes no tunable value.
file(GLOB control_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
gazed_add_gtest(control_tests SOURCES ${control_test_sources}
  LIBS gazed::control gazed::engine gazed::config)
