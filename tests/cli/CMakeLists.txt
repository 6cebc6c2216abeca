# Command-line behaviour of `spacemesh`: exit codes 0 / 1 (invalid input, failed check) / 2 (usage),
# messages that name the problem, and no partial outputs.
set(SM $<TARGET_FILE:spacemesh>)
set(W ${CMAKE_CURRENT_BINARY_DIR})
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect.cmake)

function(cli_test name rc)
  cmake_parse_arguments(T "" "OUTPUT;FORBID;ABSENT;PRESENT;JSON_PASSED" "CMD" ${ARGN})
  set(defs -DRC=${rc})
  foreach(key OUTPUT FORBID ABSENT PRESENT JSON_PASSED)
    if(DEFINED T_${key})
      list(APPEND defs "-D${key}=${T_${key}}")
    endif()
  endforeach()
  string(REPLACE ";" "|" cmd "${T_CMD}")
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} "-DCMD=${cmd}" ${defs} -P ${EXPECT})
  set_tests_properties(cli.${name} PROPERTIES LABELS cli)
endfunction()

cli_test(generate_flat 0 CMD ${SM} generate flat --max-volume 0.05 --quiet -o ${W}/flat.vtu
         --boundary ${W}/flat_boundary.vtp PRESENT ${W}/flat_boundary.vtp)
cli_test(check_flat_json 0 CMD ${SM} check ${W}/flat.vtu --json JSON_PASSED ON)
set_tests_properties(cli.check_flat_json PROPERTIES DEPENDS cli.generate_flat)
cli_test(info_flat 0 CMD ${SM} info ${W}/flat.vtu OUTPUT "tets +[0-9]+.*outer")
set_tests_properties(cli.info_flat PROPERTIES DEPENDS cli.generate_flat)
cli_test(generate_spec_blackhole 0
         CMD ${SM} generate --spec ${PROJECT_SOURCE_DIR}/data/spaces/blackhole.toml --max-edge 4
             --quiet -o ${W}/bh.vtu PRESENT ${W}/bh.vtu)
cli_test(generate_expr_params 0
         CMD ${SM} generate expr --domain ball:1 --w a*r^2 --param a=0.3 --quiet -o ${W}/e.vtu
         PRESENT ${W}/e.vtu)

cli_test(usage_no_subcommand 2 CMD ${SM})
cli_test(usage_missing_output 2 CMD ${SM} generate flat)
cli_test(usage_bad_number 2 CMD ${SM} generate flat --max-volume lots -o ${W}/x.vtu ABSENT ${W}/x.vtu)
cli_test(usage_bad_param 2 CMD ${SM} generate expr --w x --param a -o ${W}/x.vtu OUTPUT "NAME=VALUE")

cli_test(unknown_space 1 CMD ${SM} generate torus -o ${W}/t.vtu OUTPUT "unknown space 'torus'"
         ABSENT ${W}/t.vtu)
cli_test(bad_domain 1 CMD ${SM} generate flat --domain ball:-1 -o ${W}/d.vtu OUTPUT "ball:-1"
         ABSENT ${W}/d.vtu)
cli_test(expr_parse_error 1 CMD ${SM} generate expr --w "x+*y" -o ${W}/p.vtu
         OUTPUT "expression w = \"x\\+\\*y\".*position" ABSENT ${W}/p.vtu)
cli_test(expr_nan 1 CMD ${SM} generate expr --w "sqrt(x)" -o ${W}/n.vtu
         OUTPUT "NaN.*at vertex [0-9]+, chart point" ABSENT ${W}/n.vtu)
cli_test(expr_divide_by_zero 1 CMD ${SM} generate expr --w "1/x" --domain box:-1,-1,-1,1,1,1
         -o ${W}/z.vtu OUTPUT "infinite|NaN" ABSENT ${W}/z.vtu)
cli_test(check_missing_file 1 CMD ${SM} check ${W}/does_not_exist.vtu OUTPUT "does_not_exist.vtu")
cli_test(spec_unknown_key 1 CMD ${SM} generate --spec ${CMAKE_CURRENT_SOURCE_DIR}/bad_spec.toml
         -o ${W}/s.vtu OUTPUT "bad_spec.toml.*resolution.max_vol" ABSENT ${W}/s.vtu)

