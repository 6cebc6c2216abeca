# The exact reference for spherically symmetric spaces (quadrature) and its ODE twin (odeint),
# against which the mesh tracer's fidelity is measured. Boost stays out of the public header.
file(GLOB REFERENCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(spacemesh_reference ${REFERENCE_SOURCES})
add_library(spacemesh::reference ALIAS spacemesh_reference)
target_include_directories(spacemesh_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spacemesh_reference PUBLIC spacemesh::util PRIVATE spacemesh_warnings Eigen3::Eigen Boost::headers)
