# Floor 2: serial lines on Boost.Asio (ttys and ptys), the byte-stream interface every line of
# the daemon is read and written through, and the recorder hook captures attach to.
# No logging here: events and counters go to the caller, which logs them.
file(GLOB gazed_serial_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gazed_serial ${gazed_serial_sources})
add_library(gazed::serial ALIAS gazed_serial)
target_include_directories(gazed_serial PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gazed_serial PUBLIC gazed::drivers Boost::headers PRIVATE util gazed_warnings)

# Test support: pty devices driven from a test's thread, an I/O loop on its own thread.
if(GAZED_BUILD_TESTS)
  file(GLOB gazed_pty_testing_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/testing/src/*.cpp)
  add_library(gazed_pty_testing ${gazed_pty_testing_sources})
  add_library(gazed::pty_testing ALIAS gazed_pty_testing)
  target_include_directories(gazed_pty_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/testing/include)
  find_package(Threads REQUIRED)
  target_link_libraries(gazed_pty_testing PUBLIC gazed::serial Threads::Threads PRIVATE gazed_warnings)
endif()
