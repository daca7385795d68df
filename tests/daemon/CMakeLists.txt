file(GLOB daemon_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
gazed_add_gtest(daemon_tests SOURCES ${daemon_test_sources} LIBS gazed::daemon gazed::closed_loop util)
# The gazectl suite runs the built gazectl against the socket rig (socket_rig.hpp).
target_compile_definitions(daemon_tests PRIVATE GAZED_GAZECTL="$<TARGET_FILE:gazectl>")
add_dependencies(daemon_tests gazectl)
