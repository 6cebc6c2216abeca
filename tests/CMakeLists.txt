find_package(GTest REQUIRED)
include(GoogleTest)

# One folder per part of the pipeline; each adds its own gtest executables and CLI tests.
set(SPACEMESH_DATA_DIR ${PROJECT_SOURCE_DIR}/data)
# A plain list, not a cache variable: a cached list outlives new parts in old build folders and
# silently drops their tests from the README's test command.
set(parts meshing io tracer extrude cli bad_input fuzz reference regression viewer twod)
# A fuzz build (SPACEMESH_FUZZ, clang) builds the fuzz targets only: `--target fuzz_targets`.
if(SPACEMESH_FUZZ)
  set(parts fuzz)
endif()
foreach(part ${parts})
  add_subdirectory(${part})
endforeach()
