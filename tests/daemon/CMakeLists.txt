file(GLOB daemon_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(REMOVE_ITEM daemon_test_sources ${CMAKE_CURRENT_SOURCE_DIR}/gazectl_test.cpp)
gazed_add_gtest(daemon_tests SOURCES ${daemon_test_sources} LIBS gazed::daemon gazed::closed_loop)

# The gazectl suite: the built gazectl against the socket rig (socket_rig.hpp), the interactive
# jog on a pty (openpty: libutil) with the virtual clock paced at the real one, so one at a time
# (RUN_SERIAL, as the e2e tests).
add_executable(gazectl_tests gazectl_test.cpp)
target_link_libraries(gazectl_tests PRIVATE gazed::daemon gazed::closed_loop util
  GTest::gtest GTest::gtest_main GTest::gmock gazed_warnings)
target_compile_definitions(gazectl_tests PRIVATE GAZED_GAZECTL="$<TARGET_FILE:gazectl>")
add_dependencies(gazectl_tests gazectl)
gtest_discover_tests(gazectl_tests PROPERTIES LABELS unit RUN_SERIAL TRUE TIMEOUT 60
  DISCOVERY_TIMEOUT 60)
