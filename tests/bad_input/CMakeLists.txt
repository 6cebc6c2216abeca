# The matrix of bad inputs (issue 6; docs/errors.md lists every row with the tests that cover it).
# Each row runs one of the CLIs on one malformed input and asserts the exit code (1 invalid input,
# 2 usage), that the message names the file, field or value, and that the run wrote nothing: its
# output path holds an older file that must survive untouched (KEEP) and no temporary file may be
# left beside it. Hand-made inputs live in data/; make_bad_inputs generates the binary ones
# (.bases edits, a truncated and a NaN .vtu) into the build tree.
set(SM $<TARGET_FILE:spacemesh>)
set(ST $<TARGET_FILE:spacetrace>)
set(D ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(W ${CMAKE_CURRENT_BINARY_DIR}/work)
set(SURFACES ${PROJECT_SOURCE_DIR}/data/surfaces)
file(MAKE_DIRECTORY ${W})

function(bad_input_test name rc)
  cmake_parse_arguments(T "" "OUTPUT;ABSENT;KEEP;PRESENT;FORBID" "CMD" ${ARGN})
  set(defs -DRC=${rc} -DCLI_EXPECT=${PROJECT_SOURCE_DIR}/tests/cli/expect.cmake)
  foreach(key OUTPUT ABSENT KEEP PRESENT FORBID)
    if(DEFINED T_${key})
      list(APPEND defs "-D${key}=${T_${key}}")
    endif()
  endforeach()
  string(REPLACE ";" "|" cmd "${T_CMD}")
  add_test(NAME bad_input.${name}
           COMMAND ${CMAKE_COMMAND} "-DCMD=${cmd}" ${defs}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_no_output.cmake)
  set_tests_properties(bad_input.${name} PROPERTIES LABELS bad_input)
endfunction()

# Generated inputs, made once before the rows that read them.
add_executable(make_bad_inputs make_bad_inputs.cpp)
target_link_libraries(make_bad_inputs PRIVATE spacemesh::tracer spacemesh::io spacemesh::meshing
                      spacemesh_warnings)
add_test(NAME bad_input.make_inputs COMMAND make_bad_inputs ${W})
set_tests_properties(bad_input.make_inputs PROPERTIES FIXTURES_SETUP bad_inputs LABELS bad_input)
function(needs_generated_inputs)
  foreach(name ${ARGN})
    set_tests_properties(bad_input.${name} PROPERTIES FIXTURES_REQUIRED bad_inputs)
  endforeach()
endfunction()

# A camera inside the box, for rows whose failure comes from the mesh file.
set(RENDER render --eye 0.1,0.1,0.1 --look 1,0,0 --size 8x8)

# --- .bases: truncated, corrupt, wrong version, bad indices, broken involutions, NaN/Inf,
# zero-volume records. Every row renders to a PNG that must stay untouched.
set(bases_rows
    "truncated|truncated or extended"
    "too_short|too short for a .bases file"
    "extended|truncated or extended"
    "empty|too short for a .bases file \\(0 bytes\\)"
    "bad_magic|bad magic number"
    "wrong_version|unsupported .bases version 3"
    "flipped_byte|checksum mismatch"
    "implausible_section_count|implausible section count 100000"
    "section_outside_file|section 1 lies outside the file"
    "huge_tet_count|counts in the header do not fit"
    "missing_section|missing section chart"
    "wrong_element_size|section tets has element size 12, expected 16"
    "name_count_mismatch|header says [0-9]+ boundary names"
    "name_length_past_end|section boundary_names is truncated"
    "tet_vertex_out_of_range|tet 0 names vertex [0-9]+"
    "tet_vertex_negative|tet 1 names vertex -5"
    "next_out_of_range|base 5 \\(tet 0\\) has next/prev/pair -7/"
    "cpair_out_of_range|has cpair [0-9]+, out of range"
    "pair_not_involution|base 0 \\(tet 0\\) has next/prev/pair [0-9]+/[0-9]+/4"
    "cpair_not_involution|whose cpair is [-0-9]+ \\(cpair.+cpair must be the identity\\)"
    "nan_frame|base 2 \\(tet 0\\) has a non-finite frame value"
    "inf_chart|chart position of vertex 0 is not finite"
    "nan_embedding|embedding position of vertex 1 is not finite"
    "zero_volume_record|base 3 \\(tet 0\\) has d, h, k = .*0.000000. all must be > 0"
    "collapsed_tet|tet 0 is degenerate in R\\^4|does not match the R\\^4 positions"
    "boundary_id_out_of_range|has boundary id 50 but there are only"
    "interior_face_with_boundary_id|has a neighbour \\(cpair [0-9]+\\) but its face has boundary id 0"
    "non_unit_normal|vertex 1: the normal is not unit: its length is 2 \\(tolerance 1e-06\\)")
foreach(row ${bases_rows})
  string(FIND "${row}" "|" bar)
  string(SUBSTRING "${row}" 0 ${bar} name)
  math(EXPR rest "${bar} + 1")
  string(SUBSTRING "${row}" ${rest} -1 message)
  bad_input_test(bases_${name} 1 CMD ${ST} ${RENDER} ${W}/bases/${name}.bases -o ${W}/bases_${name}.png
                 OUTPUT "${name}.bases: .*(${message})" KEEP ${W}/bases_${name}.png)
  needs_generated_inputs(bases_${name})
endforeach()
bad_input_test(bases_missing_file 1 CMD ${ST} ${RENDER} ${W}/no_such.bases -o ${W}/bases_missing.png
               OUTPUT "no_such.bases: cannot open" KEEP ${W}/bases_missing.png)
bad_input_test(mesh_unknown_extension 1 CMD ${ST} ${RENDER} ${D}/garbage.off -o ${W}/ext.png
               OUTPUT "garbage.off: unknown mesh file type" KEEP ${W}/ext.png)

# --- 2D .bases files (docs/spaces_2d.md): a 2D file given to a 3D-only command and a 3D one to
# fan are refused by name (exit 1); a start of the other dimension is a usage error (exit 2), as
# with a .vtu; a corrupt, cut or empty 2D file names itself and what is wrong.
set(DISC2 ${W}/disc2.bases2d)
bad_input_test(bases2d_to_fly 1 CMD ${ST} fly ${DISC2} --eye 0.1,0.1,0.1 --look 1,0,0
               OUTPUT "disc2.bases2d: is a 2D .bases file .*this command takes a 3D space-mesh")
bad_input_test(bases3d_to_fan 1 CMD ${ST} fan ${W}/box.bases --from 0.1,0.1 --dir 1,0
               -o ${W}/bases3d_fan.vtp
               OUTPUT "box.bases: is a 3D .bases file; fan draws geodesics on a 2D space-mesh"
               KEEP ${W}/bases3d_fan.vtp)
bad_input_test(bases3d_2d_from 2 CMD ${ST} ray ${W}/box.bases --from 0.1,0.1 --dir 1,0
               OUTPUT "box.bases is a 3D space-mesh, but --from 0.1,0.1 has 2 components")
bad_input_test(bases2d_3d_from 2 CMD ${ST} ray ${DISC2} --from 0.1,0.1,0 --dir 1,0,0
               OUTPUT "--from 0.1,0.1,0 has 3 components, but .*disc2.bases2d is a 2D space-mesh")
bad_input_test(bases2d_off_surface 1 CMD ${ST} path ${DISC2} --from 3,0 --dir 1,0
               -o ${W}/bases2d_off.vtp
               OUTPUT "--from 3,0 is off the surface \\(outside the chart domain of .*disc2.bases2d"
               KEEP ${W}/bases2d_off.vtp)
set(bases2d_rows
    "flipped_byte|corrupt 2D .bases file \\(checksum mismatch"
    "truncated|corrupt 2D .bases file \\(checksum mismatch"
    "empty|not a 2D .bases file \\(0 bytes\\)"
    "long_normal|corrupt 2D .bases file \\(vertex 1's normal \\(0, 0, 1.5\\) has length 1.5")
foreach(row ${bases2d_rows})
  string(FIND "${row}" "|" bar)
  string(SUBSTRING "${row}" 0 ${bar} name)
  math(EXPR rest "${bar} + 1")
  string(SUBSTRING "${row}" ${rest} -1 message)
  bad_input_test(bases2d_${name} 1 CMD ${ST} render ${W}/${name}.bases2d --eye 0.1,0.1 --look 1,0
                 -o ${W}/bases2d_${name}.png OUTPUT "${name}.bases2d: ${message}"
                 KEEP ${W}/bases2d_${name}.png)
endforeach()
bad_input_test(bases2d_missing 1 CMD ${ST} fan ${W}/no_such.bases2d --from 0.1,0.1 --dir 1,0
               -o ${W}/bases2d_missing.vtp OUTPUT "no_such.bases2d: cannot open the 2D .bases file"
               KEEP ${W}/bases2d_missing.vtp)
needs_generated_inputs(bases2d_to_fly bases3d_to_fan bases3d_2d_from
                       bases2d_3d_from bases2d_off_surface bases2d_flipped_byte bases2d_truncated
                       bases2d_empty bases2d_long_normal bases2d_missing)

# --- .vtu: not XML, broken XML, truncated, missing "embedding", wrong/mixed cell types, NaN
# points, indices out of range, zero-volume tets. Read by `spacemesh check` and by spacetrace.
set(vtu_rows
    "not_xml|not a VTK XML file"
    "broken_xml|VTK could not read it"
    "poly_data|unexpected XML element <PolyData> for a VTK unstructured grid"
    "missing_embedding|point data array \"embedding\" is missing"
    "embedding_3_components|\"embedding\" must have 4 components"
    "normal_3_components|point data \"normal\" must have 4 components and one tuple per point \\(has 3 x 4"
    "inf_embedding|VTK could not read it.*\"embedding\""
    "wrong_cell_type|cell 0 has VTK cell type 12. only VTK_TETRA \\(10\\)"
    "mixed_cells|cell 1 has VTK cell type 5. only VTK_TETRA \\(10\\)"
    "nan_point|point 2 has a non-finite coordinate"
    "point_out_of_range|cell 0 names point 9, which does not exist"
    "bad_boundary_id|boundary face 0 of cell 0 has boundary id 5, but there are 1"
    "unknown_type|a DataArray has the unknown type \"Float46\""
    "huge_count|declares NumberOfPoints 4000000000, more than a file of [0-9]+ bytes can hold"
    "appended_not_underscore|the appended data does not start with '_' \\(found '\"' first\\)")
foreach(row ${vtu_rows})
  string(FIND "${row}" "|" bar)
  string(SUBSTRING "${row}" 0 ${bar} name)
  math(EXPR rest "${bar} + 1")
  string(SUBSTRING "${row}" ${rest} -1 message)
  bad_input_test(vtu_check_${name} 1 CMD ${SM} check ${D}/${name}.vtu OUTPUT "${name}.vtu: ${message}")
  bad_input_test(vtu_render_${name} 1 CMD ${ST} ${RENDER} ${D}/${name}.vtu -o ${W}/vtu_${name}.png
                 OUTPUT "${name}.vtu: ${message}" KEEP ${W}/vtu_${name}.png)
endforeach()
# VTK's own log (coloured, with its source paths and object addresses) must not reach the user:
# one line names the file and what VTK said.
set(VTK_LOG "\\.cxx|ERROR: In|\\(0x[0-9a-f]+\\)|\\[0m")
bad_input_test(vtu_check_truncated 1 CMD ${SM} check ${W}/truncated.vtu
               OUTPUT "truncated.vtu: VTK could not read it" FORBID "${VTK_LOG}")
bad_input_test(vtu_render_truncated 1 CMD ${ST} ${RENDER} ${W}/truncated.vtu -o ${W}/vtu_trunc.png
               OUTPUT "truncated.vtu: VTK could not read it"
               FORBID "${VTK_LOG}" KEEP ${W}/vtu_trunc.png)
bad_input_test(vtu_check_nan_embedding 1 CMD ${SM} check ${W}/nan_embedding.vtu
               OUTPUT "nan_embedding.vtu: \"embedding\" of point 3 is not finite")
bad_input_test(vtu_render_nan_embedding 1 CMD ${ST} ${RENDER} ${W}/nan_embedding.vtu
               -o ${W}/vtu_nan_embedding.png OUTPUT "nan_embedding.vtu: \"embedding\" of point 3"
               KEEP ${W}/vtu_nan_embedding.png)
needs_generated_inputs(vtu_check_truncated vtu_render_truncated vtu_check_nan_embedding vtu_render_nan_embedding)
# A zero-volume tet is read, then fails its check (exit 1) and cannot be traced.
bad_input_test(vtu_check_zero_volume_tet 1 CMD ${SM} check ${D}/zero_volume_tet.vtu
               OUTPUT "FAIL +embedding_nondegenerate: 1 violation. first tets: 0")
bad_input_test(vtu_render_zero_volume_tet 1
               CMD ${ST} ${RENDER} ${D}/zero_volume_tet.vtu -o ${W}/vtu_zero.png
               OUTPUT "zero_volume_tet.vtu: space-mesh tet 0 .* is degenerate in R\\^4"
               KEEP ${W}/vtu_zero.png)

# --- Surfaces: open, non-manifold, self-intersecting, empty, unreadable, an inner surface that
# pokes out of the outer one.
set(surface_rows
    "open_cube.off|the surface is open. faces on its border: 2, 4, 10"
    "non_manifold.off|the surface is non-manifold. faces on complex edges or vertices: 12"
    "self_intersecting.off|the surface intersects itself. intersecting face pairs: \\([0-9]+,[0-9]+\\)"
    "empty.off|the surface has no faces \\(0 vertices\\)"
    "bad_index.off|malformed OFF file, line 12 \\('3 0 6 99'\\): '99' is not an integer in .0, 7."
    "nan_vertex.off|malformed OFF file, line 10 \\('1 1 nan'\\): vertex 7 has a coordinate 'nan' that is not a finite number"
    "garbage.off|malformed OFF file, line 1 .*only ASCII OFF, COFF, NOFF or CNOFF"
    "garbage.stl|the surface has no faces"
    "missing.off|no such surface file"
    "truncated_face.off|malformed OFF file, line 12 \\('3 0'\\): face 1 lists fewer than its 3 vertices"
    "bad_header.ply|malformed PLY header, line 3 \\('element ve z'\\)"
    "counts_beside_header.off|malformed OFF file, line 1 .*'OFF' must stand alone on its line"
    "counts_after_cr.off|malformed OFF file, line 1 .*'OFF' must stand alone on its line")
foreach(row ${surface_rows})
  string(FIND "${row}" "|" bar)
  string(SUBSTRING "${row}" 0 ${bar} file)
  math(EXPR rest "${bar} + 1")
  string(SUBSTRING "${row}" ${rest} -1 message)
  string(REPLACE "." "_" name "${file}")
  bad_input_test(surface_${name} 1 CMD ${SM} generate surfaces --outer ${D}/${file} --quiet
                 -o ${W}/surface_${name}.vtu --bases ${W}/surface_${name}.bases
                 OUTPUT "${file}: ${message}" KEEP ${W}/surface_${name}.vtu
                 ABSENT ${W}/surface_${name}.bases)
endforeach()
# OFF variants other tools write (tests/io/data) are meshed, not refused: comment lines before
# the header, COFF colours, NOFF normals, quads beside triangles.
foreach(file cube_comments cube_coff cube_noff cube_quads)
  bad_input_test(surface_variant_${file} 0
                 CMD ${SM} generate surfaces --outer ${PROJECT_SOURCE_DIR}/tests/io/data/${file}.off
                     --max-volume 0.05 --quiet -o ${W}/surface_variant_${file}.vtu
                 PRESENT ${W}/surface_variant_${file}.vtu)
endforeach()
bad_input_test(surface_inner_pokes_out 1
               CMD ${SM} generate surfaces --outer ${SURFACES}/cube_outer.off --inner ${D}/big_cube.off
                   --quiet -o ${W}/surface_poke.vtu
               OUTPUT "big_cube.off: the inner surface is not strictly inside the outer surface .*cube_outer.off"
               KEEP ${W}/surface_poke.vtu)
bad_input_test(surface_bad_inner 1
               CMD ${SM} generate surfaces --outer ${SURFACES}/cube_outer.off --inner ${D}/open_cube.off
                   --quiet -o ${W}/surface_bad_inner.vtu
               OUTPUT "open_cube.off: the surface is open" KEEP ${W}/surface_bad_inner.vtu)

# --- Expressions (parse errors, NaN from sqrt(x) and 1/x are rows of tests/cli; a --map with
# three parts is the spec row map_three, since CMake lists cannot carry its ';').
# Regexes here use '.' where the message has ';', which CMake would take as a list separator.
bad_input_test(expr_unknown_variable 1 CMD ${SM} generate expr --w "q*x" --quiet -o ${W}/expr_var.vtu
               OUTPUT "expression w = \"q\\*x\": Unexpected token \"q\" found at position 1 \\(token 'q'\\). variables are x, y, z, r"
               KEEP ${W}/expr_var.vtu)
bad_input_test(expr_unknown_function 1 CMD ${SM} generate expr --w "frob(x)" --quiet -o ${W}/expr_fn.vtu
               OUTPUT "expression w = \"frob\\(x\\)\".*position" KEEP ${W}/expr_fn.vtu)
bad_input_test(expr_sqrt_negative_in_shell 1
               CMD ${SM} generate expr --domain shell:0.5,1 --w "sqrt(0.7-r)" --quiet -o ${W}/expr_sqrt.vtu
               OUTPUT "the embedding is NaN in component W at vertex [0-9]+, chart point \\("
               KEEP ${W}/expr_sqrt.vtu)
bad_input_test(expr_divide_by_zero_at_a_vertex 1
               CMD ${SM} generate expr --w "1/(x*y*z)" --quiet -o ${W}/expr_div.vtu
               OUTPUT "the embedding is (infinite|NaN) in component W at vertex [0-9]+"
               KEEP ${W}/expr_div.vtu)
bad_input_test(expr_parameter_hides_variable 1
               CMD ${SM} generate expr --w "x" --param x=1 --quiet -o ${W}/expr_hide.vtu
               OUTPUT "parameter 'x' would hide the chart variable" KEEP ${W}/expr_hide.vtu)
# kerr-slice: a spin with no horizon (|a| >= M) and an inner sphere at or inside the horizon.
bad_input_test(kerr_slice_extremal_spin 1 CMD ${SM} generate kerr-slice --param a=0.5 --quiet
               -o ${W}/kerr_a.vtu OUTPUT "kerr-slice: \\|a\\| must be < M = rs/2 = 0.5 .*got a = 0.5"
               KEEP ${W}/kerr_a.vtu)
bad_input_test(kerr_slice_r_in_inside_horizon 1 CMD ${SM} generate kerr-slice --param r_in=0.7
               --quiet -o ${W}/kerr_r.vtu
               OUTPUT "kerr-slice: r_in must be > r_\\+ = M \\+ sqrt\\(M\\^2 - a\\^2\\) = 0.717944947"
               KEEP ${W}/kerr_r.vtu)
bad_input_test(expr_param_not_finite 1 CMD ${SM} generate expr --w "a*x" --param a=inf --quiet
               -o ${W}/expr_inf.vtu OUTPUT "--param a=inf: 'inf' is not a finite number"
               KEEP ${W}/expr_inf.vtu)

# --- TOML specs (an unknown key is a row of tests/cli).
set(spec_rows
    "wrong_type|key 'resolution.max_volume': must be a number, got a string"
    "missing_space|key 'space': missing"
    "unknown_table|key 'meshing': unknown key"
    "syntax_error|syntax_error.toml:2:12:"
    "zero_max_volume|key 'resolution.max_volume': must be > 0, got 0"
    "negative_tolerance|key 'resolution.tolerance': must be > 0, got -0.1"
    "huge_steps|key 'extrusion.steps': must be in \\[1, 1000\\], got 4294967297"
    "sphere_level|key 'resolution.sphere_subdivisions': must be in \\[0, 8\\], got 40"
    "map_three|key 'embedding.map': needs exactly four expressions"
    "parameter_string|key 'parameters.a': must be a number, got a string"
    "nan_parameter|key 'parameters.a': must be a finite number"
    "missing_surface|missing_outer.off: no such surface file")
foreach(row ${spec_rows})
  string(FIND "${row}" "|" bar)
  string(SUBSTRING "${row}" 0 ${bar} name)
  math(EXPR rest "${bar} + 1")
  string(SUBSTRING "${row}" ${rest} -1 message)
  bad_input_test(spec_${name} 1 CMD ${SM} generate --spec ${D}/${name}.toml --quiet
                 -o ${W}/spec_${name}.vtu OUTPUT "${message}" KEEP ${W}/spec_${name}.vtu)
endforeach()
bad_input_test(spec_missing_file 1 CMD ${SM} generate --spec ${D}/no_such.toml -o ${W}/spec_nf.vtu
               OUTPUT "no_such.toml: no such spec file" KEEP ${W}/spec_nf.vtu)
# A spec whose max_volume is absurd is refused; an option after --spec overrides the file.
bad_input_test(spec_absurd_volume 1 CMD ${SM} generate --spec ${D}/absurd_volume.toml --quiet
               -o ${W}/spec_absurd.vtu OUTPUT "max_volume 1e-12 .* more than the bound"
               KEEP ${W}/spec_absurd.vtu)
bad_input_test(spec_absurd_volume_overridden 0
               CMD ${SM} generate --spec ${D}/absurd_volume.toml --max-volume 0.5 --quiet
                   -o ${W}/spec_override.vtu
               PRESENT ${W}/spec_override.vtu)

# --- Resolution parameters: zero, negative, non-finite, out of range.
foreach(option max-volume max-edge tolerance)
  foreach(value 0 -1 nan)
    bad_input_test(resolution_${option}_${value} 2 CMD ${SM} generate flat --${option} ${value}
                   -o ${W}/res_${option}_${value}.vtu
                   OUTPUT "--${option}: must be a finite number > 0, got '${value}'"
                   KEEP ${W}/res_${option}_${value}.vtu)
  endforeach()
endforeach()
bad_input_test(resolution_quality 1 CMD ${SM} generate flat --quality 0.5 --quiet -o ${W}/res_q.vtu
               OUTPUT "quality \\(radius-edge bound\\) must be 0 \\(off\\) or >= 1, got 0.5"
               KEEP ${W}/res_q.vtu)
bad_input_test(resolution_min_dihedral 1 CMD ${SM} generate flat --min-dihedral 45 --quiet
               -o ${W}/res_d.vtu OUTPUT "min_dihedral must be in .0, 30. degrees, got 45"
               KEEP ${W}/res_d.vtu)
bad_input_test(resolution_sphere_level 2 CMD ${SM} generate hypercone --sphere-subdivisions 40
               -o ${W}/res_s.vtu OUTPUT "--sphere-subdivisions: Value 40 not in range 0 to 8"
               KEEP ${W}/res_s.vtu)
bad_input_test(resolution_steps 1 CMD ${SM} generate blackhole-extruded --steps -3 --quiet
               -o ${W}/res_steps.vtu OUTPUT "steps must be in \\[1, 1000\\], got -3"
               KEEP ${W}/res_steps.vtu)
bad_input_test(resolution_subdivisions 1 CMD ${SM} generate wormhole-extruded --subdivisions 40
               --quiet -o ${W}/res_sub.vtu OUTPUT "subdivisions .* must be in \\[0, 6\\], got 40"
               KEEP ${W}/res_sub.vtu)
bad_input_test(domain_not_finite 1 CMD ${SM} generate flat --domain box:-1e300,-1e300,-1e300,1e300,1e300,1e300
               --quiet -o ${W}/dom_inf.vtu OUTPUT "the chart domain's volume is not finite"
               KEEP ${W}/dom_inf.vtu)

# --- Resource limits: refused before TetGen or an extrusion allocates, with the estimate.
bad_input_test(memory_max_volume 1 CMD ${SM} generate flat --max-volume 1e-9 --quiet -o ${W}/mem_v.vtu
               OUTPUT "max_volume 1e-09 \\(about 1.6e\\+10 tets\\) needs about [0-9.]+ TiB of memory, more than the bound"
               KEEP ${W}/mem_v.vtu)
bad_input_test(memory_max_edge 1 CMD ${SM} generate wormhole --max-edge 0.01 --max-memory 1G --quiet
               -o ${W}/mem_e.vtu OUTPUT "of R\\^4 volume with max_edge 0.01 .* more than the bound of 1.00 GiB"
               KEEP ${W}/mem_e.vtu)
bad_input_test(memory_recipe 1 CMD ${SM} generate blackhole-extruded --steps 1000 --subdivisions 6
               --quiet -o ${W}/mem_r.vtu OUTPUT "blackhole-extruded \\(about 2.458e\\+08 tets\\) needs about"
               KEEP ${W}/mem_r.vtu)
bad_input_test(memory_tunnel 1 CMD ${SM} generate cubic-wormhole --param length=1e9 --quiet
               -o ${W}/mem_t.vtu OUTPUT "cubic-wormhole \\(about [0-9.e+]+ tets\\) needs about"
               KEEP ${W}/mem_t.vtu)
bad_input_test(memory_small_bound 1 CMD ${SM} generate flat --max-volume 0.0001 --max-memory 100M
               --quiet -o ${W}/mem_s.vtu OUTPUT "more than the bound of 100.00 MiB. use a larger max_volume"
               KEEP ${W}/mem_s.vtu)
bad_input_test(memory_refinement_stopped 1
               CMD ${SM} generate expr --w "sin(5*x)" --tolerance 0.00001 --max-memory 200M --quiet
                   -o ${W}/mem_tol.vtu
               OUTPUT "refinement for max_edge/tolerance was stopped: TetGen's mesh had grown to about"
               KEEP ${W}/mem_tol.vtu)
bad_input_test(memory_bad_option 2 CMD ${SM} generate flat --max-memory lots -o ${W}/mem_o.vtu
               OUTPUT "--max-memory: 'lots' is not a memory size" KEEP ${W}/mem_o.vtu)
bad_input_test(memory_bad_environment 1
               CMD ${CMAKE_COMMAND} -E env SPACEMESH_MAX_MEMORY=-5G ${SM} generate flat -o ${W}/mem_env.vtu
               OUTPUT "SPACEMESH_MAX_MEMORY: '-5G' is not a memory size" KEEP ${W}/mem_env.vtu)
bad_input_test(memory_environment_bound 1
               CMD ${CMAKE_COMMAND} -E env SPACEMESH_MAX_MEMORY=1M ${SM} generate flat --quiet -o ${W}/mem_env2.vtu
               OUTPUT "more than the bound of 1.00 MiB" KEEP ${W}/mem_env2.vtu)

# --- Outputs: a missing directory or a directory as the target fail before generation, and a
# later output that fails leaves the earlier ones unwritten.
bad_input_test(output_missing_directory 1
               CMD ${SM} generate flat -o ${W}/out_dir.vtu --bases ${W}/no/such/dir/x.bases
               OUTPUT "x.bases: the output directory '.*no/such/dir' does not exist"
               KEEP ${W}/out_dir.vtu)
bad_input_test(output_is_directory 1 CMD ${SM} generate flat --quiet -o ${W}
               OUTPUT "is a directory")

# --- Camera (outside the mesh and a zero look vector are rows of tests/tracer; a camera on a
# vertex, edge or face is camera_on_features_test.cpp).
set(EYE ${ST} render ${W}/box.bases --size 8x8)
# Without --size, for the rows that give their own (CLI11 refuses a second --size, which would
# otherwise pass for the size check).
set(EYE_ANY_SIZE ${ST} render ${W}/box.bases)
bad_input_test(camera_outside 1 CMD ${EYE} --eye 3,0,0 --look -1,0,0 -o ${W}/cam_out.png
               OUTPUT "camera eye 3,0,0 is outside the mesh" KEEP ${W}/cam_out.png)
bad_input_test(camera_zero_up 2 CMD ${EYE} --eye 0,0,0 --look 1,0,0 --up 0,0,0 -o ${W}/cam_up.png
               OUTPUT "--up must not be the zero vector" KEEP ${W}/cam_up.png)
bad_input_test(camera_parallel 2 CMD ${EYE} --eye 0,0,0 --look 0,0,-3 -o ${W}/cam_par.png
               OUTPUT "--look .* and --up .* are parallel" KEEP ${W}/cam_par.png)
bad_input_test(camera_not_finite 2 CMD ${EYE} --eye 0,nan,0 --look 1,0,0 -o ${W}/cam_nan.png
               OUTPUT "--eye: 'nan' is not a finite number" KEEP ${W}/cam_nan.png)
foreach(fov 0 -10 180 200)
  bad_input_test(camera_fov_${fov} 2 CMD ${EYE} --eye 0,0,0 --look 1,0,0 --fov=${fov}
                 -o ${W}/cam_fov_${fov}.png KEEP ${W}/cam_fov_${fov}.png
                 OUTPUT "--fov must be between 0 and 180 degrees \\(exclusive\\), got ${fov}")
endforeach()
bad_input_test(camera_on_corner 0 CMD ${EYE} --eye 1,1,1 --look -1,-1,-1 -o ${W}/cam_corner.png
               PRESENT ${W}/cam_corner.png)
needs_generated_inputs(camera_outside camera_zero_up camera_parallel camera_not_finite
                       camera_fov_0 camera_fov_-10 camera_fov_180 camera_fov_200 camera_on_corner)

# --- Cameras beyond the pinhole, supersampling and sky maps (issue 14): checked before the mesh is
# read, so the rows also run with a mesh that does not exist where the flag alone decides.
bad_input_test(camera_unknown 2 CMD ${EYE} --eye 0,0,0 --look 1,0,0 --camera orthographic
               -o ${W}/cam_kind.png KEEP ${W}/cam_kind.png
               OUTPUT "--camera must be pinhole, panorama or fisheye, not 'orthographic'")
bad_input_test(camera_pinhole_wide_names_fisheye 2 CMD ${EYE} --eye 0,0,0 --look 1,0,0 --fov 270
               -o ${W}/cam_wide.png KEEP ${W}/cam_wide.png
               OUTPUT "--fov must be between 0 and 180 degrees .*got 270.*--camera fisheye .*--camera panorama")
foreach(fov 0 400)
  bad_input_test(camera_fisheye_fov_${fov} 2 CMD ${EYE} --eye 0,0,0 --look 1,0,0 --camera fisheye
                 --fov=${fov} -o ${W}/cam_fish_${fov}.png KEEP ${W}/cam_fish_${fov}.png
                 OUTPUT "--fov must be over 0 and at most 360 degrees for --camera fisheye, got ${fov}")
endforeach()
foreach(samples 0 -3 5000)
  bad_input_test(samples_${samples} 2 CMD ${EYE} --eye 0,0,0 --look 1,0,0 --samples=${samples}
                 -o ${W}/samples_${samples}.png KEEP ${W}/samples_${samples}.png
                 OUTPUT "--samples must be 1..1024 rays per pixel, got ${samples}")
endforeach()
bad_input_test(samples_over_memory 1 CMD ${EYE_ANY_SIZE} --eye 0,0,0 --look 1,0,0 --size 4000x4000
               --samples 1024 --max-memory 4G -o ${W}/samples_mem.png KEEP ${W}/samples_mem.png
               OUTPUT "a 4000x4000 frame of 1024 samples a pixel needs about .* more than the bound of 4.00 GiB.*fewer --samples")
bad_input_test(texture_list_empty_entry 2 CMD ${EYE} --eye 0,0,0 --look 1,0,0
               --shade texture:0=${W}/texture.jpg,,x.png -o ${W}/tex_list.png KEEP ${W}/tex_list.png
               OUTPUT "--shade texture:0=.*texture.jpg,,x.png: an entry is empty")
bad_input_test(texture_list_two_defaults 2 CMD ${EYE} --eye 0,0,0 --look 1,0,0
               --shade texture:a.png,0=b.png,c.png -o ${W}/tex_two.png KEEP ${W}/tex_two.png
               OUTPUT "--shade texture:a.png,0=b.png,c.png: two files without a boundary key")
bad_input_test(texture_list_missing_file 1 CMD ${EYE} --eye 0,0,0 --look 1,0,0
               --shade texture:0=${W}/no_such_sky.png -o ${W}/tex_nofile.png KEEP ${W}/tex_nofile.png
               OUTPUT "no_such_sky.png")
bad_input_test(texture_list_unknown_boundary 2 CMD ${EYE} --eye 0,0,0 --look 1,0,0
               --shade texture:7=${W}/texture.jpg -o ${W}/tex_id.png KEEP ${W}/tex_id.png
               OUTPUT "--shade: .*box.bases has no boundary '7'; its boundaries are 0")
bad_input_test(texture_list_good 0 CMD ${EYE} --eye 0,0,0 --look 1,0,0 --samples 4
               --shade texture:0=${W}/texture.jpg --sky-rotate 90,10,0 -o ${W}/tex_list_good.png
               PRESENT ${W}/tex_list_good.png)
bad_input_test(sky_rotate_without_texture 2 CMD ${EYE} --eye 0,0,0 --look 1,0,0 --sky-rotate 90
               -o ${W}/sky_rot.png KEEP ${W}/sky_rot.png
               OUTPUT "--sky-rotate 90 turns the sky images of --shade texture:...; this shade has none")
bad_input_test(sky_rotate_malformed 2 CMD ${EYE} --eye 0,0,0 --look 1,0,0 --sky-rotate 1,2
               --shade texture:${W}/texture.jpg -o ${W}/sky_bad.png KEEP ${W}/sky_bad.png
               OUTPUT "--sky-rotate must be DEG \\(a yaw\\) or YAW,PITCH,ROLL in degrees, not '1,2'")
bad_input_test(camera_panorama_good 0 CMD ${EYE_ANY_SIZE} --eye 0,0,0 --look 1,0,0 --size 16x8
               --camera panorama -o ${W}/cam_pano.png PRESENT ${W}/cam_pano.png)
bad_input_test(camera_fisheye_good 0 CMD ${EYE} --eye 0,0,0 --look 1,0,0 --camera fisheye --fov 360
               --samples 3 -o ${W}/cam_fish.png PRESENT ${W}/cam_fish.png)
bad_input_test(animate_camera_unknown 2 CMD ${ST} animate ${W}/box.bases --eye 0,0,0 --look 1,0,0
               --camera sphere --size 8x8 -o ${W}/anim_cam
               OUTPUT "--camera must be pinhole, panorama or fisheye, not 'sphere'" ABSENT ${W}/anim_cam)
bad_input_test(animate_samples_zero 2 CMD ${ST} animate ${W}/box.bases --eye 0,0,0 --look 1,0,0
               --samples 0 --size 8x8 -o ${W}/anim_samples
               OUTPUT "--samples must be 1..1024 rays per pixel, got 0" ABSENT ${W}/anim_samples)
needs_generated_inputs(camera_unknown camera_pinhole_wide_names_fisheye camera_fisheye_fov_0
                       camera_fisheye_fov_400 samples_0 samples_-3 samples_5000 samples_over_memory
                       texture_list_empty_entry texture_list_two_defaults texture_list_missing_file
                       texture_list_unknown_boundary texture_list_good sky_rotate_without_texture
                       sky_rotate_malformed camera_panorama_good camera_fisheye_good
                       animate_camera_unknown animate_samples_zero)

# --- Absurd image sizes and step caps.
foreach(size 0x0 100000x100000 -4x4 8x 1.5x8)
  string(MAKE_C_IDENTIFIER "${size}" id)
  bad_input_test(size_${id} 2 CMD ${EYE_ANY_SIZE} --eye 0,0,0 --look 1,0,0 --size=${size}
                 -o ${W}/size_${id}.png KEEP ${W}/size_${id}.png
                 OUTPUT "spacetrace: error: --size")
  needs_generated_inputs(size_${id})
endforeach()
# Sizes within the per-side bound whose frame would not fit in memory are refused before the mesh
# is read, with the estimate and the bound (explicit, and from the environment).
bad_input_test(size_over_memory 1 CMD ${EYE_ANY_SIZE} --eye 0,0,0 --look 1,0,0 --size=16384x16384
               --max-memory 1G -o ${W}/size_mem.png
               OUTPUT "a 16384x16384 frame needs about .* more than the bound of 1.00 GiB"
               KEEP ${W}/size_mem.png)
bad_input_test(size_over_memory_with_hits 1 CMD ${EYE_ANY_SIZE} --eye 0,0,0 --look 1,0,0 --size=4000x4000
               --max-memory 1500M --hits ${W}/size_mem.exr -o ${W}/size_mem_hits.png
               OUTPUT "a 4000x4000 frame needs about" KEEP ${W}/size_mem_hits.png)
bad_input_test(size_bad_max_memory 2 CMD ${EYE} --eye 0,0,0 --look 1,0,0 --max-memory 12Q
               -o ${W}/size_mm.png OUTPUT "--max-memory" KEEP ${W}/size_mm.png)
needs_generated_inputs(size_over_memory size_over_memory_with_hits size_bad_max_memory)
bad_input_test(max_steps_zero 2 CMD ${EYE} --eye 0,0,0 --look 1,0,0 --max-steps 0 -o ${W}/steps.png
               OUTPUT "--max-steps must be at least 1, got 0" KEEP ${W}/steps.png)
bad_input_test(path_outside 1 CMD ${ST} path ${W}/box.bases --from 5,5,5 --dir 1,0,0 -o ${W}/path.vtp
               OUTPUT "--from 5,5,5 is outside the mesh" KEEP ${W}/path.vtp)
needs_generated_inputs(max_steps_zero path_outside)
# The texture is read before the mesh: with both missing, the message names the texture.
bad_input_test(texture_missing 1 CMD ${ST} render ${W}/no_such_mesh.bases --size 8x8 --eye 0,0,0
               --look 1,0,0 --shade texture:${W}/no_such_texture.png -o ${W}/texture.png
               OUTPUT "no_such_texture.png" KEEP ${W}/texture.png)

# Textures are read before the mesh and traced frame: cut short (a PNG cut at 2000 bytes crashed
# VTK's reader), not an image.
set(TEXTURE_RENDER ${ST} ${RENDER} ${W}/box.bases)
bad_input_test(texture_truncated_png 1
               CMD ${TEXTURE_RENDER} --shade texture:${W}/truncated_texture.png -o ${W}/tex_png.png
               OUTPUT "truncated_texture.png: cannot read PNG \\(truncated or corrupt\\?\\): Read Error"
               KEEP ${W}/tex_png.png)
bad_input_test(texture_truncated_jpeg 1
               CMD ${TEXTURE_RENDER} --shade texture:${W}/truncated_texture.jpg -o ${W}/tex_jpg.png
               OUTPUT "truncated_texture.jpg: cannot read JPEG \\(truncated or corrupt\\?\\): Premature end"
               KEEP ${W}/tex_jpg.png)
bad_input_test(texture_not_an_image 1
               CMD ${TEXTURE_RENDER} --shade texture:${W}/not_an_image.png -o ${W}/tex_text.png
               OUTPUT "not_an_image.png: not a PNG or JPEG image" KEEP ${W}/tex_text.png)
bad_input_test(texture_good_jpeg 0
               CMD ${TEXTURE_RENDER} --shade texture:${W}/texture.jpg -o ${W}/tex_good.png
               PRESENT ${W}/tex_good.png)
needs_generated_inputs(texture_truncated_png texture_truncated_jpeg texture_not_an_image
                       texture_good_jpeg)

# --- render outputs: checked before the mesh is read or a ray traced (the mesh named here does
# not exist, so a run that got as far as loading it would say so instead), and written all or
# none: a --hits file that cannot be written leaves no picture behind.
set(NO_MESH_RENDER ${ST} ${RENDER} ${W}/no_such_mesh.bases)
bad_input_test(render_output_missing_directory 1
               CMD ${NO_MESH_RENDER} -o ${W}/no/such/dir/x.png
               OUTPUT "x.png: the output directory '.*no/such/dir' does not exist")
bad_input_test(render_output_is_directory 1 CMD ${NO_MESH_RENDER} -o ${W}
               OUTPUT "work: is a directory")
bad_input_test(render_output_extension 2 CMD ${NO_MESH_RENDER} -o ${W}/render_ext.bmp
               OUTPUT "-o .*render_ext.bmp: unsupported image extension '.bmp'. images are written as .png, .jpg or .jpeg"
               ABSENT ${W}/render_ext.bmp)
bad_input_test(render_hits_missing_directory 1
               CMD ${NO_MESH_RENDER} -o ${W}/render_hits.png --hits ${W}/no/such/dir/h.exr
               OUTPUT "h.exr: the output directory '.*no/such/dir' does not exist"
               KEEP ${W}/render_hits.png)
bad_input_test(render_hits_missing_directory_box 1
               CMD ${ST} ${RENDER} ${W}/box.bases -o ${W}/render_hits_box.png
                   --hits ${W}/no/such/dir/h.exr
               OUTPUT "h.exr: the output directory" ABSENT ${W}/render_hits_box.png)
bad_input_test(render_hits_not_exr 2 CMD ${NO_MESH_RENDER} -o ${W}/render_hx.png --hits ${W}/h.png
               OUTPUT "--hits .*h.png: the per-pixel layers are written as OpenEXR"
               KEEP ${W}/render_hx.png)
needs_generated_inputs(render_hits_missing_directory_box)
# One ray from outside the mesh is invalid input (exit 1), as it is for path and render.
bad_input_test(ray_outside 1 CMD ${ST} ray ${W}/box.bases --from 5,5,5 --dir 1,0,0
               OUTPUT "--from 5,5,5 is outside the mesh")
needs_generated_inputs(ray_outside)

# --- Meshes that read but fail spacemesh's checks are refused by render, ray and path (exit 1)
# unless --no-check is given.
bad_input_test(checks_render_negative_tets_vtu 1
               CMD ${ST} ${RENDER} ${W}/negative_tets.vtu -o ${W}/checks_neg_vtu.png
               OUTPUT "negative_tets.vtu: the mesh fails spacemesh's checks: .*chart_orientation \\([0-9]+ violations, first tets 0, 1, 2.*--no-check traces it anyway"
               KEEP ${W}/checks_neg_vtu.png)
bad_input_test(checks_render_negative_tets_bases 1
               CMD ${ST} ${RENDER} ${W}/negative_tets.bases -o ${W}/checks_neg_bases.png
               OUTPUT "negative_tets.bases: the mesh fails spacemesh's checks: chart_orientation"
               KEEP ${W}/checks_neg_bases.png)
bad_input_test(checks_ray_moved_chart_point 1
               CMD ${ST} ray ${W}/moved_chart_point.bases --from 0.1,0.1,0.1 --dir 1,0,0
               OUTPUT "moved_chart_point.bases: the mesh fails spacemesh's checks: chart_orientation")
bad_input_test(checks_path_split_boundary 1
               CMD ${ST} path ${W}/split_boundary.vtu --from 0.1,0.1,0.1 --dir 1,0,0
                   -o ${W}/checks_split.vtp
               OUTPUT "split_boundary.vtu: the mesh fails spacemesh's checks: .*boundary \\([0-9]+ violations?.*boundary 'inner' is not a closed, oriented 2-manifold"
               KEEP ${W}/checks_split.vtp)
bad_input_test(checks_skipped 0
               CMD ${ST} path ${W}/split_boundary.vtu --from 0.1,0.1,0.1 --dir 1,0,0 --no-check
                   -o ${W}/checks_skipped.vtp
               PRESENT ${W}/checks_skipped.vtp)
needs_generated_inputs(checks_render_negative_tets_vtu checks_render_negative_tets_bases
                       checks_ray_moved_chart_point checks_path_split_boundary checks_skipped)

# --- Ray files (spacetrace ray --rays FILE --json).
set(ray_rows
    "empty_line|empty_line.rays:2: empty line"
    "five_fields|five_fields.rays:1: expected 'x y z dx dy dz', got 5 fields"
    "not_a_number|not_a_number.rays:1: 'abc' is not a finite number"
    "nan_field|nan_field.rays:2: 'nan' is not a finite number"
    "no_such|no_such.rays: cannot open the rays file")
foreach(row ${ray_rows})
  string(FIND "${row}" "|" bar)
  string(SUBSTRING "${row}" 0 ${bar} name)
  math(EXPR rest "${bar} + 1")
  string(SUBSTRING "${row}" ${rest} -1 message)
  bad_input_test(rays_${name} 1 CMD ${ST} ray ${W}/box.bases --rays ${D}/${name}.rays --json
                 OUTPUT "${message}")
  needs_generated_inputs(rays_${name})
endforeach()

# Cameras exactly on vertices, edges and faces, through the library.
add_executable(bad_input_tests camera_on_features_test.cpp)
target_link_libraries(bad_input_tests PRIVATE spacemesh::tracer spacemesh::io spacemesh::meshing
                      spacemesh_warnings GTest::gtest_main)
gtest_discover_tests(bad_input_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS bad_input)

# --- Scene files (--scene, docs/scenes.md): every row names the file, the object and the key,
# exits 1 and writes nothing. The scene is read before the mesh, so MESH is never opened.
set(scene_rows
    "unknown_key|objects\\[0\\] 'ball': key 'colour': unknown key \\(allowed for a sphere: center, checker, color, frame, name, radius, shape, texture\\)"
    "unknown_shape|objects\\[0\\] 'ring': key 'shape': unknown shape 'torus'"
    "negative_radius|objects\\[0\\] 'ball': key 'radius': must be > 0, got -0.2"
    "degenerate_box|objects\\[0\\] 'flat_crate': key 'max': must exceed min in every coordinate \\(a degenerate box\\)"
    "negative_size_box|objects\\[0\\] 'crate': key 'size': every edge length must be > 0"
    "duplicate_name|objects\\[1\\] 'ball': key 'name': another object is already called 'ball'"
    "unknown_table|key 'lights': unknown key"
    "bad_color|objects\\[0\\] 'ball': key 'color': every channel must be in \\[0, 1\\], got 2"
    "bad_shade|sky: key 'shade': must be checker, position"
    "zero_look|camera: key 'look': must not be the zero vector"
    "zero_length_pole|objects\\[0\\] 'pole': key 'to': must differ from 'from'"
    "zero_normal_disc|objects\\[0\\] 'disc': key 'normal': must not be the zero vector"
    "missing_center|objects\\[0\\] 'ball': key 'center': missing"
    "bad_fov|camera: key 'fov': must be between 0 and 180 degrees \\(exclusive\\), got 200"
    "mesh_missing|objects\\[0\\] 'thing': key 'file': .*no_such_surface.obj: no such surface file"
    "mesh_empty|objects\\[0\\] 'thing': key 'file': .*empty.off: the surface has no faces"
    "mesh_garbage|objects\\[0\\] 'thing': key 'file': .*garbage.stl: the surface has no faces"
    "mesh_non_manifold|objects\\[0\\] 'thing': key 'file': .*non_manifold.off: the surface is non-manifold"
    "mesh_bad_scale|objects\\[0\\] 'thing': key 'scale': every factor must be > 0, got scale\\[1\\] = 0"
    "checker_bad_size|objects\\[0\\] 'ball': key 'checker.size': must be > 0, got -0.5"
    "checker_nan_size|objects\\[0\\] 'ball': key 'checker.size': must be a finite number"
    "checker_unknown_key|objects\\[0\\] 'ball': key 'checker.pattern': unknown key \\(allowed in checker: color2, size\\)"
    "checker_and_texture|objects\\[0\\] 'ball': key 'texture': an object takes either checker or texture, not both"
    "texture_missing|objects\\[0\\] 'ball': key 'texture': .*no_such_texture.png: no such image file"
    "texture_garbage|objects\\[0\\] 'ball': key 'texture': .*garbage.stl: not a PNG or JPEG image"
    "unknown_frame|objects\\[0\\] 'ball': key 'frame': unknown frame 'tangent' \\(known: chart, local\\)"
    "local_pole_no_radius|objects\\[0\\] 'pole': key 'radius': missing \\(the pole's metric radius\\)"
    "local_outside|objects\\[0\\] 'ball': key 'center': frame = \"local\" needs the centre inside the space .*, but \\(5, 5, 5\\) is in no tet")
foreach(row ${scene_rows})
  string(FIND "${row}" "|" bar)
  string(SUBSTRING "${row}" 0 ${bar} name)
  math(EXPR rest "${bar} + 1")
  string(SUBSTRING "${row}" ${rest} -1 message)
  bad_input_test(scene_${name} 1 CMD ${ST} render ${D}/one_tet.vtu --scene ${D}/scene_${name}.toml
                 --eye 0.1,0.1,0.1 --look 1,0,0 --size 8x8 -o ${W}/scene_${name}.png
                 OUTPUT "scene_${name}.toml: ${message}" KEEP ${W}/scene_${name}.png)
  # ray reads the objects and the space, not the camera or the sky.
  if(NOT name STREQUAL "bad_shade" AND NOT name STREQUAL "bad_fov")
    bad_input_test(scene_ray_${name} 1 CMD ${ST} ray ${D}/one_tet.vtu --scene ${D}/scene_${name}.toml
                   --from 0.1,0.1,0.1 --dir 1,0,0 OUTPUT "scene_${name}.toml: ${message}")
  endif()
endforeach()
bad_input_test(scene_syntax_error 1 CMD ${ST} ${RENDER} ${D}/one_tet.vtu
               --scene ${D}/scene_syntax_error.toml -o ${W}/scene_syntax.png
               OUTPUT "scene_syntax_error.toml:3:[0-9]+: " KEEP ${W}/scene_syntax.png)
bad_input_test(scene_missing_file 1 CMD ${ST} ${RENDER} ${D}/one_tet.vtu
               --scene ${D}/no_such_scene.toml -o ${W}/scene_nf.png OUTPUT "no_such_scene.toml: no such scene file"
               KEEP ${W}/scene_nf.png)
# A scene without a space, and no MESH: a usage error (exit 2).
bad_input_test(scene_no_space 2 CMD ${ST} render --scene ${D}/scene_no_space.toml --size 8x8
               -o ${W}/scene_no_space.png OUTPUT "render needs MESH, or --scene FILE whose \\[space\\]"
               KEEP ${W}/scene_no_space.png)
# Gluing (docs/gluing.md): --periodic needs a flat box fine enough for 3 cells per glued axis;
# --twist needs periodic z, a square box for a quarter turn, and one of its four angles.
set(periodic_rows
    "ball|flat --domain ball:1 --periodic xyz|periodic needs a box domain"
    "too_small|flat --domain box:0,0,0,1,1,1 --periodic xyz --max-edge 1|periodic box too small for the mesh size: along x"
    "bad_axes|flat --domain box:0,0,0,1,1,1 --periodic xq|--periodic must be one of x, y, z, xy, xz, yz, xyz, got 'xq'|2"
    "not_flat|hypercone --periodic xyz|--periodic does not apply to space 'hypercone'|2"
    "twist_not_square|flat --domain box:0,0,0,1,2,1 --periodic xyz --twist z:90 --max-edge 0.5|a quarter-turn twist needs a box square in x and y, got 1 by 2"
    "twist_no_z|flat --domain box:0,0,0,1,1,1 --periodic xy --twist z:90 --max-edge 0.5|twist turns the glued z faces, so periodic must include z"
    "twist_alone|flat --domain box:0,0,0,1,1,1 --twist z:180 --max-edge 0.5|twist turns the glued z faces of a periodic box: give periodic"
    "twist_angle|flat --domain box:0,0,0,1,1,1 --periodic xyz --twist z:45|--twist must be z:90, z:180, z:270 or z:-90 .a turn of the glued z faces., got 'z:45'|2")
foreach(row ${periodic_rows})
  string(REPLACE "|" ";" parts "${row}")
  list(GET parts 0 name)
  list(GET parts 1 args)
  list(GET parts 2 message)
  # Usage errors (a malformed value, a flag the space does not take) exit 2, the rest 1.
  set(rc 1)
  list(LENGTH parts fields)
  if(fields GREATER 3)
    list(GET parts 3 rc)
  endif()
  separate_arguments(args)
  bad_input_test(periodic_${name} ${rc} CMD ${SM} generate ${args} --quiet -o ${W}/periodic_${name}.vtu
                 --bases ${W}/periodic_${name}.bases OUTPUT "${message}"
                 KEEP ${W}/periodic_${name}.vtu ABSENT ${W}/periodic_${name}.bases)
endforeach()
# --max-length must be a finite length >= 0 (usage, exit 2).
bad_input_test(max_length_negative 2 CMD ${ST} ray ${D}/one_tet.vtu --from 0.1,0.1,0.1 --dir 1,0,0
               --max-length -1 OUTPUT "--max-length must be a finite length >= 0")
