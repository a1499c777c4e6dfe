#!/usr/bin/env bash
# After the peak: rolling resistance against local damping on the paper
# specimen at the paper's rate (0.03 m/s) and time step, one seed (the case's
# own). Every variant sets rolling.coefficient, integration.local_damping and
# material.restitution, so the table does not depend on what the case file
# has chosen. Two runs at a time, one thread each.
# Usage: bash cases/studies/ji2013_rolling.sh [OUT]   (about 15 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-out/ji2013_rolling}
common=(--threads 1 --overwrite --set output.figures=false)
names=(
    "no rolling, local damping 0.7, e 0.5"
    "no rolling, local damping 0.1, e 0.5"
    "mu_r 0.1, local damping 0, e 0.5"
    "mu_r 0.5, local damping 0.1, e 0.5"
    "mu_r 0.5, local damping 0.1, e 0.2 (the case)"
    "mu_r 1, local damping 0.1, e 0.2"
)
changes=(
    "rolling.coefficient=0 integration.local_damping=0.7 material.restitution=0.5"
    "rolling.coefficient=0 integration.local_damping=0.1 material.restitution=0.5"
    "rolling.coefficient=0.1 integration.local_damping=0 material.restitution=0.5"
    "rolling.coefficient=0.5 integration.local_damping=0.1 material.restitution=0.5"
    "rolling.coefficient=0.5 integration.local_damping=0.1 material.restitution=0.2"
    "rolling.coefficient=1 integration.local_damping=0.1 material.restitution=0.2"
)
. cases/studies/run_variants.sh
run_variants "$out" cases/results/ji2013_rolling \
    "After the peak: rolling resistance and local damping, paper specimen, the case's seed, 0.03 m/s" \
    "bash cases/studies/ji2013_rolling.sh"
