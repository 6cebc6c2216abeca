# tracer: packed bases, the shared walk kernel, the CPU reference, the OpenCL host, the camera,
# rendering and the spacetrace subcommands.

set(TRACER_KERNEL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/kernels)
set(TRACER_EMBEDDED_KERNEL ${CMAKE_CURRENT_BINARY_DIR}/embedded_walk_kernel.cpp)
add_custom_command(
  OUTPUT ${TRACER_EMBEDDED_KERNEL}
  COMMAND ${CMAKE_COMMAND} -DKERNEL_DIR=${TRACER_KERNEL_DIR} -DOUTPUT=${TRACER_EMBEDDED_KERNEL}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_kernels.cmake
  DEPENDS ${TRACER_KERNEL_DIR}/walk.cl ${TRACER_KERNEL_DIR}/walk.h
          ${TRACER_KERNEL_DIR}/walk_common.h ${TRACER_KERNEL_DIR}/walk_smooth.h
          ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_kernels.cmake
  COMMENT "Embedding the OpenCL walk kernel"
  VERBATIM)

file(GLOB TRACER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(spacemesh_tracer ${TRACER_SOURCES} ${TRACER_EMBEDDED_KERNEL})
add_library(spacemesh::tracer ALIAS spacemesh_tracer)
target_include_directories(spacemesh_tracer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${TRACER_KERNEL_DIR})
target_compile_definitions(spacemesh_tracer PRIVATE CL_TARGET_OPENCL_VERSION=120)
target_link_libraries(spacemesh_tracer
  PUBLIC spacemesh::meshing spacemesh::io
  PRIVATE spacemesh_warnings OpenCL::OpenCL Threads::Threads Eigen3::Eigen
          nlohmann_json::nlohmann_json OpenEXR::OpenEXR)

# The kernel headers, for host-compiled unit tests of the shared walk code.
add_library(spacemesh_walk_kernel INTERFACE)
target_include_directories(spacemesh_walk_kernel INTERFACE ${TRACER_KERNEL_DIR})

# Bounds assertions inside the walk kernel on the CPU reference path (walk_common.h); the
# sanitizer build turns them on. PUBLIC so every translation unit that compiles walk.h agrees.
option(SPACEMESH_KERNEL_BOUNDS_CHECKS "assert every index the CPU walk kernel reads" OFF)
if(SPACEMESH_KERNEL_BOUNDS_CHECKS)
  target_compile_definitions(spacemesh_tracer PUBLIC SM_BOUNDS_CHECKS)
  target_compile_definitions(spacemesh_walk_kernel INTERFACE SM_BOUNDS_CHECKS)
endif()
