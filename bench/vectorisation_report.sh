#!/usr/bin/env bash
# The compiler's evidence that the fast kernel's pair loops are vectorised:
# compiles both precisions' translation units with -fopt-info-vec-optimized
# (same flags as the build) and writes, for each loop of the fast kernel's
# parts (kernels/fast/*.hpp) that GCC vectorised, its source line and how many
# specialisations were vectorised at which width, into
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
    echo "# -march=native on $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'), $(grep -q avx512f /proc/cpuinfo && echo with || echo without) AVX-512"
    echo "# count, file:line:column of the loop, width; loops that matter: the pair-law loops (listed below)"
    for v in double mixed; do
        echo "## $v"
        grep "kernels/fast/.*\.hpp" "$tmp/$v.txt" | grep -v "basic block" | sed 's/^.*kernels\///; s/: optimized: / /' |
            sort | uniq -c | sort -k2,2 -k3 -t: -n
    done
    # the law loops: the loop after each `#pragma GCC ivdep`
    echo "## the law loops"
    for f in kernels/fast/*.hpp; do
        grep -n -A1 "#pragma GCC ivdep" "$f" | grep -E "^[0-9]+-" |
            sed -E "s|^([0-9]+)- *|${f#kernels/}:\1: |"
    done
} > "$out"
echo "wrote $out"
