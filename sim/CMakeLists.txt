# Floor 3: the simulated world (arm trajectories, VAL sensing, the motor controller) and the
# closed-loop runner that puts the stabilizer in it. No I/O in the library: tools/gazesim prints.
file(GLOB gazed_sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gazed_sim ${gazed_sim_sources})
add_library(gazed::sim ALIAS gazed_sim)
# drivers/ (pure codecs, no I/O) speaks the typed frames and writes every number the simulated
# devices put on the wire (wire_format.hpp): one implementation of the bytes for both sides.
target_include_directories(gazed_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gazed_sim PUBLIC gazed::common gazed::control gazed::kinematics gazed::drivers PRIVATE gazed_warnings)
add_subdirectory(devices)
add_subdirectory(loop)
