# tracer: the shared walk kernel, the CPU reference, the OpenCL host (with SPACEMESH_OPENCL),
# the camera and rendering into in-memory images, on the meshing model and util only (no file
# formats: those are io's).

set(TRACER_KERNEL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/kernels)
file(GLOB TRACER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The OpenCL host is added below, only when OpenCL is built.
list(REMOVE_ITEM TRACER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/opencl_walker.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/opencl_walker2d.cpp)
# simd_walk.cpp is built once per SIMD target below, not with the project's flags.
list(REMOVE_ITEM TRACER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/simd_walk.cpp)
add_library(spacemesh_tracer ${TRACER_SOURCES})
add_library(spacemesh::tracer ALIAS spacemesh_tracer)
target_include_directories(spacemesh_tracer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${TRACER_KERNEL_DIR})
target_link_libraries(spacemesh_tracer
  PUBLIC spacemesh::meshing spacemesh::util
  PRIVATE spacemesh_warnings Threads::Threads Eigen3::Eigen)

if(SPACEMESH_OPENCL)
  set(TRACER_EMBEDDED_KERNEL ${CMAKE_CURRENT_BINARY_DIR}/embedded_walk_kernel.cpp)
  add_custom_command(
    OUTPUT ${TRACER_EMBEDDED_KERNEL}
    COMMAND ${CMAKE_COMMAND} -DKERNEL_DIR=${TRACER_KERNEL_DIR} -DOUTPUT=${TRACER_EMBEDDED_KERNEL}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_kernels.cmake
    DEPENDS ${TRACER_KERNEL_DIR}/walk.cl ${TRACER_KERNEL_DIR}/walk.h
            ${TRACER_KERNEL_DIR}/walk_common.h ${TRACER_KERNEL_DIR}/walk_smooth.h
            ${TRACER_KERNEL_DIR}/walk_objects.h ${TRACER_KERNEL_DIR}/walk_smooth_quadratic.h
            ${TRACER_KERNEL_DIR}/walk_connection.h ${TRACER_KERNEL_DIR}/walk_compact.h
            ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_kernels.cmake
    COMMENT "Embedding the OpenCL walk kernel"
    VERBATIM)
  # The 2D walk's entry (walk2d.cl), embedded the same way.
  set(TRACER_EMBEDDED_KERNEL_2D ${CMAKE_CURRENT_BINARY_DIR}/embedded_walk2d_kernel.cpp)
  add_custom_command(
    OUTPUT ${TRACER_EMBEDDED_KERNEL_2D}
    COMMAND ${CMAKE_COMMAND} -DKERNEL_DIR=${TRACER_KERNEL_DIR} -DKERNEL=walk2d.cl
            -DFUNCTION=embedded_walk2d_kernel_source -DOUTPUT=${TRACER_EMBEDDED_KERNEL_2D}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_kernels.cmake
    DEPENDS ${TRACER_KERNEL_DIR}/walk2d.cl ${TRACER_KERNEL_DIR}/walk2d.h
            ${TRACER_KERNEL_DIR}/walk_common.h
            ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_kernels.cmake
    COMMENT "Embedding the OpenCL 2D walk kernel"
    VERBATIM)
  target_sources(spacemesh_tracer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/opencl_walker.cpp
                 ${CMAKE_CURRENT_SOURCE_DIR}/src/opencl_walker2d.cpp ${TRACER_EMBEDDED_KERNEL}
                 ${TRACER_EMBEDDED_KERNEL_2D})
  # Private: only backends.cpp and the OpenCL host look at it; the public API is the same either way.
  target_compile_definitions(spacemesh_tracer PRIVATE SPACEMESH_WITH_OPENCL
                             CL_TARGET_OPENCL_VERSION=120)
  target_link_libraries(spacemesh_tracer PRIVATE OpenCL::OpenCL)
endif()

# The lane-group flat walk of the CPU reference (simd_walk.h) at an explicit SIMD target, each
# target in an object of its own so that no other code takes its instructions, chosen at run time
# by what the CPU has (no global -march). No contraction into fused multiply-adds, so that the
# hits stay the scalar walk's bit for bit.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(SPACEMESH_SIMD_FLAGS_avx2 -mavx2 -mfma)
  set(SPACEMESH_SIMD_FLAGS_avx512 -mavx512f -mavx512vl -mavx512dq -mfma -mprefer-vector-width=512)
  foreach(target avx2 avx512)
    add_library(spacemesh_simd_walk_${target} OBJECT src/simd_walk.cpp)
    target_compile_definitions(spacemesh_simd_walk_${target} PRIVATE
                               SPACEMESH_LANES_ENTRY=walk_${target}
                               SPACEMESH_LANES_NAMESPACE=lanes_${target})
    target_compile_options(spacemesh_simd_walk_${target} PRIVATE ${SPACEMESH_SIMD_FLAGS_${target}}
                           -ffp-contract=off)
    target_include_directories(spacemesh_simd_walk_${target} PRIVATE ${TRACER_KERNEL_DIR})
    target_link_libraries(spacemesh_simd_walk_${target} PRIVATE spacemesh_warnings)
    target_sources(spacemesh_tracer PRIVATE $<TARGET_OBJECTS:spacemesh_simd_walk_${target}>)
  endforeach()
  target_compile_definitions(spacemesh_tracer PRIVATE SPACEMESH_SIMD_WALK=1)
endif()

# The kernel headers, for host-compiled unit tests of the shared walk code.
add_library(spacemesh_walk_kernel INTERFACE)
target_include_directories(spacemesh_walk_kernel INTERFACE ${TRACER_KERNEL_DIR})

# Bounds assertions inside the walk kernel on the CPU reference path (walk_common.h); the
# sanitizer build turns them on. PUBLIC so every translation unit that compiles walk.h agrees.
option(SPACEMESH_KERNEL_BOUNDS_CHECKS "assert every index the CPU walk kernel reads" OFF)
if(SPACEMESH_KERNEL_BOUNDS_CHECKS)
  target_compile_definitions(spacemesh_tracer PUBLIC SM_BOUNDS_CHECKS)
  foreach(target avx2 avx512)
    if(TARGET spacemesh_simd_walk_${target})
      target_compile_definitions(spacemesh_simd_walk_${target} PRIVATE SM_BOUNDS_CHECKS)
    endif()
  endforeach()
  target_compile_definitions(spacemesh_walk_kernel INTERFACE SM_BOUNDS_CHECKS)
endif()
