#!/usr/bin/env bash
# The whole paper run (cases/ji2013_uniaxial.toml at the paper's rate and time
# step, AE recording on: energy budget every step, 20 sensors, the kinetic
# recorder), timed by the run itself, in double and mixed precision, one after
# the other. Writes bench/results/paper_run.json (the runs' own wall-time and
# thread lines). Usage: bench/paper_run.sh [build dir] [threads]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
threads=${2:-2}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
rows=()
for precision in double mixed; do
    log="$out/$precision.log"
    "$build/aedem" run cases/ji2013_uniaxial.toml --out "$out/$precision" --threads "$threads" \
        --set "integration.precision=\"$precision\"" --set output.figures=false > "$log"
    wall=$(grep '^wall time' "$log" | sed -E 's/^wall time +([0-9.]+) s \(([0-9.]+) us per step over ([0-9]+) steps.*/\1 \2 \3/')
    used=$(grep '^threads' "$log" | sed -E 's/^threads +//' || true)
    read -r seconds us steps <<< "$wall"
    rows+=("{\"precision\": \"$precision\", \"threads\": $threads, \"wall_seconds\": $seconds, \"us_per_step\": $us, \"steps\": $steps, \"threads_used\": \"$used\"}")
done
{
    model=$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //')
    avx512=$(grep -q ' avx512f' /proc/cpuinfo && echo true || echo false)
    echo "{\"date\": \"$(date -u +%FT%TZ)\", \"version\": \"$("$build/aedem" --version 2>/dev/null | head -1)\","
    echo " \"cpu\": {\"model\": \"$model\", \"avx512\": $avx512}, \"runs\": ["
    (IFS=,; echo "${rows[*]}")
    echo "]}"
} > bench/results/paper_run.json
cat bench/results/paper_run.json
