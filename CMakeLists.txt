cmake_minimum_required(VERSION 3.25)
project(reuleaux VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# The static libraries also go into the Python module and into installed shared consumers.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Debian's interpreter, which python3-numpy, python3-pytest and pybind11-dev serve, even when
# another python3 (pyenv, conda) comes first on PATH; -DPython_EXECUTABLE=… chooses another.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)

option(REULEAUX_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(REULEAUX_BUILD_TESTS "Build the Catch2 tests" ON)
option(REULEAUX_BUILD_ANALYSIS "Build the benchmarks and evaluation harness in analysis/" ON)
option(REULEAUX_FUZZ "Build only the core, the format readers and their libFuzzer targets (clang; scripts/fuzz.sh)" OFF)

# Warnings apply to our targets only (third-party headers are included as SYSTEM).
add_library(reuleaux_warnings INTERFACE)
target_compile_options(reuleaux_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(REULEAUX_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "REULEAUX_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Everything instrumented for coverage and checked by ASan and UBSan; the targets add the driver.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(REULEAUX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# One room per stage of the pipeline, each with its own CMakeLists (docs/architecture.md).
add_subdirectory(src)
if(REULEAUX_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

include(cmake/install.cmake)

if(REULEAUX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(examples)
endif()
if(REULEAUX_BUILD_ANALYSIS)
  add_subdirectory(analysis)
endif()
