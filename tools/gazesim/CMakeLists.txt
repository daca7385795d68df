add_executable(gazesim main.cpp options.cpp timing_table.cpp track.cpp)
# gazed::closed_loop: gazed's Engine against the simulated devices (the plain form);
# gazed::sim_devices for `gazesim serve` (gazed::sim::serve_main).
target_link_libraries(gazesim PRIVATE gazed::closed_loop gazed::sim_devices gazed::daemon gazed::cli nlohmann_json::nlohmann_json
  gazed_warnings)
install(TARGETS gazesim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
