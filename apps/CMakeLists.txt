# Thin command-line tools over the libraries.
add_executable(spacemesh spacemesh_main.cpp)
target_link_libraries(spacemesh PRIVATE spacemesh::meshing spacemesh::io spacemesh::tracer
                      spacemesh_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(spacetrace spacetrace_main.cpp)
target_link_libraries(spacetrace PRIVATE spacemesh::tracer spacemesh::bench spacemesh::io spacemesh::meshing
                      spacemesh_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
