#!/usr/bin/env bash
# CI stage: the tracer without OpenCL. Configures a second build folder with
# -DSPACEMESH_OPENCL=OFF (no OpenCL headers or library used), builds spacemesh (the script tests
# mesh with it), spacetrace and the tests that exercise the walkers (ctest labels tracer and
# reference), checks that nothing links OpenCL, and runs those tests on the CPU walker alone.
# .ci/run calls it after the README's test command; run it by hand with:
# bash scripts/check_no_opencl.sh
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
build=${SPACEMESH_NO_OPENCL_BUILD_DIR:-build-no-opencl}

launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DSPACEMESH_OPENCL=OFF \
  -DSPACEMESH_BUILD_BENCHMARKS=OFF "${launcher[@]}"
cmake --build "$build" -j2 --target spacemesh spacetrace walk_kernel_test flat_space_test bases_file_test \
  blackhole_test render_test walk_bounds_test smooth_walk_test backends_test spacetrace_cli_test \
  radial_geodesic_test fidelity_test objects_test spacetrace_scene_test lanes_walk_test \
  chart_map_test isotropic_blackhole_test

if grep -qi "opencl" "$build/apps/CMakeFiles/spacetrace.dir/link.txt"; then
  echo "check_no_opencl: spacetrace links OpenCL in a SPACEMESH_OPENCL=OFF build" >&2
  exit 1
fi
if [ -e "$build/tests/tracer/opencl_test" ]; then
  echo "check_no_opencl: opencl_test was built although OpenCL is off" >&2
  exit 1
fi
ctest --test-dir "$build" --output-on-failure -j2 -L "tracer|reference"
echo ".ci/run: SPACEMESH_OPENCL=OFF build and tests finished in $(( $(date +%s) - start )) s"
