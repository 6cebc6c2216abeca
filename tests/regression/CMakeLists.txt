# Regression images: small checker renders of a fixed camera in every built-in space, in both
# geodesic models, compared with the PNGs under references/ (README.md: tolerance and updating).
add_executable(render_regression_test render_regression_test.cpp)
target_link_libraries(render_regression_test PRIVATE spacemesh::tracer spacemesh::io
                      spacemesh::meshing spacemesh_warnings GTest::gtest_main)
target_compile_definitions(render_regression_test PRIVATE
                           SPACEMESH_DATA_DIR="${SPACEMESH_DATA_DIR}"
                           SPACEMESH_REFERENCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/references")
gtest_discover_tests(render_regression_test TEST_PREFIX "regression." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS regression)
