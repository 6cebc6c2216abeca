# io: every file format: VTK XML readers/writers, OpenMesh surface import, PNG/JPEG and OpenEXR
# images, the .bases file, atomic output files, scene files.
file(GLOB IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# Images are read with libpng's and libjpeg's own error reporting (VTK's PNG reader crashes on a
# truncated file); VTK still encodes the images written.
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
add_library(spacemesh_io ${IO_SOURCES})
add_library(spacemesh::io ALIAS spacemesh_io)
target_include_directories(spacemesh_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spacemesh_io
  PUBLIC spacemesh::meshing
  PRIVATE spacemesh_warnings spacemesh_openmesh ${VTK_LIBRARIES} nlohmann_json::nlohmann_json
          spacemesh_toml_reader
          OpenEXR::OpenEXR PNG::PNG JPEG::JPEG)
vtk_module_autoinit(TARGETS spacemesh_io MODULES ${VTK_LIBRARIES})
# GCC 12 reports a false -Wmaybe-uninitialized inside OpenMesh's PropertyT<Vec3d>::push_back,
# inlined into this file; the code is OpenMesh's, so the warning is silenced for this file only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/surface_io.cpp
                              PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
