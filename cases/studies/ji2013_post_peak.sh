#!/usr/bin/env bash
# After the peak, the levers that act only on pairs no intact bond holds
# (they leave the elastic waves through intact bonds alone): residual friction
# of broken faces, a rolling dashpot, stronger contact dashpots, a larger
# rolling coefficient. The paper specimen at the paper's rate and time step,
# local damping 0.1 throughout, on seed 2015, the paper ensemble's seed with
# the fewest particles left inside the box. Every variant sets all four keys,
# so the table does not depend on what the case file has chosen. Two runs at
# a time, one thread each.
# Usage: bash cases/studies/ji2013_post_peak.sh [OUT]   (about 20 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-out/ji2013_post_peak}
common=(--threads 1 --overwrite --set case.seed=2015 --set integration.local_damping=0.1 --set output.figures=false)
names=(
    "mu_r 0.5, e 0.2 (the case)"
    "the case + residual friction 0.8"
    "e 0.14, rolling dashpot 0.3"
    "e 0.14, rolling dashpot 0.3, mu_r 1, residual friction 0.8"
    "e 0.14, rolling dashpot 0.3, mu_r 1, residual friction 1"
    "e 0.14, rolling dashpot 0.3, mu_r 1.5, residual friction 0.8"
)
changes=(
    "rolling.coefficient=0.5 rolling.damping_ratio=0 material.restitution=0.2 material.residual_friction=-1"
    "rolling.coefficient=0.5 rolling.damping_ratio=0 material.restitution=0.2 material.residual_friction=0.8"
    "rolling.coefficient=0.5 rolling.damping_ratio=0.3 material.restitution=0.14 material.residual_friction=-1"
    "rolling.coefficient=1 rolling.damping_ratio=0.3 material.restitution=0.14 material.residual_friction=0.8"
    "rolling.coefficient=1 rolling.damping_ratio=0.3 material.restitution=0.14 material.residual_friction=1"
    "rolling.coefficient=1.5 rolling.damping_ratio=0.3 material.restitution=0.14 material.residual_friction=0.8"
)
. cases/studies/run_variants.sh
run_variants "$out" cases/results/ji2013_post_peak \
    "After the peak: the levers of broken and unbonded pairs, paper specimen, seed 2015, 0.03 m/s" \
    "bash cases/studies/ji2013_post_peak.sh"
