# util: what every layer shares and nothing else: errors with their kinds, the parallel loop,
# memory limits, small vectors, number parsing and formatting, timing.
file(GLOB UTIL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(spacemesh_util ${UTIL_SOURCES})
add_library(spacemesh::util ALIAS spacemesh_util)
target_include_directories(spacemesh_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spacemesh_util PUBLIC Threads::Threads PRIVATE spacemesh_warnings)
