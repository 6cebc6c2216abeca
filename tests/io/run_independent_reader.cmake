# Generates meshes with the CLI, then lets meshio read them back.
file(MAKE_DIRECTORY ${WORK})
foreach(args "blackhole;--max-edge;3" "wormhole;--max-edge;3" "flat;--max-volume;0.05")
  list(GET args 0 space)
  execute_process(COMMAND ${SPACEMESH} generate ${args} --quiet -o ${WORK}/${space}.vtu
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "spacemesh generate ${space} failed (${rc})")
  endif()
  execute_process(COMMAND ${PYTHON} ${SCRIPT} ${WORK}/${space}.vtu RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "meshio rejected ${space}.vtu (${rc})")
  endif()
endforeach()
