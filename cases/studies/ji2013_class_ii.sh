#!/usr/bin/env bash
# Class II control against the constant platen rate: the paper case on two
# seeds (the case's own, 2013, and 2015, the paper ensemble's seed with the
# fewest particles left inside the box), once at the paper's rate and once
# with the platens servo-controlled on the lateral expansion (target rate a
# quarter of the nominal axial strain rate), to a lateral expansion of 0.01.
# Two runs at a time, one thread each.
# Usage: bash cases/studies/ji2013_class_ii.sh [OUT]   (about 25 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-out/ji2013_class_ii}
common=(--threads 1 --overwrite --set output.figures=false)
servo=(--set loading.protocol=lateral_servo --set loading.final_lateral_strain=0.01)
mkdir -p "$out"
table=()
curves=()
for seed in 2013 2015; do
    build/aedem run cases/ji2013_uniaxial.toml --out "$out/constant_$seed" "${common[@]}" --set case.seed=$seed \
        > "$out/constant_$seed.log" 2>&1 &
    a=$!
    build/aedem run cases/ji2013_uniaxial.toml --out "$out/servo_$seed" "${common[@]}" --set case.seed=$seed \
        "${servo[@]}" > "$out/servo_$seed.log" 2>&1 &
    b=$!
    wait $a || { echo "a run failed: see $out/constant_$seed.log"; exit 1; }
    wait $b || { echo "a run failed: see $out/servo_$seed.log"; exit 1; }
    table+=("seed $seed=$out/constant_$seed/results.h5" "seed $seed (Class II)=$out/servo_$seed/results.h5")
done
/usr/bin/python3 tools/compare_runs.py --out cases/results/ji2013_class_ii \
    --title "Class II control against the constant rate, paper specimen, seeds 2013 and 2015" \
    --command "bash cases/studies/ji2013_class_ii.sh" "${table[@]}"
/usr/bin/python3 tools/compare_curves.py --out cases/results/ji2013_class_ii \
    --title "paper specimen: constant platen rate (solid) and Class II control (dashed)" "${table[@]}"
