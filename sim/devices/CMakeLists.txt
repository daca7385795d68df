# The robot's side of the serial lines at the byte level (device_world.hpp): sim/'s models
# behind drivers/' controller-side codecs. Used by gazesim serve, gazed's embedded simulator
# and the daemon's closed-loop tests.
file(GLOB gazed_sim_devices_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gazed_sim_devices ${gazed_sim_devices_sources})
add_library(gazed::sim_devices ALIAS gazed_sim_devices)
target_include_directories(gazed_sim_devices PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gazed_sim_devices PUBLIC gazed::sim gazed::drivers gazed::serial
  PRIVATE gazed::cli gazed::config nlohmann_json::nlohmann_json gazed_warnings)

# gazesim-serve: the simulated robot on ptys, for a daemon (or anything else) to talk to; a thin
# main around gazed::sim::serve_main (serve_cli.hpp), which `gazesim serve` calls too.
add_executable(gazesim-serve serve_main.cpp)
target_link_libraries(gazesim-serve PRIVATE gazed_sim_devices gazed_warnings)
install(TARGETS gazesim-serve RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
