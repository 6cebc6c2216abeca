# The exact geodesic reference on its own: flat space is straight, closed forms hold, quadrature
# and odeint agree to 1e-9, L is conserved, and the geodesics are symmetric and reversible.
add_executable(test_radial_geodesic test_radial_geodesic.cpp)
target_link_libraries(test_radial_geodesic PRIVATE spacemesh::reference spacemesh_warnings
                      GTest::gtest_main)
gtest_discover_tests(test_radial_geodesic DISCOVERY_TIMEOUT 60 PROPERTIES LABELS reference)

# The fidelity study on coarse meshes (seconds): error falls with refinement, OpenCL = CPU.
add_executable(test_fidelity test_fidelity.cpp)
target_link_libraries(test_fidelity PRIVATE spacemesh::bench spacemesh_warnings
                      nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(test_fidelity DISCOVERY_TIMEOUT 60 PROPERTIES LABELS reference TIMEOUT 120)
