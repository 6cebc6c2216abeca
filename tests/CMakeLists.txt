find_package(GTest REQUIRED)
include(GoogleTest)

# One folder per part of the pipeline; each adds its own gtest executables and CLI tests.
set(SPACEMESH_DATA_DIR ${PROJECT_SOURCE_DIR}/data)
set(SPACEMESH_TEST_PARTS meshing io tracer extrude cli bad_input fuzz reference CACHE STRING "test folders to build")
# A build dir configured before bad_input and fuzz existed keeps the old default in its cache;
# move exactly that old default forward, so the README's test command runs every part.
if(SPACEMESH_TEST_PARTS STREQUAL "meshing;io;tracer;extrude;cli")
  set(SPACEMESH_TEST_PARTS meshing io tracer extrude cli bad_input fuzz reference CACHE STRING
      "test folders to build" FORCE)
endif()
# A fuzz build (SPACEMESH_FUZZ, clang) builds the fuzz targets only: `--target fuzz_targets`.
set(parts ${SPACEMESH_TEST_PARTS})
if(SPACEMESH_FUZZ)
  set(parts fuzz)
endif()
foreach(part ${parts})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
