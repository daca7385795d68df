add_executable(gazectl main.cpp interactive.cpp observe.cpp)
target_link_libraries(gazectl PRIVATE gazed::cli nlohmann_json::nlohmann_json gazed_warnings)
install(TARGETS gazectl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
