#!/usr/bin/env bash
# The Brazilian disc and the 50 x 100 mm core of the paper's rock
# (cases/brazilian.toml, cases/core_uniaxial.toml) over two seeds each (one
# or two minutes per run). Keeps the summaries and the first seed's figures
# (not the runs) in cases/results/ji2013_brazilian/ and
# cases/results/ji2013_core/; the README's rock table is made from them by
# tools/docs_tables.py.
# Usage: cases/studies/brazilian_core.sh [aedem binary] [seeds]
set -euo pipefail
cd "$(dirname "$0")/../.."
aedem=${1:-build/aedem}
seeds=${2:-2}
for name in brazilian core_uniaxial; do
    keep=cases/results/ji2013_${name%_uniaxial}
    scratch=${AEDEM_SCRATCH:-out}/ji2013_$name
    mkdir -p "$keep"
    "$aedem" ensemble cases/$name.toml --seeds "$seeds" --first-seed 2013 --threads 1 --jobs 1 \
        --set output.figures=false --out "$scratch"
    cp "$scratch"/ensemble.{json,md,csv} "$scratch"/ensemble_runs.csv "$keep/"
    "$aedem" plot "$scratch/runs/seed_2013"
    cp "$scratch"/runs/seed_2013/figures/{fig5_stress_strain_ae,fig6_force_chains}.png "$keep/"
done
