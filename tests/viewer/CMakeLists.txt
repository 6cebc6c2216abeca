# The viewer: its logic (viewer/, no window) everywhere; spaceview itself under Xvfb where it is
# built and xvfb-run is installed.
add_executable(viewer_test viewer_test.cpp)
target_link_libraries(viewer_test PRIVATE spacemesh::viewer spacemesh_warnings GTest::gtest_main)
target_compile_definitions(viewer_test PRIVATE SPACEMESH_DATA_DIR="${SPACEMESH_DATA_DIR}")
gtest_discover_tests(viewer_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS viewer)
