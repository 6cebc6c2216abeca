# The fidelity study and the speed benchmark (issue 5), as a library that `spacetrace bench`
# calls, and Google Benchmark micro-benchmarks of the walk kernel's pieces.
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(spacemesh_bench ${BENCH_SOURCES})
add_library(spacemesh::bench ALIAS spacemesh_bench)
target_include_directories(spacemesh_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spacemesh_bench
  PUBLIC spacemesh::tracer spacemesh::meshing
  PRIVATE spacemesh::reference spacemesh::io spacemesh_warnings
          nlohmann_json::nlohmann_json Threads::Threads Boost::headers)

if(SPACEMESH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB MICRO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/micro/*.cpp)
  # lanes_target.cpp is built once per SIMD target below, not with the project's flags.
  list(REMOVE_ITEM MICRO_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/micro/lanes_target.cpp)
  add_executable(spacemesh_microbench ${MICRO_SOURCES})
  target_link_libraries(spacemesh_microbench PRIVATE spacemesh::tracer spacemesh::meshing
                        spacemesh_walk_kernel spacemesh_warnings benchmark::benchmark)
  # The lane-group walk against the scalar walk at an explicit SIMD target (the BM_Lanes*Avx*
  # rows), each target in an object of its own so that no other code takes its instructions;
  # no contraction into fused multiply-adds, so that the hits stay the scalar walk's bit for bit.
  # The benchmark runs a target's rows only on a CPU that has it.
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    set(SPACEMESH_LANES_FLAGS_avx2 -mavx2 -mfma)
    set(SPACEMESH_LANES_FLAGS_avx512 -mavx512f -mavx512vl -mavx512dq -mfma
        -mprefer-vector-width=512)
    foreach(target avx2 avx512)
      add_library(spacemesh_lanes_${target} OBJECT micro/lanes_target.cpp)
      target_compile_definitions(spacemesh_lanes_${target} PRIVATE
                                 SPACEMESH_LANES_ENTRY=walk_${target}
                                 SPACEMESH_LANES_NAMESPACE=lanes_${target})
      target_compile_options(spacemesh_lanes_${target} PRIVATE ${SPACEMESH_LANES_FLAGS_${target}}
                             -ffp-contract=off)
      target_link_libraries(spacemesh_lanes_${target} PRIVATE spacemesh_walk_kernel
                            spacemesh_warnings)
      target_sources(spacemesh_microbench PRIVATE $<TARGET_OBJECTS:spacemesh_lanes_${target}>)
    endforeach()
    target_compile_definitions(spacemesh_microbench PRIVATE SPACEMESH_LANES_TARGETS=1)
  endif()
endif()
