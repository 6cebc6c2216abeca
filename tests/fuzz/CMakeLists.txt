# Fuzz targets for every loader of untrusted input (issue 6). With SPACEMESH_FUZZ=ON (clang) they
# are libFuzzer executables; .ci/run runs each for a bounded time, seeded from corpus/<target>.
# Otherwise they link a replay main, and in both cases ctest replays the seed corpus once, so the
# ordinary suite catches a regression on any input that was ever interesting.
#
# crashes/<target>/ holds reproducers of findings in code this folder cannot fix (see
# docs/errors.md); they are not replayed here until the fix lands and they move to corpus/.
set(FUZZ_TARGETS bases_file vtu spec surface rays image camera_path scene vtu2d bases2d)

foreach(target ${FUZZ_TARGETS})
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE spacemesh::tracer spacemesh::io spacemesh::meshing
                        spacemesh_warnings)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  if(SPACEMESH_FUZZ)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    # -runs=0: execute every corpus input once, then stop.
    add_test(NAME fuzz.${target}.corpus COMMAND fuzz_${target} -runs=0 ${corpus})
  else()
    target_sources(fuzz_${target} PRIVATE fuzz_replay_main.cpp)
    add_test(NAME fuzz.${target}.corpus COMMAND fuzz_${target} ${corpus})
  endif()
  # Under ASan, an allocation beyond the address space (a corrupt count in the corpus) fails as it
  # does in a release build instead of aborting; see tests/fuzz/lsan.supp for the leak list.
  set_tests_properties(fuzz.${target}.corpus PROPERTIES LABELS fuzz ENVIRONMENT
      "ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endforeach()
# The ray-file target drives spacetrace's ray command (the app library) against a fixed box mesh
# from the .bases corpus.
target_link_libraries(fuzz_rays PRIVATE spacemesh::app)
target_compile_definitions(fuzz_rays PRIVATE
                           SPACEMESH_FUZZ_BOX="${CMAKE_CURRENT_SOURCE_DIR}/corpus/bases_file/flat_tiny.bases")
# The camera path parser lives in the app library too.
target_link_libraries(fuzz_camera_path PRIVATE spacemesh::app)
list(TRANSFORM FUZZ_TARGETS PREPEND fuzz_ OUTPUT_VARIABLE fuzz_executables)
add_custom_target(fuzz_targets DEPENDS ${fuzz_executables})
