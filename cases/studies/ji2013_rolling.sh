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
mkdir -p "$out/runs"
args=()
pids=()
for k in "${!names[@]}"; do
    name=${names[$k]}
    dir="$out/runs/$(echo "$name" | tr -c 'a-z0-9.\n' '_')"
    sets=()
    for s in ${changes[$k]}; do sets+=(--set "$s"); done
    build/aedem run cases/ji2013_uniaxial.toml --out "$dir" "${common[@]}" "${sets[@]}" > "$dir.log" 2>&1 &
    pids+=($!)
    args+=("$name=$dir/results.h5")
    if [ ${#pids[@]} -eq 2 ]; then
        for p in "${pids[@]}"; do wait "$p" || { echo "a run failed: see $out/runs/*.log"; exit 1; }; done
        pids=()
    fi
done
for p in "${pids[@]}"; do wait "$p" || { echo "a run failed: see $out/runs/*.log"; exit 1; }; done
/usr/bin/python3 tools/compare_runs.py --out cases/results/ji2013_rolling \
    --title "After the peak: rolling resistance and local damping, paper specimen, the case's seed, 0.03 m/s" \
    --command "bash cases/studies/ji2013_rolling.sh" "${args[@]}"
