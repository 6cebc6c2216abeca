# The viewer's logic without a window (motion, scripts, progressive refinement, re-meshing, the
# render worker): no GL in it, so it builds and is tested everywhere; apps/ adds the window.
add_library(spacemesh_viewer src/motion.cpp src/script.cpp src/refinement.cpp src/viewer.cpp)
add_library(spacemesh::viewer ALIAS spacemesh_viewer)
target_include_directories(spacemesh_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(spacemesh_viewer
  PUBLIC spacemesh::tracer spacemesh::io spacemesh::meshing spacemesh::util Threads::Threads
  # The camera-path file (apps/lib camera_path_file.h), the format `spacetrace animate --path`
  # reads: the recorder writes it through the same code.
         spacemesh::app
  PRIVATE spacemesh_warnings)
