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
  add_executable(spacemesh_microbench ${MICRO_SOURCES})
  target_link_libraries(spacemesh_microbench PRIVATE spacemesh::tracer spacemesh::meshing
                        spacemesh_walk_kernel spacemesh_warnings benchmark::benchmark)
  # The lane-group walk's target objects (tracer/src/simd_walk.h) are the tracer library's.
  target_include_directories(spacemesh_microbench PRIVATE ${PROJECT_SOURCE_DIR}/tracer/src)
endif()
