# Extrusion modelling: prism splits, the half-face model, and the recipes end to end.
add_executable(extrude_tests
  prism_split_test.cpp
  extrude_model_test.cpp
  extrude_recipes_test.cpp)
target_link_libraries(extrude_tests PRIVATE spacemesh::meshing spacemesh_warnings GTest::gtest_main)
target_compile_definitions(extrude_tests PRIVATE SPACEMESH_DATA_DIR="${SPACEMESH_DATA_DIR}")
gtest_discover_tests(extrude_tests TEST_PREFIX "extrude." DISCOVERY_TIMEOUT 60)

# The tracer walking the recipes.
add_executable(extrude_tracer_tests extrude_tracer_test.cpp)
target_link_libraries(extrude_tracer_tests
  PRIVATE spacemesh::tracer spacemesh::meshing spacemesh_warnings GTest::gtest_main)
gtest_discover_tests(extrude_tracer_tests TEST_PREFIX "extrude." DISCOVERY_TIMEOUT 60)

# The extruded black hole against the TetGen one and against the exact geodesic reference.
add_executable(extrude_vs_tetgen_tests extrude_vs_tetgen_test.cpp)
target_link_libraries(extrude_vs_tetgen_tests
  PRIVATE spacemesh::tracer spacemesh::meshing spacemesh::reference spacemesh_warnings
          GTest::gtest_main)
gtest_discover_tests(extrude_vs_tetgen_tests TEST_PREFIX "extrude." DISCOVERY_TIMEOUT 60)

# The recipes through the command line: generate (which checks), then check the written file.
foreach(recipe blackhole-extruded wormhole-extruded cubic-wormhole hypercone-extruded)
  add_test(NAME extrude_cli_generate_${recipe}
           COMMAND sh -c "\"$1\" generate --spec \"$2\" -o \"$3\" --quiet && \"$1\" check \"$3\""
                   sh $<TARGET_FILE:spacemesh> ${SPACEMESH_DATA_DIR}/spaces/${recipe}.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/${recipe}.vtu)
  add_test(NAME extrude_cli_flags_${recipe}
           COMMAND sh -c "\"$1\" generate $2 --steps 3 --spacing quadratic --subdivisions 1 -o \"$3\" --quiet && \"$1\" check \"$3\""
                   sh $<TARGET_FILE:spacemesh> ${recipe}
                   ${CMAKE_CURRENT_BINARY_DIR}/${recipe}-flags.vtu)
endforeach()
