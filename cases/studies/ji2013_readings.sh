#!/usr/bin/env bash
# The stiffness readings and platen friction on the paper specimen, one seed,
# at 0.3 m/s (the rate whose error against 0.03 m/s the accuracy study
# measured: modulus 0.07 %, peak 0.4 %): which combination comes near the
# paper's modulus, peak strain and AE onset. A first look, not a calibration:
# one seed, a tenth of the paper's run time.
# Usage: bash cases/studies/ji2013_readings.sh [OUT]   (about 5 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-out/ji2013_readings}
common=(--threads 2 --overwrite --set platens.top_velocity=0.3 --set output.figures=false
        --set sensors.count=0 --set ae.kinetic_magnitude=false)
declare -A variants=(
    ["pair, pair"]=""
    ["series contact, pair bond"]="material.contact_stiffness=series"
    ["pair contact, series bond"]="material.bond_stiffness=series"
    ["series, series"]="material.contact_stiffness=series material.bond_stiffness=series"
    ["series, series, platen friction 0.5"]="material.contact_stiffness=series material.bond_stiffness=series platens.friction=0.5"
)
mkdir -p "$out/runs"
args=()
for name in "pair, pair" "series contact, pair bond" "pair contact, series bond" "series, series" \
            "series, series, platen friction 0.5"; do
    dir="$out/runs/$(echo "$name" | tr -c 'a-z0-9.\n' '_')"
    sets=()
    for s in ${variants[$name]}; do sets+=(--set "$s"); done
    build/aedem run cases/ji2013_uniaxial.toml --out "$dir" "${common[@]}" "${sets[@]}" > "$dir.log" 2>&1 ||
        { cat "$dir.log"; exit 1; }
    args+=("$name=$dir/results.h5")
done
/usr/bin/python3 tools/compare_runs.py --out cases/results/ji2013_readings \
    --title "Stiffness readings and platen friction, paper specimen, seed 1, 0.3 m/s" \
    --command "bash cases/studies/ji2013_readings.sh" "${args[@]}"
