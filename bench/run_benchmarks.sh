#!/usr/bin/env bash
# Runs every benchmark with repetitions and keeps the JSON (medians quoted in
# the README come from these files). Usage: bench/run_benchmarks.sh [build dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
mkdir -p bench/results
for b in bench_kernels bench_cells bench_scaling bench_phases; do
    "$build/bench/$b" --benchmark_repetitions=${AEDEM_BENCH_REPETITIONS:-5} --benchmark_report_aggregates_only=true \
        --benchmark_out="bench/results/$b.json" --benchmark_out_format=json
done
