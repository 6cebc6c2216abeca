# The exact geodesic reference on its own: flat space is straight, closed forms hold, quadrature
# and odeint agree to 1e-9, L is conserved, and the geodesics are symmetric and reversible.
add_executable(radial_geodesic_test radial_geodesic_test.cpp)
target_link_libraries(radial_geodesic_test PRIVATE spacemesh::reference spacemesh_warnings
                      GTest::gtest_main)
gtest_discover_tests(radial_geodesic_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS reference)

# The isotropic chart map of the black hole: inverse, derivative of its point map, isometry.
add_executable(chart_map_test chart_map_test.cpp)
target_link_libraries(chart_map_test PRIVATE spacemesh::reference spacemesh_warnings
                      GTest::gtest_main)
gtest_discover_tests(chart_map_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS reference)

# The connection model on blackhole-isotropic against the areal exact reference through the chart
# map, on 48 rays (mid-shell and near-horizon).
add_executable(isotropic_blackhole_test isotropic_blackhole_test.cpp)
target_link_libraries(isotropic_blackhole_test PRIVATE spacemesh::bench spacemesh::reference spacemesh_warnings
                      GTest::gtest_main)
gtest_discover_tests(isotropic_blackhole_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS reference)

# The fidelity study on coarse meshes (seconds): error falls with refinement, OpenCL = CPU.
add_executable(fidelity_test fidelity_test.cpp)
target_link_libraries(fidelity_test PRIVATE spacemesh::bench spacemesh_warnings
                      nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(fidelity_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS reference TIMEOUT 120)

# The flat | smooth | exact figure (bench figure) on small views: exact in flat space, the smooth
# model closer to exact than the flat walk in the black hole.
add_executable(figure_test figure_test.cpp)
target_link_libraries(figure_test PRIVATE spacemesh::bench spacemesh::io spacemesh_warnings
                      nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(figure_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS reference)

# The closed-form rows (bench closed-forms) on one coarse mesh per space: hyperbolic distances,
# great circles of S^3, straight lines in the 3-torus.
add_executable(closed_forms_test closed_forms_test.cpp)
target_link_libraries(closed_forms_test PRIVATE spacemesh::bench spacemesh_warnings
                      nlohmann_json::nlohmann_json GTest::gtest_main Boost::headers)
gtest_discover_tests(closed_forms_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS reference)
