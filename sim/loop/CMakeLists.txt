# The closed loop (floor 3): gazed's Engine against the simulated devices on a virtual event
# clock (closed_loop.hpp), and the world of a gazed configuration (world_config.hpp). The only
# host of the simulator: gazesim, gazed's embedded simulator (world_config), the daemon's tests
# and the acceptance tests use it.
file(GLOB gazed_closed_loop_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gazed_closed_loop ${gazed_closed_loop_sources})
add_library(gazed::closed_loop ALIAS gazed_closed_loop)
target_include_directories(gazed_closed_loop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gazed_closed_loop PUBLIC gazed::engine gazed::sim_devices gazed::config
  PRIVATE gazed_warnings)
