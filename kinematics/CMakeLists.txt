# Floor 1: the pure kinematics core. Eigen only: no I/O, no logging, no exceptions.
file(GLOB gazed_kinematics_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gazed_kinematics ${gazed_kinematics_sources})
add_library(gazed::kinematics ALIAS gazed_kinematics)
target_include_directories(gazed_kinematics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gazed_kinematics PUBLIC gazed::common Eigen3::Eigen PRIVATE gazed_warnings)
target_compile_options(gazed_kinematics PRIVATE -fno-exceptions)
