# Every third-party dependency is found here, once, and wrapped in an IMPORTED target that only
# the adapter corner of one library links privately.
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(OpenMesh REQUIRED CONFIG)  # CONFIG: CGAL ships a FindOpenMesh that misses Debian paths
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOImage)
if(SPACEMESH_OPENCL)
  find_package(OpenCL REQUIRED)
endif()
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(muparser REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(OpenEXR REQUIRED)  # --hits files (Debian: libopenexr-dev)

# TetGen (Debian's libtet1.5-dev) ships no CMake config: a header and libtet.so.
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY NAMES tet REQUIRED)
add_library(spacemesh_tetgen INTERFACE)
target_include_directories(spacemesh_tetgen SYSTEM INTERFACE ${TETGEN_INCLUDE_DIR})
target_link_libraries(spacemesh_tetgen INTERFACE ${TETGEN_LIBRARY})
# Debian builds libtet with TETLIBRARY; the header needs it too for the library entry points.
target_compile_definitions(spacemesh_tetgen INTERFACE TETLIBRARY)

add_library(spacemesh_openmesh INTERFACE)
if(TARGET OpenMeshCore)
  target_link_libraries(spacemesh_openmesh INTERFACE OpenMeshCore)
else()
  target_include_directories(spacemesh_openmesh SYSTEM INTERFACE ${OPENMESH_INCLUDE_DIRS})
  target_link_libraries(spacemesh_openmesh INTERFACE ${OPENMESH_LIBRARIES})
endif()
