# gazekin: the kinematics library on the command line (JSON on stdout, errors on stderr,
# exit 2 on bad input). Output: <build>/tools/gazekin/gazekin (tools/demo.sh calls it there).
add_executable(gazekin main.cpp)
target_link_libraries(gazekin PRIVATE gazed::kinematics gazed::config gazed::cli
  nlohmann_json::nlohmann_json gazed_warnings)
install(TARGETS gazekin RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
