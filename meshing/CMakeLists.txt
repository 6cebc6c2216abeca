# meshing: the space-mesh model, chart domains, embeddings, TetGen and CGAL adapters, checks.
file(GLOB MESHING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(spacemesh_meshing ${MESHING_SOURCES})
add_library(spacemesh::meshing ALIAS spacemesh_meshing)
target_include_directories(spacemesh_meshing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spacemesh_meshing
  PUBLIC spacemesh::util
  PRIVATE spacemesh_warnings spacemesh_tetgen CGAL::CGAL muparser::muparser
          spacemesh_toml_reader Eigen3::Eigen Threads::Threads spacemesh_openmesh)
# The 2D space-meshes are assembled in OpenMesh; GCC 12 reports a false -Wmaybe-uninitialized
# inside OpenMesh's property containers (as in io/src/surface_io.cpp).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/surface_space_2d.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/src/checks_2d.cpp
                              PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
