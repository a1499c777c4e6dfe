#!/usr/bin/env bash
# Runs every libFuzzer target for SECONDS each from the seed corpus in
# tests/fuzz/corpus (new inputs go to a scratch copy, not into the repo).
# Prints executions per target; exits 1 on any crash, leak, timeout or
# sanitizer report (libFuzzer's own exit status), leaving the reproducer in
# the scratch folder it names.
# Usage: run_fuzzers.sh BUILD_DIR [SECONDS]
set -uo pipefail
build=$1
seconds=${2:-60}
here=$(cd "$(dirname "$0")" && pwd)
scratch=$(mktemp -d /tmp/aedem_fuzz_run.XXXXXX)
total=0
failed=0
for target in case_config particle_csv catalogue_csv checkpoint; do
    cp -r "$here/corpus/$target" "$scratch/$target"
    mkdir -p "$scratch/artifacts_$target"
    log="$scratch/$target.log"
    (cd "$scratch" && "$build/tests/fuzz/fuzz_$target" "$scratch/$target" -max_total_time="$seconds" -max_len=4096 \
        -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$scratch/artifacts_$target/" \
        > "$log" 2>&1)
    status=$?
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
    runs=${runs:-0}
    total=$((total + runs))
    if [ "$status" -ne 0 ]; then
        failed=$((failed + 1))
        echo "fuzz_$target: FAILED (exit $status) after $runs executions; log and reproducer in $scratch"
        tail -40 "$log"
    else
        echo "fuzz_$target: $runs executions in ${seconds} s, 0 crashes"
    fi
done
echo "fuzzing: $total executions over 4 targets, $failed failing target(s)"
[ "$failed" -eq 0 ] && rm -rf "$scratch"
[ "$failed" -eq 0 ]