# Options the chosen space would ignore are usage errors that list what it takes (issue 12,
# item 9), and a space named beside --spec must be the spec file's.
cli_test(option_not_for_space_outer 2 CMD ${SM} generate hypercone --outer x.off -o ${W}/na.vtu
         OUTPUT "--outer does not apply to space 'hypercone' \\(it takes --domain, .*--k\\)"
         ABSENT ${W}/na.vtu)
cli_test(option_not_for_space_steps 2 CMD ${SM} generate hypercone --steps 3 -o ${W}/na.vtu
         OUTPUT "--steps does not apply to space 'hypercone'" ABSENT ${W}/na.vtu)
cli_test(option_not_for_space_map 2 CMD ${SM} generate hypercone --map x -o ${W}/na.vtu
         OUTPUT "--map does not apply" ABSENT ${W}/na.vtu)
cli_test(option_not_for_recipe_volume 2
         CMD ${SM} generate blackhole-extruded --max-volume 1 -o ${W}/na.vtu
         OUTPUT "--max-volume does not apply to space 'blackhole-extruded' \\(it takes --steps, --spacing, --subdivisions, --rs, --r-in, --r-out\\)"
         ABSENT ${W}/na.vtu)
cli_test(option_not_for_recipe_tolerance 2
         CMD ${SM} generate blackhole-extruded --tolerance 0.1 -o ${W}/na.vtu
         OUTPUT "--tolerance does not apply" ABSENT ${W}/na.vtu)
cli_test(option_not_for_flat_w 2 CMD ${SM} generate flat --w x -o ${W}/na.vtu
         OUTPUT "--w does not apply to space 'flat'" ABSENT ${W}/na.vtu)
cli_test(space_differs_from_spec 2
         CMD ${SM} generate blackhole --spec ${PROJECT_SOURCE_DIR}/data/spaces/wormhole.toml
             -o ${W}/na.vtu
         OUTPUT "the space 'blackhole' is not the spec file's space 'wormhole'" ABSENT ${W}/na.vtu)

# Help, version and quiet (issue 12, items 13 and 14).
cli_test(help_subcommand 0 CMD ${SM} help OUTPUT "Subcommands:.*generate.*check.*info")
cli_test(help_of_generate 0 CMD ${SM} help generate OUTPUT "--max-edge.*Spaces:.*blackhole")
cli_test(help_unknown_topic 2 CMD ${SM} help bogus OUTPUT "unknown subcommand 'bogus'")
cli_test(version 0 CMD ${SM} --version OUTPUT "spacemesh [0-9]+\\.[0-9]+\\.[0-9]+")
cli_test(generate_help_defaults 0 CMD ${SM} generate --help
         OUTPUT "--quality FLOAT=1.5.*--min-dihedral FLOAT=10.*--sphere-subdivisions INT +icosphere level")
add_test(NAME cli.check_help_without_spaces
         COMMAND ${CMAKE_COMMAND} -DCMD=${SM}|check|--help -DRC=0 -DABSENT_TEXT=Spaces:
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_absent_text.cmake)
add_test(NAME cli.info_help_without_spaces
         COMMAND ${CMAKE_COMMAND} -DCMD=${SM}|info|--help -DRC=0 -DABSENT_TEXT=Spaces:
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_absent_text.cmake)
add_test(NAME cli.generate_quiet_prints_no_table
         COMMAND ${CMAKE_COMMAND} -DCMD=${SM}|generate|flat|--quiet|-o|${W}/quiet.vtu -DRC=0
                 "-DABSENT_TEXT=tet_indices" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_absent_text.cmake)
set_tests_properties(cli.check_help_without_spaces cli.info_help_without_spaces
                     cli.generate_quiet_prints_no_table PROPERTIES LABELS cli)
cli_test(check_json_unreadable 1 CMD ${SM} check ${W}/no_such_mesh.vtu --json
         OUTPUT "\"error\": \"[^\"]*no_such_mesh.vtu: no such file" JSON_PASSED OFF)

# Poor R^4 quality is warned about by info (issue 12, item 12).
cli_test(generate_steep_graph 0 CMD ${SM} generate expr --w "2*tanh(x/0.05)" --no-check --quiet
         -o ${W}/steep.vtu OUTPUT "warning: poor tet quality in R\\^4")
cli_test(info_warns_poor_quality 0 CMD ${SM} info ${W}/steep.vtu
         OUTPUT "warning: poor tet quality in R\\^4: worst minimum dihedral [0-9.]+ deg \\(warned below 1 deg\\)")
set_tests_properties(cli.info_warns_poor_quality PROPERTIES DEPENDS cli.generate_steep_graph)

