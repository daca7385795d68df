# Floor 3: the simulated world (arm trajectories, VAL sensing, the motor controller) and the
# closed-loop runner that puts the stabilizer in it. No I/O in the library: tools/gazesim prints.
file(GLOB gazed_sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gazed_sim ${gazed_sim_sources})
add_library(gazed::sim ALIAS gazed_sim)
# Only the header-only typed frames of drivers/ (protocol_types.hpp) are used, not its library.
target_include_directories(gazed_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                            ${PROJECT_SOURCE_DIR}/drivers/include)
target_link_libraries(gazed_sim PUBLIC gazed::control gazed::kinematics PRIVATE gazed_warnings)
add_subdirectory(devices)
