#!/usr/bin/env bash
# Every C++ source of the repository is as clang-format (the root's
# .clang-format) writes it. Prints the offending lines and fails otherwise;
# `clang-format -i FILE` mends a file.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format > /dev/null || { echo "clang-format is not installed (bash .ci/build --tests installs it)"; exit 1; }
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h')
[ ${#files[@]} -gt 0 ] || { echo "no C++ sources found (not a git checkout?)"; exit 1; }
clang-format --dry-run -Werror "${files[@]}"
echo "${#files[@]} files formatted as .clang-format says ($(clang-format --version))"