# The app library's option parsing, flag naming and exit-code policy, without a process.
add_executable(app_options_test app_options_test.cpp)
target_link_libraries(app_options_test PRIVATE spacemesh::app spacemesh_warnings GTest::gtest_main)
gtest_discover_tests(app_options_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)

# The memory bound during TetGen (issue 12, item 3): children's exit code, time and peak RSS.
add_executable(memory_bound_test memory_bound_test.cpp)
target_link_libraries(memory_bound_test PRIVATE spacemesh_warnings GTest::gtest_main)
target_compile_definitions(memory_bound_test PRIVATE SPACEMESH_EXE="$<TARGET_FILE:spacemesh>"
                                                     MEMORY_TEST_WORK_DIR="${W}")
add_dependencies(memory_bound_test spacemesh)
gtest_discover_tests(memory_bound_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)

# generate --from regenerates a mesh from the spec its .vtu stores (other options go on top);
# it excludes --spec, and a .vtu without a stored spec is refused by name.
cli_test(generate_from_stored_spec 0 CMD ${SM} generate --from ${W}/flat.vtu --quiet
         -o ${W}/flat_again.vtu PRESENT ${W}/flat_again.vtu)
set_tests_properties(cli.generate_from_stored_spec PROPERTIES DEPENDS cli.generate_flat)
cli_test(generate_from_with_spec 2
         CMD ${SM} generate --from ${W}/flat.vtu --spec ${PROJECT_SOURCE_DIR}/data/spaces/flat.toml
             -o ${W}/never_from.vtu OUTPUT "--from excludes --spec|--spec excludes --from"
         ABSENT ${W}/never_from.vtu)

# Metric spaces (issue 15): meshes from a metric tensor, with edge lengths and no embedding.
cli_test(generate_hyperbolic 0
         CMD ${SM} generate hyperbolic --param rho=1 --max-edge 1 --quiet -o ${W}/hyp.vtu
             --boundary ${W}/hyp.vtp --bases ${W}/hyp.bases PRESENT ${W}/hyp.bases)
cli_test(check_hyperbolic 0 CMD ${SM} check ${W}/hyp.vtu --json JSON_PASSED ON)
set_tests_properties(cli.check_hyperbolic PROPERTIES DEPENDS cli.generate_hyperbolic)
cli_test(check_hyperbolic_text 0 CMD ${SM} check ${W}/hyp.vtu
         OUTPUT "ok +edge_lengths_realisable.*ok +edge_lengths_shared")
set_tests_properties(cli.check_hyperbolic_text PROPERTIES DEPENDS cli.generate_hyperbolic)
# The round S^3's cap (space spherical): meshed, checked, and refused past the antipode.
cli_test(generate_spherical 0
         CMD ${SM} generate spherical --max-edge 1 --quiet -o ${W}/sph.vtu --bases ${W}/sph.bases
         PRESENT ${W}/sph.bases)
cli_test(check_spherical 0 CMD ${SM} check ${W}/sph.vtu --json JSON_PASSED ON)
set_tests_properties(cli.check_spherical PROPERTIES DEPENDS cli.generate_spherical)
cli_test(spherical_past_antipode 1 CMD ${SM} generate spherical --param rho=3.1 -o ${W}/sbad.vtu
         OUTPUT "spherical: rho / R = 3.1 must be under 0.95 pi" ABSENT ${W}/sbad.vtu)
# The Ellis drainhole (space ellis): meshed, checked, with both mouths; bad parameters refused.
cli_test(generate_ellis 0
         CMD ${SM} generate ellis --max-edge 3 --quiet -o ${W}/ellis.vtu PRESENT ${W}/ellis.vtu)
cli_test(check_ellis 0 CMD ${SM} check ${W}/ellis.vtu --json JSON_PASSED ON)
set_tests_properties(cli.check_ellis PROPERTIES DEPENDS cli.generate_ellis)
cli_test(info_ellis 0 CMD ${SM} info ${W}/ellis.vtu OUTPUT "0 mouth_a .*1 mouth_b ")
set_tests_properties(cli.info_ellis PROPERTIES DEPENDS cli.generate_ellis)
cli_test(ellis_bad_b 1 CMD ${SM} generate ellis --param b=0 -o ${W}/ebad1.vtu
         OUTPUT "ellis: b \\(throat radius\\) must be a finite number > 0, got 0"
         ABSENT ${W}/ebad1.vtu)
