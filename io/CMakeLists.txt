# io: VTK XML readers/writers, OpenMesh surface import, images, atomic output files.
file(GLOB IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(spacemesh_io ${IO_SOURCES})
add_library(spacemesh::io ALIAS spacemesh_io)
target_include_directories(spacemesh_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spacemesh_io
  PUBLIC spacemesh::meshing
  PRIVATE spacemesh_warnings spacemesh_openmesh ${VTK_LIBRARIES} nlohmann_json::nlohmann_json)
vtk_module_autoinit(TARGETS spacemesh_io MODULES ${VTK_LIBRARIES})
