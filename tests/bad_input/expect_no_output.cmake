# One row of the bad-input matrix. Before CMD runs, KEEP (an output path of CMD) is filled with a
# known text; tests/cli/expect.cmake then runs CMD and checks its exit code, its output against
# OUTPUT and that ABSENT does not exist. Afterwards KEEP must hold the same text (a failed run
# never clobbers an existing output) and no temporary file of the atomic writer may be left
# beside it (a failed run never leaves half a file).
set(sentinel "an existing output, which a failed run must not touch\n")
if(DEFINED KEEP)
  file(WRITE ${KEEP} "${sentinel}")
endif()
include(${CLI_EXPECT})
if(DEFINED KEEP)
  file(READ ${KEEP} after)
  if(NOT after STREQUAL sentinel)
    message(FATAL_ERROR "${KEEP} was overwritten by a run that failed")
  endif()
  get_filename_component(dir ${KEEP} DIRECTORY)
  get_filename_component(stem ${KEEP} NAME_WE)
  file(GLOB leftovers "${dir}/.${stem}.tmp-*")
  if(leftovers)
    message(FATAL_ERROR "temporary files left behind: ${leftovers}")
  endif()
endif()