cli_test(ellis_bad_l_max 1 CMD ${SM} generate ellis --param l_max=-2 -o ${W}/ebad2.vtu
         OUTPUT "ellis: l_max .* must be a finite number > 0, got -2" ABSENT ${W}/ebad2.vtu)
# The Kerr slice (space kerr-slice): meshed small, checked, with the blackhole's boundary names.
cli_test(generate_kerr_slice 0
         CMD ${SM} generate kerr-slice --param r_out=3 --max-edge 2 --quiet -o ${W}/kerr.vtu
         PRESENT ${W}/kerr.vtu)
cli_test(check_kerr_slice 0 CMD ${SM} check ${W}/kerr.vtu --json JSON_PASSED ON)
set_tests_properties(cli.check_kerr_slice PROPERTIES DEPENDS cli.generate_kerr_slice)
cli_test(info_kerr_slice 0 CMD ${SM} info ${W}/kerr.vtu OUTPUT "r_in=0.789739.*0 outer .*1 inner ")
set_tests_properties(cli.info_kerr_slice PROPERTIES DEPENDS cli.generate_kerr_slice)
cli_test(kerr_slice_bad_r_out 1 CMD ${SM} generate kerr-slice --param r_out=0.5 -o ${W}/kbad.vtu
         OUTPUT "kerr-slice: r_out must be > r_in \\(0.78973944[0-9]*\\), got 0.5" ABSENT ${W}/kbad.vtu)
# The black hole in the isotropic chart (blackhole-isotropic): meshed small, checked, walked by the
# connection model (which the areal blackhole cannot take: its metric is infinite on the horizon).
cli_test(generate_blackhole_isotropic 0
         CMD ${SM} generate blackhole-isotropic --max-edge 3 --quiet -o ${W}/bh_iso.vtu
         PRESENT ${W}/bh_iso.vtu)
cli_test(check_blackhole_isotropic 0 CMD ${SM} check ${W}/bh_iso.vtu --json JSON_PASSED ON)
set_tests_properties(cli.check_blackhole_isotropic PROPERTIES DEPENDS cli.generate_blackhole_isotropic)
cli_test(info_blackhole_isotropic 0 CMD ${SM} info ${W}/bh_iso.vtu
         OUTPUT "blackhole-isotropic  r_in=1  r_out=10  rs=1.*chart bbox   \\[-9.49342.*0 outer .*1 inner ")
set_tests_properties(cli.info_blackhole_isotropic PROPERTIES DEPENDS cli.generate_blackhole_isotropic)
cli_test(ray_blackhole_isotropic_connection 0
         CMD $<TARGET_FILE:spacetrace> ray ${W}/bh_iso.vtu --from 5,0,0 --dir -1,0.3,0 --geodesics connection
         OUTPUT "boundary \"outer\" at chart")
set_tests_properties(cli.ray_blackhole_isotropic_connection PROPERTIES
                     DEPENDS cli.generate_blackhole_isotropic)
cli_test(blackhole_isotropic_bad_r_in 1
         CMD ${SM} generate blackhole-isotropic --param r_in=0.5 -o ${W}/bh_iso_bad.vtu
         OUTPUT "blackhole-isotropic: r_in \\(areal\\) must be >= rs \\(1\\), got 0.5"
         ABSENT ${W}/bh_iso_bad.vtu)
# ctest's lists would split the ';' of --metric, so the six-expression metrics come from specs.
set(MSPEC ${CMAKE_CURRENT_SOURCE_DIR}/metric)
cli_test(generate_metric_flat 0 CMD ${SM} generate --spec ${MSPEC}/flat.toml --quiet
         -o ${W}/mflat.vtu PRESENT ${W}/mflat.vtu)
cli_test(metric_wrong_count 1 CMD ${SM} generate metric --metric "1" -o ${W}/mbad1.vtu
         OUTPUT "six expressions g11.g12.g13.g22.g23.g33, got 1" ABSENT ${W}/mbad1.vtu)
cli_test(metric_wrong_count_spec 1 CMD ${SM} generate --spec ${MSPEC}/five.toml -o ${W}/mbad0.vtu
         OUTPUT "five.toml.*metric.*six expressions.*got 5" ABSENT ${W}/mbad0.vtu)
cli_test(metric_nan 1 CMD ${SM} generate --spec ${MSPEC}/nan.toml -o ${W}/mbad2.vtu
         OUTPUT "metric is NaN in g11 at chart point \\(" ABSENT ${W}/mbad2.vtu)
