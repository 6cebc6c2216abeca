# util: what every layer shares and nothing else: errors with their kinds, the parallel loop,
# memory limits, small vectors, number parsing and formatting, timing.
file(GLOB UTIL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(spacemesh_util ${UTIL_SOURCES})
add_library(spacemesh::util ALIAS spacemesh_util)
target_include_directories(spacemesh_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spacemesh_util PUBLIC Threads::Threads PRIVATE spacemesh_warnings)

# The toml++ corner: strict reading of the TOML file formats (specs, scenes, camera paths). Its
# header includes toml++, so it is linked privately and included from .cpp files only.
add_library(spacemesh_toml_reader toml/src/strict_toml_reader.cpp)
target_include_directories(spacemesh_toml_reader PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/toml/include)
target_link_libraries(spacemesh_toml_reader PUBLIC spacemesh_util tomlplusplus::tomlplusplus
                      PRIVATE spacemesh_warnings)
