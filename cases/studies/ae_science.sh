#!/usr/bin/env bash
# The AE science over seeds: moment tensors (dynamic and static), source
# types, detection by the virtual transducers, source location. The paper case
# as it is over eight seeds, and the wave-run case (cases/ji2013_waves.toml: no
# local damping, a third of the loading rate, to strain 0.018) over four, two
# single-thread runs at a time (about 45 minutes on a 2-core machine), with the
# figures of the first seed of each. Keeps the summaries and figures (not the
# runs) in cases/results/ji2013_ae_science/ and cases/results/ji2013_waves/;
# the README's and docs/ae.md's tables are made from them by tools/docs_tables.py.
# Usage: cases/studies/ae_science.sh [aedem binary] [seeds] [wave-run seeds]
set -euo pipefail
cd "$(dirname "$0")/../.."
aedem=${1:-build/aedem}
seeds=${2:-8}
wave_seeds=${3:-4}
scratch=${AEDEM_SCRATCH:-out}
for study in "ji2013_uniaxial ji2013_ae_science $seeds" "ji2013_waves ji2013_waves $wave_seeds"; do
    read -r case keep n <<<"$study"
    mkdir -p "cases/results/$keep"
    "$aedem" ensemble "cases/$case.toml" --seeds "$n" --first-seed 2013 --threads 1 --jobs 2 \
        --set output.figures=false --out "$scratch/ensemble_$case"
    cp "$scratch/ensemble_$case"/ensemble.{json,md,csv} "$scratch/ensemble_$case"/ensemble_runs.csv "cases/results/$keep/"
    "$aedem" plot "$scratch/ensemble_$case/runs/seed_2013"
    cp "$scratch/ensemble_$case"/runs/seed_2013/figures/{moment_tensors,location,fig9_sensors}.png "cases/results/$keep/"
done