cli_test(metric_indefinite 1 CMD ${SM} generate --spec ${MSPEC}/indefinite.toml -o ${W}/mbad3.vtu
         OUTPUT "not positive definite at chart point \\(.*smallest eigenvalue is -1" ABSENT
             ${W}/mbad3.vtu)
cli_test(metric_parse_error 1 CMD ${SM} generate --spec ${MSPEC}/parse_error.toml -o ${W}/mbad4.vtu
         OUTPUT "expression metric g33 = \"x\\+\\*y\".*position" ABSENT ${W}/mbad4.vtu)
# --tolerance on a metric space bounds the metric's relative variation over a tet.
cli_test(generate_hyperbolic_tolerance 0
         CMD ${SM} generate hyperbolic --param rho=1 --tolerance 0.5 --quiet -o ${W}/htol.vtu
         PRESENT ${W}/htol.vtu)
cli_test(check_hyperbolic_tolerance 0 CMD ${SM} check ${W}/htol.vtu --json JSON_PASSED ON)
set_tests_properties(cli.check_hyperbolic_tolerance PROPERTIES DEPENDS
                     cli.generate_hyperbolic_tolerance)
cli_test(metric_bad_tolerance 2
         CMD ${SM} generate hyperbolic --tolerance -0.1 -o ${W}/mbad5.vtu
         OUTPUT "--tolerance: must be a finite number > 0, got '-0.1'" ABSENT ${W}/mbad5.vtu)
cli_test(metric_tolerance_not_finite 2
         CMD ${SM} generate kerr-slice --tolerance inf -o ${W}/mbad6.vtu
         OUTPUT "--tolerance: must be a finite number > 0, got 'inf'" ABSENT ${W}/mbad6.vtu)
# The tracer walks an edge-length mesh: by default with the connection model (its metric from
# the named space, whose default parameters made it), which keeps the ray in its plane z = 0
# (the flat walk drifts to z = 0.015), hits in chart coordinates only (no R^4 point);
# --geodesics smooth is refused with the reason.
set(ST_METRIC $<TARGET_FILE:spacetrace>)
cli_test(ray_hyperbolic 0 CMD ${ST_METRIC} ray ${W}/hyp.bases --from 0.1,0,0 --dir 0,1,0
         OUTPUT "boundary \"outer\" at chart \\([^,]*, [^,]*, -?[0-9.]*e-0[5-9]\\)"
         FORBID "will be used")
set_tests_properties(cli.ray_hyperbolic PROPERTIES DEPENDS cli.generate_hyperbolic)
# A mesh made with other parameters than the space's defaults (R = 2): the connection model cannot
# take its metric from the name, so flat geodesics, with a notice saying why.
cli_test(generate_hyperbolic_r2 0
         CMD ${SM} generate hyperbolic --param R=2 --param rho=1 --max-edge 1 --quiet
             -o ${W}/hyp_r2.vtu PRESENT ${W}/hyp_r2.vtu)
cli_test(ray_hyperbolic_other_parameters 0
         CMD ${ST_METRIC} ray ${W}/hyp_r2.vtu --from 0.1,0,0 --dir 0,1,0
         OUTPUT "boundary \"outer\".*edge-length mesh.*does not give the mesh's edge lengths.*flat geodesics \\(exact in the piecewise-flat mesh\\) will be used")
set_tests_properties(cli.ray_hyperbolic_other_parameters PROPERTIES DEPENDS
                     cli.generate_hyperbolic_r2)
cli_test(ray_hyperbolic_smooth 1
         CMD ${ST_METRIC} ray ${W}/hyp.bases --from 0.1,0,0 --dir 0,1,0 --geodesics smooth
         OUTPUT "needs vertex normals.*edge-length mesh has no embedding")
set_tests_properties(cli.ray_hyperbolic_smooth PROPERTIES DEPENDS cli.generate_hyperbolic)
# The connection model takes the metric from the named space (R = 1 here, as its default), and
# the ray stays in its plane z = 0 (the flat walk drifts to z = 0.015).
cli_test(ray_hyperbolic_connection 0
         CMD ${ST_METRIC} ray ${W}/hyp.bases --from 0.1,0,0 --dir 0,1,0 --geodesics connection
         OUTPUT "boundary \"outer\" at chart \\([^,]*, [^,]*, -?[0-9.]*e-0[5-9]\\)")
set_tests_properties(cli.ray_hyperbolic_connection PROPERTIES DEPENDS cli.generate_hyperbolic)
