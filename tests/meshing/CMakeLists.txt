add_executable(meshing_tests spaces_test.cpp checks_test.cpp spec_test.cpp surface_test.cpp
               stored_spec_test.cpp
               tetgen_abort_test.cpp tetgen_budget_test.cpp embedding_checks_test.cpp
               quality_warning_test.cpp
               locality_test.cpp
               space_registry_test.cpp)
target_link_libraries(meshing_tests PRIVATE spacemesh::meshing spacemesh::io spacemesh_warnings
                      GTest::gtest_main)
target_compile_definitions(meshing_tests PRIVATE SPACEMESH_DATA_DIR="${SPACEMESH_DATA_DIR}")
gtest_discover_tests(meshing_tests PROPERTIES LABELS meshing DISCOVERY_TIMEOUT 60)
