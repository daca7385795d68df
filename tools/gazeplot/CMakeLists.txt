# gazeplot: a run's record drawn with gnuplot (docs/figures.md). The library (reading the
# record, the figure table, the analysis) is what the tests use; the program runs gnuplot.
file(GLOB gazed_plot_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER gazed_plot_sources EXCLUDE REGEX "/main\\.cpp$")
add_library(gazed_plot ${gazed_plot_sources})
add_library(gazed::plot ALIAS gazed_plot)
target_include_directories(gazed_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gazed_plot PRIVATE gazed_warnings)

add_executable(gazeplot src/main.cpp)
target_link_libraries(gazeplot PRIVATE gazed::plot gazed::cli CLI11::CLI11 gazed_warnings)
install(TARGETS gazeplot RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
