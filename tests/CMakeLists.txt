find_package(GTest REQUIRED)
include(GoogleTest)

# One folder per part of the pipeline; each adds its own gtest executables and CLI tests.
set(SPACEMESH_DATA_DIR ${PROJECT_SOURCE_DIR}/data)
set(SPACEMESH_TEST_PARTS meshing io tracer extrude cli CACHE STRING "test folders to build")
foreach(part ${SPACEMESH_TEST_PARTS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
