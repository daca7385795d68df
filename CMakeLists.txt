cmake_minimum_required(VERSION 3.25)
project(gazed VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Debian's ccache, when installed (scripts/install-deps installs it), speeds rebuilds.
find_program(GAZED_CCACHE ccache)
if(GAZED_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${GAZED_CCACHE})
endif()

option(GAZED_WERROR "Treat warnings as errors" OFF)
option(GAZED_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GAZED_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GAZED_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GAZED_TSAN "Build with ThreadSanitizer (the tsan preset: the suites that run threads)" OFF)
option(GAZED_FUZZ "Build libFuzzer targets (clang only)" OFF)

# Warnings for every target of the project (not for third-party headers).
add_library(gazed_warnings INTERFACE)
target_compile_options(gazed_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(GAZED_WERROR)
  target_compile_options(gazed_warnings INTERFACE -Werror)
endif()
if(GAZED_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GAZED_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
  # g++ warns that TSan does not model the std::atomic_thread_fence Asio's executor ops use:
  # a note, not a finding of ours (the loop runs on one thread; the fences order nothing here).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-tsan)
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD IMPORTED_TARGET libsystemd)

include(GNUInstallDirs)

# Adds every immediate subfolder of the current folder that has a CMakeLists.txt, in name order.
function(gazed_add_subfolders)
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child ${children})
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()

# Floors of ARCHITECTURE.md, bottom up. Each folder owns its CMakeLists.txt.
foreach(dir common kinematics control config drivers engine sim daemon tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
# The man pages need the programs (their --help) and the parameter table.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/man/CMakeLists.txt)
  add_subdirectory(man)
endif()
if(GAZED_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(GAZED_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()

if(GAZED_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
include(cmake/Install.cmake)
include(cmake/Package.cmake)
