# Test suites mirror the sources: tests/<floor>/, each folder owning its CMakeLists.txt.
#
# gazed_add_gtest(NAME SOURCES... LIBS... [LABELS ...]): one GoogleTest executable whose tests
# ctest discovers one by one. Label "unit" marks suites that also run under the sanitizers.
function(gazed_add_gtest name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest GTest::gtest_main GTest::gmock gazed_warnings)
  target_compile_definitions(${name} PRIVATE
    GAZED_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GAZED_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  if(NOT arg_LABELS)
    set(arg_LABELS unit)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${arg_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

gazed_add_subfolders()
