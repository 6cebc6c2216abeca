# The viewer: its logic (viewer/, no window) everywhere; spaceview itself under Xvfb where it is
# built and xvfb-run is installed.
add_executable(viewer_test viewer_test.cpp)
target_link_libraries(viewer_test PRIVATE spacemesh::viewer spacemesh_warnings GTest::gtest_main)
target_compile_definitions(viewer_test PRIVATE SPACEMESH_DATA_DIR="${SPACEMESH_DATA_DIR}")
gtest_discover_tests(viewer_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS viewer)

# The spaceview executable, where it is built: headless behaviour everywhere, the window under
# Xvfb only where xvfb-run is installed.
if(SPACEMESH_SPACEVIEW)
  foreach(name spaceview_cli_test spaceview_xvfb_test)
    if(name STREQUAL "spaceview_xvfb_test")
      find_program(SPACEMESH_XVFB_RUN xvfb-run)
      if(NOT SPACEMESH_XVFB_RUN)
        message(STATUS "spaceview: xvfb-run not found, the window tests are not registered "
                       "(Debian: apt-get install xvfb xauth)")
        continue()
      endif()
    endif()
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE spacemesh::io spacemesh_warnings
                          nlohmann_json::nlohmann_json GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE SPACEVIEW="$<TARGET_FILE:spaceview>"
                               SPACETRACE="$<TARGET_FILE:spacetrace>"
                               SPACEMESH="$<TARGET_FILE:spacemesh>"
                               XVFB_RUN="${SPACEMESH_XVFB_RUN}")
    add_dependencies(${name} spaceview spacetrace spacemesh)
    # xvfb-run -a picks a free display by looking, so two started at once can pick the same one.
    if(name STREQUAL "spaceview_xvfb_test")
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS viewer
                           RESOURCE_LOCK xvfb)
    else()
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS viewer)
    endif()
  endforeach()
endif()
