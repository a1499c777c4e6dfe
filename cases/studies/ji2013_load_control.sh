#!/usr/bin/env bash
# Load control against the constant platen rate: the paper case on two seeds
# (2013 and 2015, as the Class II study), once at the paper's platen rate and
# once with the platens servo-controlled on the axial stress, which is to grow
# at 2 GPa/s (about 0.7 of the elastic stress rate at the paper's platen
# speed, which stays the servo's full speed). Two runs at a time, one thread
# each.
# Usage: bash cases/studies/ji2013_load_control.sh [OUT]   (about 20 minutes on 2 cores; AEDEM=binary)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-out/ji2013_load_control}
aedem=${AEDEM:-build/aedem}
common=(--threads 1 --overwrite --set output.figures=false)
load=(--set loading.protocol=stress_rate --set loading.stress_rate=2e9)
mkdir -p "$out"
table=()
for seed in 2013 2015; do
    "$aedem" run cases/ji2013_uniaxial.toml --out "$out/constant_$seed" "${common[@]}" --set case.seed=$seed \
        > "$out/constant_$seed.log" 2>&1 &
    a=$!
    "$aedem" run cases/ji2013_uniaxial.toml --out "$out/load_$seed" "${common[@]}" --set case.seed=$seed \
        "${load[@]}" > "$out/load_$seed.log" 2>&1 &
    b=$!
    wait $a || { echo "a run failed: see $out/constant_$seed.log"; exit 1; }
    wait $b || { echo "a run failed: see $out/load_$seed.log"; exit 1; }
    table+=("seed $seed=$out/constant_$seed/results.h5" "seed $seed (load control)=$out/load_$seed/results.h5")
done
/usr/bin/python3 tools/compare_runs.py --out cases/results/ji2013_load_control \
    --title "Load control (2 GPa/s) against the constant platen rate, paper specimen, seeds 2013 and 2015" \
    --command "bash cases/studies/ji2013_load_control.sh" "${table[@]}"
/usr/bin/python3 tools/compare_curves.py --out cases/results/ji2013_load_control \
    --title "paper specimen: constant platen rate and load control at 2 GPa/s" "${table[@]}"
