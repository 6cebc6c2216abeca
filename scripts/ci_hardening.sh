#!/usr/bin/env bash
# The hardening stages of CI (issue 6): a second build with ASan + UBSan that runs the whole ctest
# suite, then the libFuzzer targets (clang), each for a bounded time from its seed corpus.
# .ci/run calls this after the README's test command (SPACEMESH_CI_HARDENING=0 skips it); run it
# by hand with: bash scripts/ci_hardening.sh
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)

# Second build: AddressSanitizer and UndefinedBehaviorSanitizer on every target; the whole ctest
# suite runs again in it, and any sanitizer report fails its test (docs/errors.md). The walk
# kernel's bounds assertions are on in this build too.
stage=$(date +%s)
# ccache where it is installed (a development machine; CI's fresh one has none).
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Release -DSPACEMESH_SANITIZE="address;undefined" \
  -DSPACEMESH_KERNEL_BOUNDS_CHECKS=ON -DSPACEMESH_BUILD_BENCHMARKS=OFF "${launcher[@]}"
cmake --build build-sanitize -j2
echo ".ci/run: sanitizer build finished in $(( $(date +%s) - stage )) s"
stage=$(date +%s)
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0
ctest --test-dir build-sanitize --output-on-failure -j2 --timeout 1500
echo ".ci/run: sanitized test suite finished in $(( $(date +%s) - stage )) s"

# Third build: the libFuzzer targets (clang, with ASan and UBSan), each run for a bounded time
# from its seed corpus after replaying it.
stage=$(date +%s)
if ! command -v clang++ >/dev/null ||
   ! compgen -G "/usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a" >/dev/null; then
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev
fi
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DSPACEMESH_FUZZ=ON \
  -DSPACEMESH_SANITIZE="address;undefined" -DSPACEMESH_BUILD_BENCHMARKS=OFF "${launcher[@]}"
cmake --build build-fuzz -j2 --target fuzz_targets
ctest --test-dir build-fuzz --output-on-failure -L fuzz
# CI fuzzing is a reproducible regression run: a fixed seed and a fixed number of runs per target
# (about 30 s each here; rays traces every accepted file through the whole `ray` command, mesh
# load included, so it gets fewer runs for the same time), from the checked-in seeds and an emptied scratch corpus, so a clean run
# on one machine is a clean run on any machine with the same toolchain. Finding new bugs is the
# job of the long campaigns run by hand (docs/errors.md gives their totals);
# SPACEMESH_FUZZ_SCALE multiplies the runs (e.g. 10 for a longer local check).
fuzz_work=build-fuzz/fuzz-work
rm -rf "$fuzz_work"
scale=${SPACEMESH_FUZZ_SCALE:-1}
# A request beyond the address space fails (VTK then reports an error, as it does in release
# builds) instead of aborting ASan; the RSS limit still catches memory that is really used.
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
export LSAN_OPTIONS=suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0
for entry in bases_file:40000 bases2d:200000 vtu:2500 spec:250000 surface:40000 rays:10000 \
    camera_path:150000; do
  target=${entry%%:*}
  runs=$(( ${entry##*:} * scale ))
  # New inputs go to the scratch corpus and reproducers to the artifact folder; the checked-in
  # seeds are only read.
  mkdir -p "$fuzz_work/$target" "$fuzz_work/artifacts"
  dict=()
  if [ -f "tests/fuzz/$target.dict" ]; then dict=(-dict="tests/fuzz/$target.dict"); fi
  "build-fuzz/tests/fuzz/fuzz_$target" -seed=1 -runs="$runs" -max_total_time=600 -timeout=30 \
    -rss_limit_mb=2560 -malloc_limit_mb=1048576 -print_final_stats=1 \
    -artifact_prefix="$fuzz_work/artifacts/$target-" "${dict[@]}" "$fuzz_work/$target" \
    "tests/fuzz/corpus/$target"
done
echo ".ci/run: fuzz build and fuzzing finished in $(( $(date +%s) - stage )) s"
echo ".ci/run: finished in $(( $(date +%s) - start )) s"
