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
      # In a sanitizer build, spaceview's window runs on Mesa's GL driver, which is unloaded before
      # LeakSanitizer reports at exit, so its allocations show up from an "<unknown module>" that
      # no suppression can name. The window tests run there without leak detection (ASan and UBSan
      # stay on); the viewer library's own logic is leak-checked in viewer_test.
      set(window_environment "")
      if(SPACEMESH_SANITIZE)
        set(window_environment ENVIRONMENT
            "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:strict_string_checks=1")
      endif()
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS viewer
                           RESOURCE_LOCK xvfb ${window_environment})
    else()
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS viewer)
    endif()
  endforeach()
endif()
