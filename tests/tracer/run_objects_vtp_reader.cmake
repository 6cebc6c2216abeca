# Exports a scene's objects with spacetrace scene-export and reads the .vtp back with a reader
# of the VTK XML format that does not use VTK (read_objects_vtp.py, Python and numpy only).
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${SPACEMESH} generate flat --max-volume 0.05 --quiet -o ${WORK}/flat.vtu
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "spacemesh generate flat failed (${rc})")
endif()
file(WRITE ${WORK}/cube.off "OFF\n8 6 0\n"
     "-0.5 -0.5 -0.5\n0.5 -0.5 -0.5\n0.5 0.5 -0.5\n-0.5 0.5 -0.5\n"
     "-0.5 -0.5 0.5\n0.5 -0.5 0.5\n0.5 0.5 0.5\n-0.5 0.5 0.5\n"
     "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n")
file(WRITE ${WORK}/scene.toml "[space]\nmesh = \"flat.vtu\"\n\n"
     "[[objects]]\nname = \"crate\"\nshape = \"box\"\nmin = [-0.6, -0.5, -0.4]\n"
     "max = [-0.2, -0.1, 0.3]\ncolor = [1.0, 0.0, 0.0]\n\n"
     "[[objects]]\nname = \"ball\"\nshape = \"sphere\"\ncenter = [0.3, 0.2, -0.1]\n"
     "radius = 0.25\ncolor = [0.0, 1.0, 0.0]\n\n"
     "[[objects]]\nname = \"cube\"\nshape = \"mesh\"\nfile = \"cube.off\"\n"
     "center = [0.1, -0.5, 0.5]\nscale = 0.4\n")
execute_process(COMMAND ${SPACETRACE} scene-export ${WORK}/scene.toml -o ${WORK}/objects.vtp
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "spacetrace scene-export failed (${rc})")
endif()
execute_process(COMMAND ${PYTHON} ${SCRIPT} ${WORK}/objects.vtp OUTPUT_VARIABLE out
                RESULT_VARIABLE rc)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the independent reader rejected objects.vtp (${rc})")
endif()
