# The app-side libraries hold all command-line code (options, flag-named messages, progress and
# report printing, the subcommands as calls); the mains parse, call and map errors to exit codes.
# CLI11 is private to them: no public header includes it.

# What spacemesh needs: meshing and io only. It writes .bases through meshing's pack_bases and
# io's writer, so neither it nor this library links the tracer or OpenCL.
add_library(spacemesh_app_mesh lib/src/exit_codes.cpp lib/src/mesh_commands.cpp
            lib/src/spacemesh_cli.cpp)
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
            lib/src/scene_support.cpp)
add_library(spacemesh::app ALIAS spacemesh_app)
# spacetrace --version prints the project version.
set_property(SOURCE lib/src/spacetrace_cli.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             SPACEMESH_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(spacemesh_app
  PUBLIC spacemesh_app_mesh spacemesh::tracer spacemesh::bench
  PRIVATE spacemesh_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(spacemesh spacemesh_main.cpp)
target_link_libraries(spacemesh PRIVATE spacemesh_app_mesh spacemesh_warnings)

add_executable(spacetrace spacetrace_main.cpp)
target_link_libraries(spacetrace PRIVATE spacemesh::app spacemesh_warnings)
