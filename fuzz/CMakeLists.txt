# libFuzzer targets for every decoder, the capture parsers and every file or socket parser (clang only: -DGAZED_FUZZ=ON,
# e.g. `cmake --preset fuzz`). Each is also a ctest test with label "fuzz" that runs for
# GAZED_FUZZ_SECONDS; docs/protocols.md gives the command for long runs.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "GAZED_FUZZ needs clang (libFuzzer); the fuzz targets are skipped")
  return()
endif()

set(GAZED_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzzer runs as a ctest test")
set(gazed_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)

# The drivers sources once more, instrumented for coverage and the sanitizers.
get_target_property(gazed_drivers_fuzz_sources gazed_drivers SOURCES)
add_library(gazed_drivers_fuzz STATIC ${gazed_drivers_fuzz_sources})
# drivers' headers use kinematics/axis.hpp and common/enum_names.hpp, both header only.
target_include_directories(gazed_drivers_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/drivers/include
  ${PROJECT_SOURCE_DIR}/kinematics/include ${PROJECT_SOURCE_DIR}/common/include)
target_compile_options(gazed_drivers_fuzz PRIVATE -fsanitize=fuzzer-no-link,address,undefined
  -fno-sanitize-recover=all -fno-exceptions)
target_link_libraries(gazed_drivers_fuzz PRIVATE gazed_warnings)

# ctest looks for its test file at the top of the build tree, which exists only when the top
# level enabled testing (GAZED_BUILD_TESTS); in a fuzz-only build, point it here.
enable_testing()
if(NOT GAZED_BUILD_TESTS)
  file(WRITE ${CMAKE_BINARY_DIR}/CTestTestfile.cmake "# Written by fuzz/CMakeLists.txt\nsubdirs(\"fuzz\")\n")
endif()

# The parsers above the decoders (the config loader, the head and calibration files, the
# control socket's requests, gazereplay's inputs) run in the project's own libraries: in this
# build those are instrumented as well, and each such target names what it links.
foreach(lib gazed_kinematics gazed_control gazed_config gazed_drivers gazed_engine gazed_replay)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
    -fno-sanitize-recover=all)
endforeach()
set(gazed_fuzz_libs_config_fuzz gazed::config)
set(gazed_fuzz_libs_head_file_fuzz gazed::config)
set(gazed_fuzz_libs_calibration_fuzz gazed::config)
set(gazed_fuzz_libs_control_json_fuzz gazed::engine nlohmann_json::nlohmann_json)
set(gazed_fuzz_extra_control_json_fuzz ${PROJECT_SOURCE_DIR}/daemon/src/control_json.cpp)
set(gazed_fuzz_libs_replay_input_fuzz gazed::replay)

add_custom_target(gazed_fuzzers)
file(GLOB gazed_fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(source ${gazed_fuzz_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source} ${gazed_fuzz_extra_${name}})
  target_compile_options(${name} PRIVATE ${gazed_fuzz_flags})
  target_link_options(${name} PRIVATE ${gazed_fuzz_flags})
  if(DEFINED gazed_fuzz_libs_${name})
    target_link_libraries(${name} PRIVATE ${gazed_fuzz_libs_${name}} gazed_warnings)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/daemon/include)
  else()
    target_link_libraries(${name} PRIVATE gazed_drivers_fuzz gazed_warnings)
  endif()
  add_dependencies(gazed_fuzzers ${name})
  # New inputs go to the build tree; the seeds in fuzz/corpus/<name> are only read.
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name}/)
  file(MAKE_DIRECTORY ${corpus} ${artifacts})
  add_test(NAME fuzz.${name}
    COMMAND ${name} -max_total_time=${GAZED_FUZZ_SECONDS} -timeout=5 -rss_limit_mb=1024
            -max_len=4096 -print_final_stats=1 -artifact_prefix=${artifacts}
            ${corpus} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  math(EXPR fuzz_timeout "${GAZED_FUZZ_SECONDS} * 3 + 60")
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT ${fuzz_timeout})
endforeach()
