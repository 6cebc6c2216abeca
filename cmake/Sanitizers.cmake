# Sanitizer and fuzzing builds, for every target of this project (third-party libraries are the
# system's and stay uninstrumented).
#   -DSPACEMESH_SANITIZE="address;undefined"  ASan + UBSan; any UB report aborts the process, so a
#                                             test that triggers one fails instead of passing.
#   -DSPACEMESH_FUZZ=ON                       clang only: libFuzzer coverage instrumentation on all
#                                             code and the fuzz targets of tests/fuzz.
# A fuzz build dir builds only the fuzz targets (tests/fuzz); .ci/run runs the whole suite in a
# separate gcc build with SPACEMESH_SANITIZE.
set(SPACEMESH_SANITIZE "" CACHE STRING "sanitizers for every target, e.g. address;undefined")
option(SPACEMESH_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)

if(SPACEMESH_SANITIZE)
  list(JOIN SPACEMESH_SANITIZE "," spacemesh_sanitizers)
  add_compile_options(-fsanitize=${spacemesh_sanitizers} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${spacemesh_sanitizers})
  # Line tables give reports file:line stack frames at a fraction of -g's build time.
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_compile_options(-gline-tables-only)
  else()
    add_compile_options(-g1)
  endif()
endif()

if(SPACEMESH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SPACEMESH_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage counters everywhere; only the fuzz executables link libFuzzer's main (tests/fuzz).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
