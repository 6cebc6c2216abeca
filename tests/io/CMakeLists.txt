add_executable(io_tests vtu_test.cpp atomic_file_test.cpp image_io_test.cpp surface_io_test.cpp
                        scene_file_test.cpp
                        tracer_mesh_test.cpp write_progress_test.cpp)
target_link_libraries(io_tests PRIVATE spacemesh::io spacemesh::meshing spacemesh_warnings
                      GTest::gtest_main)
target_compile_definitions(io_tests PRIVATE
                           SPACEMESH_IO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(io_tests PROPERTIES LABELS io DISCOVERY_TIMEOUT 60)

# An independent reader (meshio, from Debian's python3-meshio) loads what we wrote and finds every
# tet volume positive. Debian's interpreter, not whatever python3 is first on PATH.
find_program(DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_executable(write_smooth_sample write_smooth_sample.cpp)
target_link_libraries(write_smooth_sample PRIVATE spacemesh::io spacemesh::meshing
                      spacemesh_warnings)
if(DEBIAN_PYTHON3)
  add_test(NAME io.meshio_reads_vtu
           COMMAND ${CMAKE_COMMAND} -DSPACEMESH=$<TARGET_FILE:spacemesh> -DPYTHON=${DEBIAN_PYTHON3}
                   -DSMOOTH_SAMPLE=$<TARGET_FILE:write_smooth_sample>
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/independent_reader.py
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/meshio_check
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_independent_reader.cmake)
  set_tests_properties(io.meshio_reads_vtu PROPERTIES LABELS io)
endif()
