# Floor 2: the stabilization core (pose history, estimators, PID, methods, limits).
# Pure: Eigen and gazed::kinematics only, time passed in, no I/O, no exceptions.
file(GLOB gazed_control_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gazed_control ${gazed_control_sources})
add_library(gazed::control ALIAS gazed_control)
target_include_directories(gazed_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gazed_control PUBLIC gazed::common gazed::kinematics Eigen3::Eigen PRIVATE gazed_warnings)
target_compile_options(gazed_control PRIVATE -fno-exceptions)
