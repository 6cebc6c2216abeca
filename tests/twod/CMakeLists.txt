# 2D spaces (issue 16): library tests, and the command line on 2D meshes (exit codes, messages,
# no partial outputs), in the style of tests/cli.
add_executable(twod_tests twod_test.cpp surface_2d_test.cpp equatorial_slice_test.cpp smooth_2d_test.cpp
                          bases_2d_test.cpp)
target_link_libraries(twod_tests PRIVATE spacemesh::meshing spacemesh::io spacemesh::tracer
                      spacemesh::reference spacemesh_warnings GTest::gtest_main)
# The 2D .bases reader reads a version-1 file from data/ (an older file must still load).
target_compile_definitions(twod_tests PRIVATE TWOD_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(twod_tests PROPERTIES LABELS twod DISCOVERY_TIMEOUT 60)
# spacetrace on a 2D .bases file against the .vtu of the same mesh (the built binary, end to end).
add_executable(bases_2d_cli_test bases_2d_cli_test.cpp)
target_link_libraries(bases_2d_cli_test PRIVATE spacemesh::meshing spacemesh::io spacemesh_warnings
                      nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(bases_2d_cli_test PRIVATE SPACETRACE="$<TARGET_FILE:spacetrace>"
                           TWOD_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(bases_2d_cli_test spacetrace)
gtest_discover_tests(bases_2d_cli_test PROPERTIES LABELS "twod;cli" DISCOVERY_TIMEOUT 60)
# The OpenCL 2D walk against the CPU one, only where OpenCL is built (skipped without a device).
if(SPACEMESH_OPENCL)
  add_executable(opencl_2d_tests opencl_2d_test.cpp)
  target_link_libraries(opencl_2d_tests PRIVATE spacemesh::meshing spacemesh::tracer
                        spacemesh_warnings GTest::gtest_main)
  gtest_discover_tests(opencl_2d_tests PROPERTIES LABELS twod DISCOVERY_TIMEOUT 60)
endif()

set(SM $<TARGET_FILE:spacemesh>)
set(ST $<TARGET_FILE:spacetrace>)
set(W ${CMAKE_CURRENT_BINARY_DIR})
set(D ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(EXPECT ${PROJECT_SOURCE_DIR}/tests/cli/expect.cmake)

function(twod_cli_test name rc)
  cmake_parse_arguments(T "" "OUTPUT;ABSENT;PRESENT;JSON_PASSED;DEPENDS" "CMD" ${ARGN})
  set(defs -DRC=${rc})
  foreach(key OUTPUT ABSENT PRESENT JSON_PASSED)
    if(DEFINED T_${key})
      list(APPEND defs "-D${key}=${T_${key}}")
    endif()
  endforeach()
  string(REPLACE ";" "|" cmd "${T_CMD}")
  add_test(NAME twod.${name} COMMAND ${CMAKE_COMMAND} "-DCMD=${cmd}" ${defs} -P ${EXPECT})
  set_tests_properties(twod.${name} PROPERTIES LABELS twod)
  if(DEFINED T_DEPENDS)
    set_tests_properties(twod.${name} PROPERTIES DEPENDS twod.${T_DEPENDS})
  endif()
endfunction()

twod_cli_test(generate_blackhole 0
              CMD ${SM} generate --dim 2 blackhole --rs 1 --r-in 1 --r-out 10 --max-edge 1 --quiet
                  -o ${W}/bh2.vtu
              PRESENT ${W}/bh2.vtu)
twod_cli_test(generate_flat_box 0
              CMD ${SM} generate --dim 2 flat --domain box:0,0,2,1 --max-edge 0.2 --quiet
                  -o ${W}/box2.vtu
              PRESENT ${W}/box2.vtu)
twod_cli_test(generate_3d_flat 0
              CMD ${SM} generate flat --max-volume 0.05 --quiet -o ${W}/flat3.vtu
              PRESENT ${W}/flat3.vtu)
twod_cli_test(check_blackhole_json 0 CMD ${SM} check ${W}/bh2.vtu --json JSON_PASSED ON
              DEPENDS generate_blackhole)
twod_cli_test(check_blackhole_text 0 CMD ${SM} check ${W}/bh2.vtu
              OUTPUT "2D space-mesh.*manifold.*2 boundary loops" DEPENDS generate_blackhole)
twod_cli_test(info_blackhole 0 CMD ${SM} info ${W}/bh2.vtu
              OUTPUT "blackhole \\(2D\\).*triangles +[0-9]+" DEPENDS generate_blackhole)
twod_cli_test(ray_json 0
              CMD ${ST} ray ${W}/bh2.vtu --from 5,0 --dir 0,1 --json
              OUTPUT "\"hit\":{\"chart\":\\[[-0-9.e]+,[-0-9.e]+\\],\"embedding\":\\[[-0-9.e]+,[-0-9.e]+,[-0-9.e]+\\],\"boundary\":\"outer\""
              DEPENDS generate_blackhole)
twod_cli_test(rays_file_json 0
              CMD ${ST} ray ${W}/bh2.vtu --rays ${D}/rays2d.txt --json
              OUTPUT "\"outer\".*\"inner\".*\"status\":\"outside\".*\"outer\""
              DEPENDS generate_blackhole)
twod_cli_test(fan 0
              CMD ${ST} fan ${W}/bh2.vtu --from 8,-3 --dir -1,0.2 --spread 40 --count 7
                  -o ${W}/fan.vtp
              PRESENT ${W}/fan.vtp DEPENDS generate_blackhole)
twod_cli_test(path 0
              CMD ${ST} path ${W}/bh2.vtu --from 8,-3 --dir -1,0.2 -o ${W}/path2.vtp
              PRESENT ${W}/path2.vtp DEPENDS generate_blackhole)

# Bad input: clear message, exit 1 (2 for usage: a vector of the wrong shape for the file, as in
# 3D), nothing written.
twod_cli_test(ray_off_surface 1 CMD ${ST} ray ${W}/bh2.vtu --from 0.5,0 --dir 1,0
              OUTPUT "--from 0.5,0 is off the surface" DEPENDS generate_blackhole)
# --geodesics on 2D files: flat and smooth are accepted by ray, path, fan and render; anything
# else, and --launch (which follows --geodesics in 2D), is a usage error that writes nothing.
twod_cli_test(ray_geodesics_flat 0
              CMD ${ST} ray ${W}/bh2.vtu --from 5,0 --dir 0,1 --json --geodesics flat
              OUTPUT "\"boundary\":\"outer\"" DEPENDS generate_blackhole)
twod_cli_test(fan_geodesics_smooth 0
              CMD ${ST} fan ${W}/bh2.vtu --from 8,-3 --dir -1,0.2 --count 3 --geodesics smooth
                  -o ${W}/fan_smooth.vtp
              PRESENT ${W}/fan_smooth.vtp DEPENDS generate_blackhole)
twod_cli_test(render_geodesics_flat 0
              CMD ${ST} render ${W}/bh2.vtu --eye 5,0 --look -1,0 --size 32x4 --geodesics flat
                  -o ${W}/view_flat.png
              PRESENT ${W}/view_flat.png DEPENDS generate_blackhole)
twod_cli_test(path_geodesics_bad 2
              CMD ${ST} path ${W}/bh2.vtu --from 5,0 --dir 0,1 --geodesics smooth-unlifted
                  -o ${W}/path_bad.vtp
              OUTPUT "--geodesics smooth-unlifted on a 2D space-mesh: expected flat or smooth"
              ABSENT ${W}/path_bad.vtp DEPENDS generate_blackhole)
twod_cli_test(ray_launch_refused 2
              CMD ${ST} ray ${W}/bh2.vtu --from 5,0 --dir 0,1 --launch smooth
              OUTPUT "--launch does not apply to a 2D space-mesh" DEPENDS generate_blackhole)
twod_cli_test(fan_off_surface 1
              CMD ${ST} fan ${W}/bh2.vtu --from 20,0 --dir 1,0 -o ${W}/fan_off.vtp
              OUTPUT "off the surface" ABSENT ${W}/fan_off.vtp DEPENDS generate_blackhole)
twod_cli_test(ray_3d_start_on_2d_mesh 2 CMD ${ST} ray ${W}/bh2.vtu --from 5,0,0 --dir 0,1,0
              OUTPUT "has 3 components, but .*bh2.vtu is a 2D space-mesh"
              DEPENDS generate_blackhole)
twod_cli_test(rays_file_3d_lines_on_2d_mesh 1
              CMD ${ST} ray ${W}/bh2.vtu --rays ${D}/rays3d_on_2d.txt
              OUTPUT "rays3d_on_2d.txt:1: expected 'x y dx dy' \\(a 2D space-mesh\\), got 6"
              DEPENDS generate_blackhole)
twod_cli_test(ray_2d_start_on_3d_mesh 2 CMD ${ST} ray ${W}/flat3.vtu --from 0.1,0.2 --dir 1,0
              OUTPUT "flat3.vtu is a 3D space-mesh, but --from 0.1,0.2 has 2 components"
              DEPENDS generate_3d_flat)
twod_cli_test(fan_on_3d_mesh 1
              CMD ${ST} fan ${W}/flat3.vtu --from 0.1,0.2 --dir 1,0 -o ${W}/fan3.vtp
              OUTPUT "fan draws geodesics on a 2D space-mesh" ABSENT ${W}/fan3.vtp
              DEPENDS generate_3d_flat)
twod_cli_test(render_2d_mesh 0
              CMD ${ST} render ${W}/bh2.vtu --eye 5,0 --look 0,1 --size 120x8 -o ${W}/render2d.png
              OUTPUT "wrote .*render2d.png \\(120 rays, 120 reached a boundary\\)"
              PRESENT ${W}/render2d.png DEPENDS generate_blackhole)
twod_cli_test(render_2d_panorama 0
              CMD ${ST} render ${W}/bh2.vtu --eye 5,0 --look 0,1 --camera panorama --size 90x4
                  -o ${W}/render2d_pano.png
              PRESENT ${W}/render2d_pano.png DEPENDS generate_blackhole)
# --device on 2D: the OpenCL walk where it is built (float: the same exit as the CPU's), a usage
# error for a bad device or for --precision, and "not built" where OpenCL is off.
if(SPACEMESH_OPENCL)
  twod_cli_test(ray_opencl 0
                CMD ${ST} ray ${W}/bh2.vtu --from 5,0 --dir 0,1 --device opencl --json
                OUTPUT "\"boundary\":\"outer\"" DEPENDS generate_blackhole)
  twod_cli_test(rays_file_opencl 0
                CMD ${ST} ray ${W}/bh2.vtu --rays ${D}/rays2d.txt --device opencl --json
                OUTPUT "\"outer\".*\"inner\".*\"status\":\"outside\".*\"outer\""
                DEPENDS generate_blackhole)
  # path and fan on OpenCL: the same .vtp, and the log names the device.
  twod_cli_test(fan_opencl 0
                CMD ${ST} fan ${W}/bh2.vtu --from 8,-3 --dir -1,0.2 --spread 40 --count 7
                    --device opencl -o ${W}/fan_cl.vtp
                OUTPUT "walked 7 paths on OpenCL .*\\(float\\).*wrote 7 geodesics"
                PRESENT ${W}/fan_cl.vtp DEPENDS generate_blackhole)
  twod_cli_test(path_opencl 0
                CMD ${ST} path ${W}/bh2.vtu --from 8,-3 --dir -1,0.2 --device opencl
                    --geodesics flat -o ${W}/path2_cl.vtp
                OUTPUT "walked 1 paths on OpenCL .*\\(float\\)" PRESENT ${W}/path2_cl.vtp
                DEPENDS generate_blackhole)
  twod_cli_test(render_2d_opencl 0
                CMD ${ST} render ${W}/bh2.vtu --eye 5,0 --look 0,1 --size 120x8 --device opencl
                    -o ${W}/render2d_cl.png
                OUTPUT "120 reached a boundary.*walked 120 rays on OpenCL .*\\(float\\)"
                PRESENT ${W}/render2d_cl.png DEPENDS generate_blackhole)
else()
  twod_cli_test(ray_opencl_not_built 1
                CMD ${ST} ray ${W}/bh2.vtu --from 5,0 --dir 0,1 --device opencl
                OUTPUT "opencl: not built" DEPENDS generate_blackhole)
endif()
twod_cli_test(fan_default_cpu 0
              CMD ${ST} fan ${W}/bh2.vtu --from 8,-3 --dir -1,0.2 --count 3 -o ${W}/fan_cpu.vtp
              OUTPUT "walked 3 paths on CPU \\(double\\)" DEPENDS generate_blackhole)
twod_cli_test(fan_bad_device 2
              CMD ${ST} fan ${W}/bh2.vtu --from 8,-3 --dir -1,0.2 --device gpu -o ${W}/fan_gpu.vtp
              OUTPUT "--device must be auto, cpu, opencl or opencl:P:D, not .gpu." ABSENT ${W}/fan_gpu.vtp
              DEPENDS generate_blackhole)
twod_cli_test(path_3d_device 2
              CMD ${ST} path ${W}/flat3.vtu --from 0.1,0.2,0.3 --dir 1,0,0 --device opencl
                  -o ${W}/path3_cl.vtp
              OUTPUT "--device applies to path on a 2D space-mesh" ABSENT ${W}/path3_cl.vtp
              DEPENDS generate_3d_flat)
twod_cli_test(render_2d_default_cpu 0
              CMD ${ST} render ${W}/bh2.vtu --eye 5,0 --look 0,1 --size 60x4
                  -o ${W}/render2d_cpu.png
              OUTPUT "walked 60 rays on CPU \\(double\\)" DEPENDS generate_blackhole)
twod_cli_test(render_2d_bad_device 2
              CMD ${ST} render ${W}/bh2.vtu --eye 5,0 --look 0,1 --device gpu
                  -o ${W}/render2d_gpu.png
              OUTPUT "--device must be auto, cpu, opencl or opencl:P:D, not .gpu." ABSENT ${W}/render2d_gpu.png
              DEPENDS generate_blackhole)
twod_cli_test(ray_2d_precision 2
              CMD ${ST} ray ${W}/bh2.vtu --from 5,0 --dir 0,1 --precision double
              OUTPUT "--precision does not apply to a 2D space-mesh" DEPENDS generate_blackhole)
twod_cli_test(render_2d_3d_eye 2
              CMD ${ST} render ${W}/bh2.vtu --eye 5,0,0 --look 0,1,0 -o ${W}/render2d_3d.png
              OUTPUT "has 3 components, but .*bh2.vtu is a 2D space-mesh"
              ABSENT ${W}/render2d_3d.png DEPENDS generate_blackhole)
twod_cli_test(render_2d_fisheye 2
              CMD ${ST} render ${W}/bh2.vtu --eye 5,0 --look 0,1 --camera fisheye
                  -o ${W}/render2d_fish.png
              OUTPUT "--camera fisheye does not apply to a 2D space-mesh"
              ABSENT ${W}/render2d_fish.png DEPENDS generate_blackhole)
twod_cli_test(render_2d_up 2
              CMD ${ST} render ${W}/bh2.vtu --eye 5,0 --look 0,1 --up 0,0,1
                  -o ${W}/render2d_up.png
              OUTPUT "--up does not apply to a 2D space-mesh" ABSENT ${W}/render2d_up.png
              DEPENDS generate_blackhole)
twod_cli_test(render_2d_off_surface 1
              CMD ${ST} render ${W}/bh2.vtu --eye 0.5,0 --look 0,1 -o ${W}/render2d_off.png
              OUTPUT "--eye 0.5,0 is off the surface" ABSENT ${W}/render2d_off.png
              DEPENDS generate_blackhole)
twod_cli_test(generate_unknown_space 1
              CMD ${SM} generate --dim 2 klein --quiet -o ${W}/klein2.vtu
              OUTPUT "unknown 2D space 'klein'" ABSENT ${W}/klein2.vtu)
twod_cli_test(generate_bad_parameter 1
              CMD ${SM} generate --dim 2 blackhole --r-in 0.5 --quiet -o ${W}/bad2.vtu
              OUTPUT "r_in must be >= rs" ABSENT ${W}/bad2.vtu)
twod_cli_test(generate_flag_not_2d 2
              CMD ${SM} generate --dim 2 flat --max-volume 0.1 -o ${W}/vol2.vtu
              OUTPUT "--max-volume does not apply to 2D spaces" ABSENT ${W}/vol2.vtu)

# The wormhole, the cone and the torus (closed: no boundary, so a ray runs to --max-steps; its
# chart is reported in the fundamental domain [0, 2 pi)^2).
twod_cli_test(generate_wormhole 0
              CMD ${SM} generate --dim 2 wormhole --rs 1 --r-out 6 --max-edge 1 --quiet
                  -o ${W}/wh2.vtu
              PRESENT ${W}/wh2.vtu)
twod_cli_test(ray_wormhole_through_throat 0
              CMD ${ST} ray ${W}/wh2.vtu --from 4,0 --dir -1,0 --json
              OUTPUT "\"boundary\":\"mouth_b\"" DEPENDS generate_wormhole)
twod_cli_test(generate_hypercone 0
              CMD ${SM} generate --dim 2 hypercone --param k=0.5 --r-out 2 --max-edge 0.5 --quiet
                  -o ${W}/cone2.vtu
              PRESENT ${W}/cone2.vtu)
twod_cli_test(generate_torus 0
              CMD ${SM} generate --dim 2 torus --param R=2 --param a=1 --max-edge 0.6 --quiet
                  -o ${W}/torus2.vtu
              PRESENT ${W}/torus2.vtu)
twod_cli_test(check_torus 0 CMD ${SM} check ${W}/torus2.vtu
              OUTPUT "all checks passed \\(0 boundary loops\\)" DEPENDS generate_torus)
twod_cli_test(ray_torus_wraps 0
              CMD ${ST} ray ${W}/torus2.vtu --from 6,0.2 --dir 1,0.3 --max-steps 500 --json
              OUTPUT "\"status\":\"max_steps\",\"hit\":{\"chart\":\\[[0-6]\\.[0-9e-]+,[0-6]\\.[0-9e-]+\\]"
              DEPENDS generate_torus)
twod_cli_test(generate_torus_bad_radii 1
              CMD ${SM} generate --dim 2 torus --param R=1 --param a=2 --quiet -o ${W}/torus_bad.vtu
              OUTPUT "R must be > a" ABSENT ${W}/torus_bad.vtu)
twod_cli_test(generate_expr 0
              CMD ${SM} generate --dim 2 expr --w "0.3*(x^2+y^2)" --domain disc:1 --max-edge 0.3
                  --quiet -o ${W}/expr2.vtu
              PRESENT ${W}/expr2.vtu)
twod_cli_test(generate_expr_nan 1
              CMD ${SM} generate --dim 2 expr --w "log(x)" --quiet -o ${W}/expr_nan.vtu
              OUTPUT "is NaN at chart point" ABSENT ${W}/expr_nan.vtu)

# The imported surface (`surface`): an icosphere file is the space; points and directions are R^3.
twod_cli_test(generate_surface 0
              CMD ${SM} generate --dim 2 surface --surface ${D}/icosphere2.off --quiet
                  -o ${W}/sphere2.vtu
              OUTPUT "162 vertices, 320 triangles .*0 boundary loops" PRESENT ${W}/sphere2.vtu)
twod_cli_test(check_surface 0 CMD ${SM} check ${W}/sphere2.vtu
              OUTPUT "all checks passed \\(0 boundary loops\\)" DEPENDS generate_surface)
twod_cli_test(ray_surface 0
              CMD ${ST} ray ${W}/sphere2.vtu --from 0,0,1 --dir 1,0,0 --max-steps 40 --json
              OUTPUT "\"status\":\"max_steps\",\"hit\":{\"chart\":null,\"embedding\":" DEPENDS generate_surface)
twod_cli_test(ray_surface_2d_start 2
              CMD ${ST} ray ${W}/sphere2.vtu --from 0,1 --dir 1,0
              OUTPUT "--from on an imported surface .* expects X,Y,Z" DEPENDS generate_surface)
twod_cli_test(ray_surface_off 1
              CMD ${ST} ray ${W}/sphere2.vtu --from 0,0,3 --dir 1,0,0
              OUTPUT "--from 0,0,3 is off the surface \\(the nearest point of .*sphere2.vtu is 2"
              DEPENDS generate_surface)
twod_cli_test(fan_surface 0
              CMD ${ST} fan ${W}/sphere2.vtu --from 0,0,1 --dir 1,0,0 --spread 90 --count 5
                  --max-steps 60 -o ${W}/sphere_fan.vtp
              OUTPUT "wrote 5 geodesics" PRESENT ${W}/sphere_fan.vtp DEPENDS generate_surface)
twod_cli_test(render_surface 1
              CMD ${ST} render ${W}/sphere2.vtu --eye 0,1 --look 1,0 -o ${W}/sphere_view.png
              OUTPUT "an imported surface has no chart" ABSENT ${W}/sphere_view.png
              DEPENDS generate_surface)
twod_cli_test(generate_surface_missing 1
              CMD ${SM} generate --dim 2 surface --surface ${W}/no_such.off --quiet
                  -o ${W}/missing2.vtu
              OUTPUT "no_such.off: no such surface file" ABSENT ${W}/missing2.vtu)
twod_cli_test(generate_surface_non_manifold 1
              CMD ${SM} generate --dim 2 surface --surface ${D}/fin.off --quiet -o ${W}/fin2.vtu
              OUTPUT "fin.off: the surface is non-manifold" ABSENT ${W}/fin2.vtu)
twod_cli_test(generate_surface_no_file 2
              CMD ${SM} generate --dim 2 surface --quiet -o ${W}/nofile2.vtu
              OUTPUT "needs --surface FILE" ABSENT ${W}/nofile2.vtu)
twod_cli_test(generate_surface_max_edge 2
              CMD ${SM} generate --dim 2 surface --surface ${D}/icosphere2.off --max-edge 0.1
                  -o ${W}/me2.vtu
              OUTPUT "takes --surface, -o" ABSENT ${W}/me2.vtu)
twod_cli_test(generate_surface_3d 2
              CMD ${SM} generate flat --surface ${D}/icosphere2.off -o ${W}/s3.vtu
              OUTPUT "--surface applies to --dim 2 surface" ABSENT ${W}/s3.vtu)
twod_cli_test(ray_surface_max_length 0
              CMD ${ST} ray ${W}/sphere2.vtu --from 0,0,1 --dir 1,0,0 --max-length 1.5
              OUTPUT "^length at R\\^3 \\([0-9.e-]+, [0-9.e-]+, [0-9.e-]+\\), length 1.5, "
              DEPENDS generate_surface)

# The 2D .bases file beside the .vtu.
twod_cli_test(generate_with_bases 0
              CMD ${SM} generate --dim 2 flat --max-edge 0.3 --bases ${W}/flat2.bases2d --quiet
                  -o ${W}/flat2b.vtu
              PRESENT ${W}/flat2.bases2d)
