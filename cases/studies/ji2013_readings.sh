#!/usr/bin/env bash
# The readings of the paper's open points, one after the other, on the paper
# specimen, one seed, at 0.3 m/s (the rate whose error against 0.03 m/s the
# accuracy study measured: modulus 0.07 %, peak 0.4 %): stiffness readings,
# platen friction, bonded contacts at rest, ks/kn, local damping. Every
# variant sets every one of these keys, so the table does not depend on what
# the case file has chosen. A first look on one seed, not the calibration
# (docs/calibration.md) nor its ensemble.
# Usage: bash cases/studies/ji2013_readings.sh [OUT]   (about 10 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-out/ji2013_readings}
common=(--threads 2 --overwrite --set platens.top_velocity=0.3 --set output.figures=false
        --set sensors.count=0 --set ae.kinetic_magnitude=false --set case.seed=1)
# the literal reading: pair stiffness, contacts from rA + rB, free platens, ks/kn 0.4, no local damping
literal="material.contact_stiffness=pair material.bond_stiffness=pair bonds.contact_rest=radii platens.friction=0
         material.ks_over_kn=0.4 integration.local_damping=0"
names=(
    "pair, pair"
    "series contact, pair bond"
    "pair contact, series bond"
    "series, series"
    "series, series, platen friction 0.5"
    "+ contacts at rest"
    "+ ks/kn 0.2"
    "+ local damping 0.2"
    "+ local damping 0.7"
)
changes=(
    ""
    "material.contact_stiffness=series"
    "material.bond_stiffness=series"
    "material.contact_stiffness=series material.bond_stiffness=series"
    "material.contact_stiffness=series material.bond_stiffness=series platens.friction=0.5"
    "material.contact_stiffness=series material.bond_stiffness=series platens.friction=0.5 bonds.contact_rest=bonded_distance"
    "material.contact_stiffness=series material.bond_stiffness=series platens.friction=0.5 bonds.contact_rest=bonded_distance material.ks_over_kn=0.2"
    "material.contact_stiffness=series material.bond_stiffness=series platens.friction=0.5 bonds.contact_rest=bonded_distance material.ks_over_kn=0.2 integration.local_damping=0.2"
    "material.contact_stiffness=series material.bond_stiffness=series platens.friction=0.5 bonds.contact_rest=bonded_distance material.ks_over_kn=0.2 integration.local_damping=0.7"
)
mkdir -p "$out/runs"
args=()
for k in "${!names[@]}"; do
    name=${names[$k]}
    dir="$out/runs/$(echo "$name" | tr -c 'a-z0-9.\n' '_')"
    sets=()
    for s in $literal ${changes[$k]}; do sets+=(--set "$s"); done
    build/aedem run cases/ji2013_uniaxial.toml --out "$dir" "${common[@]}" "${sets[@]}" > "$dir.log" 2>&1 ||
        { cat "$dir.log"; exit 1; }
    args+=("$name=$dir/results.h5")
done
/usr/bin/python3 tools/compare_runs.py --out cases/results/ji2013_readings \
    --title "The paper's open points one after the other, paper specimen, seed 1, 0.3 m/s" \
    --command "bash cases/studies/ji2013_readings.sh" "${args[@]}"
