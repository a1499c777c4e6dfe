#!/usr/bin/env bash
# libgomp's wait policy measured on the paper case, quiet and beside a busy
# process (bench_kernels: paper_step_fast, paper_step_busy), under the
# default policy, OMP_WAIT_POLICY=passive and GOMP_SPINCOUNT=10000, one after
# the other. Writes bench/results/wait_policy_{default,passive,spincount}.json.
# Usage: bench/wait_policy.sh [build dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
for setting in default:X=1 passive:OMP_WAIT_POLICY=passive spincount:GOMP_SPINCOUNT=10000; do
    name=${setting%%:*}
    env "${setting#*:}" "$build/bench/bench_kernels" --benchmark_filter='paper_step_fast/(1|2)|paper_step_busy' \
        --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
        --benchmark_out="bench/results/wait_policy_$name.json" --benchmark_out_format=json
done
