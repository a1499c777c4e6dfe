#!/usr/bin/env bash
# Triaxial compression of the paper's rock: cases/triaxial.toml at confining
# pressures of 0 (uniaxial, the same walls and servo absent), 5, 10 and
# 20 MPa over two seeds each (single-thread runs, two at a time, 10-20
# minutes each on a 2-core machine), then the strength envelope (Mohr-Coulomb
# c and phi by least squares on the peaks), the elastic constants and the
# b value against the confining pressure (tools/triaxial.py). Keeps the
# summaries and figures (not the runs) in cases/results/ji2013_triaxial/; the
# README's rock table is made from them by tools/docs_tables.py.
# Usage: cases/studies/triaxial.sh [aedem binary] [seeds]
set -euo pipefail
cd "$(dirname "$0")/../.."
aedem=${1:-build/aedem}
seeds=${2:-2}
scratch=${AEDEM_SCRATCH:-out/ji2013_triaxial}
keep=cases/results/ji2013_triaxial
mkdir -p "$keep"
for p in 0 5 10 20; do
    "$aedem" ensemble cases/triaxial.toml --seeds "$seeds" --first-seed 2013 --threads 1 --jobs 2 \
        --set confinement.pressure=${p}e6 --set output.figures=false --out "$scratch/p${p}MPa"
    cp "$scratch/p${p}MPa/ensemble_runs.csv" "$keep/runs_p${p}MPa.csv"
    cp "$scratch/p${p}MPa/ensemble.json" "$keep/ensemble_p${p}MPa.json"
done
/usr/bin/python3 tools/triaxial.py "$scratch"/p{0,5,10,20}MPa --out "$keep"
