# The app-side libraries hold all command-line code (options, flag-named messages, progress and
# report printing, the subcommands as calls); the mains parse, call and map errors to exit codes.
# CLI11 is private to them: no public header includes it.

# What spacemesh needs: meshing and io only. It writes .bases through meshing's pack_bases and
# io's writer, so neither it nor this library links the tracer or OpenCL.
add_library(spacemesh_app_mesh lib/src/exit_codes.cpp lib/src/mesh_commands.cpp lib/src/stage_reporter.cpp
            lib/src/spacemesh_cli.cpp lib/src/mesh_2d_commands.cpp)
target_include_directories(spacemesh_app_mesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib/include)
target_link_libraries(spacemesh_app_mesh
  PUBLIC spacemesh::io spacemesh::meshing spacemesh::util
  PRIVATE spacemesh_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
# For --version.
set_source_files_properties(lib/src/spacemesh_cli.cpp PROPERTIES COMPILE_DEFINITIONS
                            SPACEMESH_VERSION="${PROJECT_VERSION}")

# What spacetrace adds: the tracer and the bench.
add_library(spacemesh_app lib/src/options.cpp lib/src/trace_commands.cpp
            lib/src/spacetrace_cli.cpp lib/src/fly_command.cpp lib/src/trace_support.cpp
            lib/src/camera_path_file.cpp lib/src/trace_2d_commands.cpp lib/src/scene_support.cpp
            lib/src/scene_export_command.cpp)
add_library(spacemesh::app ALIAS spacemesh_app)
# spacetrace --version prints the project version.
set_property(SOURCE lib/src/spacetrace_cli.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             SPACEMESH_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(spacemesh_app
  PUBLIC spacemesh_app_mesh spacemesh::tracer spacemesh::bench
  PRIVATE spacemesh_warnings CLI11::CLI11 nlohmann_json::nlohmann_json spacemesh_toml_reader)

add_executable(spacemesh spacemesh_main.cpp)
target_link_libraries(spacemesh PRIVATE spacemesh_app_mesh spacemesh_warnings)

add_executable(spacetrace spacetrace_main.cpp)
target_link_libraries(spacetrace PRIVATE spacemesh::app spacemesh_warnings)

# spaceview, the desktop viewer: built only where GLFW 3 and Dear ImGui (with its GLFW and
# OpenGL 3 backends) are installed (Debian: libglfw3-dev libimgui-dev; scripts/install_deps.sh).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(SPACEMESH_GLFW IMPORTED_TARGET QUIET glfw3)
  pkg_check_modules(SPACEMESH_IMGUI IMPORTED_TARGET QUIET imgui)
endif()
find_package(OpenGL QUIET)
if(SPACEMESH_GLFW_FOUND AND SPACEMESH_IMGUI_FOUND AND OpenGL_FOUND)
  set(SPACEMESH_SPACEVIEW ON CACHE INTERNAL "spaceview is built")
  add_library(spacemesh_app_view lib/src/spaceview_cli.cpp)
  target_link_libraries(spacemesh_app_view
    PUBLIC spacemesh::app spacemesh::viewer
    PRIVATE spacemesh_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
  add_executable(spaceview spaceview_main.cpp)
  target_link_libraries(spaceview PRIVATE spacemesh_app_view PkgConfig::SPACEMESH_IMGUI
                        PkgConfig::SPACEMESH_GLFW OpenGL::GL ${CMAKE_DL_LIBS} CLI11::CLI11
                        spacemesh_warnings)
  message(STATUS "spaceview: building the viewer (GLFW ${SPACEMESH_GLFW_VERSION}, "
                 "Dear ImGui ${SPACEMESH_IMGUI_VERSION})")
else()
  set(SPACEMESH_SPACEVIEW OFF CACHE INTERNAL "spaceview is built")
  message(STATUS "spaceview: NOT building the viewer: it needs GLFW 3, Dear ImGui and OpenGL "
                 "(Debian: apt-get install libglfw3-dev libimgui-dev libgl-dev; "
                 "scripts/install_deps.sh installs them)")
endif()
