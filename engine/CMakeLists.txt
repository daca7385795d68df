# Floor 2.5: the host's logic without I/O (ARCHITECTURE.md). Bytes and times in, bytes and
# typed events out; no Asio, no clock, no file. The daemon (floor 4), the closed loop of the
# simulator (floor 3), gazereplay and the tests all run this same library.
file(GLOB gazed_engine_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gazed_engine ${gazed_engine_sources})
add_library(gazed::engine ALIAS gazed_engine)
target_include_directories(gazed_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gazed_engine
  PUBLIC gazed::control gazed::drivers gazed::config gazed::kinematics
  PRIVATE gazed_warnings)
