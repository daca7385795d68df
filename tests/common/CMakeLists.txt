# The floor-0 facilities of common/.
gazed_add_gtest(common_tests SOURCES enum_names_test.cpp LIBS gazed::common)
# The tables of every module that has adopted them, in one place (the file says why).
gazed_add_gtest(enum_names_tests SOURCES every_enum_name_test.cpp
  LIBS gazed::serial gazed::drivers gazed::kinematics gazed::control gazed::sim)

# A wrong table does not compile (gazed/common/enum_names.hpp): the check file compiled as it is
# must succeed, and with each defect must fail naming the check.
set(check_file ${CMAKE_CURRENT_SOURCE_DIR}/enum_names_compile_check.cpp)
set(check_flags -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}/common/include)
add_test(NAME EnumNames.CorrectTableCompiles COMMAND ${CMAKE_CXX_COMPILER} ${check_flags} ${check_file})
foreach(defect REPEATED_NAME REPEATED_VALUE EMPTY_NAME)
  add_test(NAME EnumNames.${defect}DoesNotCompile
           COMMAND sh -c "\"$0\" \"$@\" 2>&1 | grep enum_table_has_an_empty_or_repeated_name_or_value"
                   ${CMAKE_CXX_COMPILER} ${check_flags} -D${defect} ${check_file})
  set_tests_properties(EnumNames.${defect}DoesNotCompile PROPERTIES LABELS unit)
endforeach()
set_tests_properties(EnumNames.CorrectTableCompiles PROPERTIES LABELS unit)
# gazed::cli: the one rule for bad command lines (validators, parse wrapper).
gazed_add_gtest(cli_tests SOURCES cli_test.cpp LIBS gazed::cli)
