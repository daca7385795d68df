file(GLOB kinematics_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
gazed_add_gtest(kinematics_tests SOURCES ${kinematics_test_sources}
  LIBS gazed::kinematics nlohmann_json::nlohmann_json)
