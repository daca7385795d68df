# Installation and the systemd units (tests/systemd/check_units.sh says what is checked). It
# installs the build tree, so it needs gazed, gazectl, gazekin and gazesim built first: ctest after
# a full build (scripts/test).
find_program(GAZED_BASH bash REQUIRED)
add_test(NAME SystemdUnits
  COMMAND ${GAZED_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/check_units.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(SystemdUnits PROPERTIES LABELS systemd TIMEOUT 120)
