add_executable(bench_control bench_control.cpp)
target_link_libraries(bench_control PRIVATE gazed::control gazed::closed_loop benchmark::benchmark gazed_warnings)
