#!/usr/bin/env bash
# Where a whole run's time goes: the paper case (cases/ji2013_uniaxial.toml) as shipped, to its end, under
# `perf record` (software clock, 199 Hz: hardware counters are not exposed on every host), the figures' Python
# included; bench/profile_summary.py groups the samples into the engine's parts and writes
# bench/results/profile_paper_run.json, which tools/docs_tables.py turns into docs/performance.md's table.
# Usage: bench/profile_paper_run.sh [build dir] [threads]     (about 3 to 6 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
threads=${2:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
command="$build/aedem run cases/ji2013_uniaxial.toml --out $work/run --threads $threads"
echo "# $command (under perf record -F 199)" > "$work/run.log"
perf record -F 199 -o "$work/perf.data" -- $command >> "$work/run.log" 2>&1
/usr/bin/python3 bench/profile_summary.py "$work/perf.data" "$work/run.log" bench/results/profile_paper_run.json
