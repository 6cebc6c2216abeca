# Tracer tests: host-compiled kernel unit tests, flat-space exactness, OpenCL vs CPU, black hole
# symmetry and lensing, render geometry, the .bases file, and spacetrace CLI behaviour.

function(spacemesh_tracer_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE spacemesh::tracer spacemesh::io spacemesh::meshing
                        spacemesh_walk_kernel spacemesh_warnings Eigen3::Eigen GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SPACEMESH_DATA_DIR="${SPACEMESH_DATA_DIR}"
                             SPACEMESH_KERNEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}/tracer/kernels"
                             SPACEMESH_TEST_OPENCL_BUILT=$<BOOL:${SPACEMESH_OPENCL}>)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS tracer)
endfunction()

spacemesh_tracer_test(walk_kernel_test)
spacemesh_tracer_test(flat_space_test)
spacemesh_tracer_test(bases_file_test)
# A committed version-1 file (written before the smooth data), to prove old files still load.
target_compile_definitions(bases_file_test PRIVATE
                           SPACEMESH_VERSION1_BASES="${CMAKE_CURRENT_SOURCE_DIR}/data/version1_flat_tiny.bases")
# The OpenCL walker against the CPU reference, only where it is built.
if(SPACEMESH_OPENCL)
  spacemesh_tracer_test(opencl_test)
endif()
spacemesh_tracer_test(backends_test)
spacemesh_tracer_test(blackhole_test)
spacemesh_tracer_test(compact_walk_test)
spacemesh_tracer_test(lanes_walk_test)
spacemesh_tracer_test(render_test)
spacemesh_tracer_test(walk_bounds_test)
spacemesh_tracer_test(smooth_walk_test)
spacemesh_tracer_test(smooth_quadratic_test)
target_link_libraries(smooth_quadratic_test PRIVATE spacemesh::reference)
spacemesh_tracer_test(navigation_test)
spacemesh_tracer_test(camera_projection_test)
spacemesh_tracer_test(objects_test)
spacemesh_tracer_test(object_patterns_test)
spacemesh_tracer_test(local_objects_test)
spacemesh_tracer_test(periodic_test)
spacemesh_tracer_test(twisted_gluing_test)
spacemesh_tracer_test(spherical_space_test)
spacemesh_tracer_test(ellis_space_test)
spacemesh_tracer_test(kerr_slice_test)
target_link_libraries(kerr_slice_test PRIVATE spacemesh::reference)
spacemesh_tracer_test(connection_test)

# The spacetrace executable end to end (JSON parsed, files written, exit codes 0/1/2).
add_executable(spacetrace_cli_test spacetrace_cli_test.cpp)
target_link_libraries(spacetrace_cli_test PRIVATE spacemesh::tracer spacemesh::io spacemesh::meshing
                      spacemesh::reference
                      spacemesh_warnings nlohmann_json::nlohmann_json OpenEXR::OpenEXR
                      GTest::gtest_main)
target_compile_definitions(spacetrace_cli_test PRIVATE SPACETRACE="$<TARGET_FILE:spacetrace>"
                           SPACEMESH_VERSION1_BASES="${CMAKE_CURRENT_SOURCE_DIR}/data/version1_flat_tiny.bases"
                           SPACEMESH_TEST_OPENCL_BUILT=$<BOOL:${SPACEMESH_OPENCL}>
                           SPACEMESH_TEST_PROJECT_VERSION="${PROJECT_VERSION}")
add_dependencies(spacetrace_cli_test spacetrace)
gtest_discover_tests(spacetrace_cli_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "tracer;cli")

# spacetrace render and ray with --scene files.
add_executable(spacetrace_scene_test spacetrace_scene_test.cpp)
target_link_libraries(spacetrace_scene_test PRIVATE spacemesh::io spacemesh::meshing
                      spacemesh_warnings nlohmann_json::nlohmann_json OpenEXR::OpenEXR
                      VTK::IOXML VTK::CommonDataModel GTest::gtest_main)
target_compile_definitions(spacetrace_scene_test PRIVATE SPACETRACE="$<TARGET_FILE:spacetrace>")
add_dependencies(spacetrace_scene_test spacetrace)
gtest_discover_tests(spacetrace_scene_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "tracer;cli")

# spacetrace fly and animate end to end.
add_executable(spacetrace_fly_test spacetrace_fly_test.cpp)
target_link_libraries(spacetrace_fly_test PRIVATE spacemesh::io spacemesh::meshing spacemesh_warnings
                      nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(spacetrace_fly_test PRIVATE SPACETRACE="$<TARGET_FILE:spacetrace>"
                           SPACEMESH_VERSION1_BASES="${CMAKE_CURRENT_SOURCE_DIR}/data/version1_flat_tiny.bases")
add_dependencies(spacetrace_fly_test spacetrace)
gtest_discover_tests(spacetrace_fly_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "tracer;cli")

# Plain ctest checks of the binary itself.
add_test(NAME spacetrace_help_states_the_physics COMMAND spacetrace --help)
set_tests_properties(spacetrace_help_states_the_physics PROPERTIES
                     PASS_REGULAR_EXPRESSION "not light in spacetime" LABELS "tracer;cli")
add_test(NAME spacetrace_without_subcommand_is_a_usage_error COMMAND spacetrace)
set_tests_properties(spacetrace_without_subcommand_is_a_usage_error PROPERTIES WILL_FAIL TRUE
                     LABELS "tracer;cli")

# Camera paths: keyframe interpolation (tracer) and the TOML file (app library).
add_executable(camera_path_test camera_path_test.cpp)
target_link_libraries(camera_path_test PRIVATE spacemesh::app spacemesh_warnings GTest::gtest_main)
target_compile_definitions(camera_path_test PRIVATE SPACEMESH_DATA_DIR="${SPACEMESH_DATA_DIR}")
gtest_discover_tests(camera_path_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS tracer)
spacemesh_tracer_test(metric_space_test)

# scene-export's .vtp read back by a reader of the VTK XML format written without VTK (meshio
# reads no .vtp): counts, names, colours, each object's points on its shape, the embedding.
find_program(DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(DEBIAN_PYTHON3)
  add_test(NAME tracer.scene_export_read_without_vtk
           COMMAND ${CMAKE_COMMAND} -DSPACEMESH=$<TARGET_FILE:spacemesh>
                   -DSPACETRACE=$<TARGET_FILE:spacetrace> -DPYTHON=${DEBIAN_PYTHON3}
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/read_objects_vtp.py
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/objects_vtp_check
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_objects_vtp_reader.cmake)
  set_tests_properties(tracer.scene_export_read_without_vtk PROPERTIES LABELS "tracer;cli")
endif()
