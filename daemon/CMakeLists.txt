# Floor 4: the service. The Asio shell around the engine (engine/, floor 2.5: bytes and times in,
# bytes out), so a replay on a virtual clock runs the same engine unchanged.
file(GLOB gazed_daemon_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER gazed_daemon_sources EXCLUDE REGEX "/main\\.cpp$")
add_library(gazed_daemon ${gazed_daemon_sources})
add_library(gazed::daemon ALIAS gazed_daemon)
target_include_directories(gazed_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gazed_daemon
  PUBLIC gazed::engine gazed::control gazed::drivers gazed::config gazed::kinematics Boost::headers
         nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::SYSTEMD gazed_warnings)
target_link_libraries(gazed_daemon PUBLIC gazed::serial yaml-cpp)

add_executable(gazed src/main.cpp)
target_link_libraries(gazed PRIVATE gazed::daemon gazed::closed_loop gazed::cli spdlog::spdlog gazed_warnings)
install(TARGETS gazed RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
