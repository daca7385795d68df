# Suites of drivers/serial. Skipped while drivers/CMakeLists.txt does not add drivers/serial.
if(NOT TARGET gazed::serial)
  message(STATUS "tests/serial: no target gazed::serial (drivers/CMakeLists.txt missing?), skipped")
  return()
endif()

# Settings, options and the stream hooks: no device needed, also run under the sanitizers.
gazed_add_gtest(serial_tests
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/serial_settings_test.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/byte_stream_test.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/capture_recorder_test.cpp
  LIBS gazed::serial)

# Lines over ptys: real ttys, a loop thread, device loss and return. Fast (under 0.5 s each with
# the sanitizers on an idle machine) and waiting only on conditions, so they are "unit" suites
# and run under the sanitizers too. A machine without /dev/pts leaves them out with
# ctest -E 'PtyLine|CaptureOverPty' (gazed_add_gtest takes one label, not a list).
gazed_add_gtest(serial_pty_tests
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/serial_line_pty_test.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/capture_recording_pty_test.cpp
  LIBS gazed::serial gazed::pty_testing
  LABELS unit)
