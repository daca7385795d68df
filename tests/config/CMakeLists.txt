# Tests of config/: parameter declarations, YAML loading and validation, reload rules, the
# default file (config_test), and the head geometry loader (head_file_test.cpp) — every
# *_test.cpp of this folder goes into one executable.
if(NOT TARGET gazed::config)
  return()
endif()
file(GLOB gazed_config_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(NOT gazed_config_tests)
  return()
endif()
gazed_add_gtest(config_test SOURCES ${gazed_config_tests} LIBS gazed::config)

# The docs table generator (docs/config.md; the Docs test checks its output is there).
add_executable(gazed-config-doc gazed_config_doc.cpp)
target_link_libraries(gazed-config-doc PRIVATE gazed::config gazed_warnings)
