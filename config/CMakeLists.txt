# Floor 2: parameter declarations, YAML loading and validation.
file(GLOB gazed_config_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(NOT gazed_config_sources)
  return()
endif()
add_library(gazed_config ${gazed_config_sources})
add_library(gazed::config ALIAS gazed_config)
target_include_directories(gazed_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gazed_config PUBLIC gazed::kinematics gazed::control yaml-cpp PRIVATE gazed_warnings)
