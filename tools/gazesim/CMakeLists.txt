add_executable(gazesim main.cpp)
target_link_libraries(gazesim PRIVATE gazed::sim CLI11::CLI11 nlohmann_json::nlohmann_json gazed_warnings)
install(TARGETS gazesim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
