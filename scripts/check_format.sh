#!/usr/bin/env bash
# Fails when any C, C++ or OpenCL source in the repository differs from what clang-format makes
# of it with the root .clang-format. `bash scripts/check_format.sh --fix` rewrites them instead.
# Fuzz corpora and bad-input data are inputs, not sources, and are left alone.
set -euo pipefail
cd "$(dirname "$0")/.."

mapfile -t files < <(git ls-files '*.cpp' '*.h' '*.cl' |
  grep -v -e '^tests/fuzz/corpus/' -e '^tests/fuzz/crashes/' -e '^tests/bad_input/data/')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  echo "check_format: formatted ${#files[@]} files"
  exit 0
fi
if ! clang-format --dry-run --Werror "${files[@]}"; then
  echo "check_format: the files above differ from clang-format; run 'bash scripts/check_format.sh --fix'" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files match .clang-format ($(clang-format --version))"
