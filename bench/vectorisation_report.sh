#!/usr/bin/env bash
# The compiler's evidence that the fast kernel's pair loops are vectorised:
# compiles both precisions' translation units with -fopt-info-vec-optimized
# (same flags as the build) and writes, for each loop of
# kernels/fast/fast_kernel_members.hpp that GCC vectorised, its source line and
# how many specialisations were vectorised at which width, into
# bench/results/vectorisation.txt. Usage: bench/vectorisation_report.sh [build dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
root=$PWD
out=bench/results/vectorisation.txt
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for v in double mixed; do # both at once: one core each
    cmd=$(ninja -C "$build" -t commands aedem_kernels | grep "fast_kernel_$v.cpp" | head -1)
    [ -n "$cmd" ] || { echo "no compile command for fast_kernel_$v.cpp in $build" >&2; exit 1; }
    # the build's own command, with the report added and the object sent elsewhere
    cmd=${cmd%% -MD *}
    (cd "$build" && eval "$cmd -fopt-info-vec-optimized=$tmp/$v.txt -o $tmp/$v.o -c $root/kernels/fast/fast_kernel_$v.cpp") &
done
wait
{
    echo "# g++ -fopt-info-vec-optimized on kernels/fast/fast_kernel_{double,mixed}.cpp ($(g++ --version | head -1))"
    echo "# count, file:line:column of the loop, width; loops that matter: the bond law loop and the contact law loop"
    for v in double mixed; do
        echo "## $v"
        grep "fast_kernel_members.hpp" "$tmp/$v.txt" | grep -v "basic block" | sed 's/^.*kernels\///; s/: optimized: / /' |
            sort | uniq -c | sort -k2 -t: -n
        for pattern in "for (std::size_t b = b0; b < b1; ++b) {" "for (std::size_t t = c0; t < touching_count; ++t) {"; do
            line=$(grep -nF "$pattern" kernels/fast/fast_kernel_members.hpp | head -1 | cut -d: -f1)
            echo "line $line: $pattern"
        done
    done
} > "$out"
echo "wrote $out"
