cmake_minimum_required(VERSION 3.20)
project(spacemesh VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPACEMESH_BUILD_TESTS "Build the test suite" ON)
option(SPACEMESH_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
# OFF builds the tracer on the CPU reference alone, with no OpenCL headers or library needed
# (scripts/check_no_opencl.sh checks that this configuration builds and passes its tests).
option(SPACEMESH_OPENCL "Build the OpenCL walker" ON)

# Warnings on for our own targets only; third-party headers are included as SYSTEM.
add_library(spacemesh_warnings INTERFACE)
target_compile_options(spacemesh_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wno-unused-parameter)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SpacemeshDependencies)
# SPACEMESH_SANITIZE / SPACEMESH_FUZZ; before the targets, since they add compile options.
include(Sanitizers)

# The pipeline, in order, on the shared util layer.
add_subdirectory(util)
add_subdirectory(meshing)
add_subdirectory(io)
add_subdirectory(tracer)
add_subdirectory(tracer/reference)
add_subdirectory(bench)
add_subdirectory(viewer)
add_subdirectory(apps)

if(SPACEMESH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
