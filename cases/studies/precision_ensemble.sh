#!/usr/bin/env bash
# Double against mixed precision over the same seeds: the paper specimen at
# 0.3 m/s (the accuracy study's recommended rate) with the paper's dt, six
# seeds per precision, two single-thread runs at a time. Keeps each
# ensemble's summaries (not the runs) in
# cases/results/ji2013_precision_ensemble/{double,mixed}/; docs/accuracy.md's
# table is made from them by tools/docs_tables.py.
# Usage: cases/studies/precision_ensemble.sh [aedem binary] [seeds]
set -euo pipefail
cd "$(dirname "$0")/../.."
aedem=${1:-build/aedem}
seeds=${2:-6}
scratch=${AEDEM_SCRATCH:-out/precision_ensemble}
for precision in double mixed; do
    "$aedem" ensemble cases/ji2013_uniaxial.toml --seeds "$seeds" --first-seed 2013 --threads 1 --jobs 2 \
        --set platens.top_velocity=0.3 --set integration.dt=7.5e-8 --set "integration.precision=\"$precision\"" \
        --set output.figures=false --out "$scratch/$precision"
    keep=cases/results/ji2013_precision_ensemble/$precision
    mkdir -p "$keep"
    cp "$scratch/$precision"/ensemble.{json,md,csv} "$scratch/$precision"/ensemble_runs.csv "$keep/"
done
