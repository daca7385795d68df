# bench_latency: gazed end to end on ptys beside a trivial echo program, in one run (latency
# VAL frame -> motor command, idle CPU at 20 Hz, RSS over a long run at 1 kHz).
# docs/performance.md has the figures and the commands. Build it in Release.
add_executable(gazed_echo_line echo_line.cpp)
target_link_libraries(gazed_echo_line PRIVATE gazed_warnings)

add_executable(bench_latency bench_latency.cpp rig.cpp)
target_link_libraries(bench_latency PRIVATE gazed::serial gazed::drivers gazed::sim gazed::kinematics
                      CLI11::CLI11 nlohmann_json::nlohmann_json gazed_warnings)
find_package(Threads REQUIRED)
target_link_libraries(bench_latency PRIVATE Threads::Threads)
target_compile_definitions(bench_latency PRIVATE GAZED_BENCH_GAZED="$<TARGET_FILE:gazed>"
                                                 GAZED_BENCH_ECHO="$<TARGET_FILE:gazed_echo_line>")
add_dependencies(bench_latency gazed gazed_echo_line)

# A smoke test that the harness still works (not a timing test: no figure is asserted): a few
# hundred frames through echo and gazed, every one answered by a command, the JSON well formed.
if(GAZED_BUILD_TESTS)
  add_test(NAME BenchLatencySmoke
           COMMAND ${CMAKE_COMMAND} -DHARNESS=$<TARGET_FILE:bench_latency>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_latency_smoke.json
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_smoke.cmake)
  set_tests_properties(BenchLatencySmoke PROPERTIES LABELS e2e RUN_SERIAL TRUE TIMEOUT 60)
endif()
