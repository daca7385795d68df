# The robot's side of the serial lines at the byte level (device_world.hpp): sim/'s models
# behind drivers/' controller-side codecs. Used by gazesim serve, gazed's embedded simulator
# and the daemon's closed-loop tests.
file(GLOB gazed_sim_devices_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gazed_sim_devices ${gazed_sim_devices_sources})
add_library(gazed::sim_devices ALIAS gazed_sim_devices)
target_include_directories(gazed_sim_devices PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gazed_sim_devices PUBLIC gazed::sim gazed::drivers PRIVATE gazed_warnings)
