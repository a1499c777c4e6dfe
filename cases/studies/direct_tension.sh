#!/usr/bin/env bash
# Direct tension of the paper's rock (cases/direct_tension.toml) over two
# seeds (single-thread runs, two at a time, a few minutes each on a 2-core
# machine). Keeps the summaries (not the runs) in cases/results/ji2013_tension/;
# the README's rock table is made from them and from the triaxial study by
# tools/docs_tables.py.
# Usage: cases/studies/direct_tension.sh [aedem binary] [seeds]
set -euo pipefail
cd "$(dirname "$0")/../.."
aedem=${1:-build/aedem}
seeds=${2:-2}
scratch=${AEDEM_SCRATCH:-out/ji2013_tension}
keep=cases/results/ji2013_tension
mkdir -p "$keep"
"$aedem" ensemble cases/direct_tension.toml --seeds "$seeds" --first-seed 2013 --threads 1 --jobs 2 \
    --set output.figures=false --out "$scratch"
cp "$scratch"/ensemble.{json,md,csv} "$scratch"/ensemble_runs.csv "$keep/"
"$aedem" plot "$scratch/runs/seed_2013"
cp "$scratch"/runs/seed_2013/figures/{fig5_stress_strain_ae,fig6_force_chains}.png "$keep/"
