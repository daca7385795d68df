# gazereplay: a capture's rx records played into the daemon (virtual clock through the Engine,
# or --realtime through ptys into gazed), its tx compared with the capture's. docs/replay.md.
file(GLOB gazed_replay_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER gazed_replay_sources EXCLUDE REGEX "/main\\.cpp$")
add_library(gazed_replay ${gazed_replay_sources})
add_library(gazed::replay ALIAS gazed_replay)
target_include_directories(gazed_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gazed_replay PUBLIC gazed::engine gazed::drivers gazed::config gazed::closed_loop PRIVATE gazed::serial yaml-cpp gazed_warnings)

add_executable(gazereplay src/main.cpp)
target_link_libraries(gazereplay PRIVATE gazed::replay gazed::cli gazed_warnings)
# --realtime runs this build's gazed unless one sits beside gazereplay (an installed pair).
target_compile_definitions(gazereplay PRIVATE GAZED_REPLAY_BUILD_GAZED="$<TARGET_FILE:gazed>")
add_dependencies(gazereplay gazed)
install(TARGETS gazereplay RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
