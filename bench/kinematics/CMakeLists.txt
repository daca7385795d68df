# bench_kinematics: aim, the closed-form Jacobian and central differences, timed in one run
# (docs/kinematics.md has the figures and the command). Build it in Release.
add_executable(bench_kinematics bench_kinematics.cpp)
target_include_directories(bench_kinematics PRIVATE ${PROJECT_SOURCE_DIR}/tests/kinematics)
target_link_libraries(bench_kinematics PRIVATE gazed::kinematics benchmark::benchmark gazed_warnings)
