#!/usr/bin/env bash
# What each AE recorder costs: the paper specimen (cases/ji2013_uniaxial.toml)
# to strain 0.0005 (22 222 steps) with weak bonds (mean tensile strength 3 MPa,
# so about 400 bonds break and the recorders that follow breaks have work),
# one thread, snapshots, figures and the after-run analysis off, run with no
# recorder, with each recorder alone and with all of them (the paper case's
# settings), the configurations interleaved and repeated. The run loop's own
# "wall time" line gives us per step. Writes bench/results/recorder_costs.json.
# Usage: bench/recorder_costs.sh [build dir] [repetitions]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
reps=${2:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
common=(--threads 1 --fixed-threads --set loading.final_strain=0.0005 --set bonds.tensile_strength_mean=3e6
        --set output.figures=false --set output.ae_analysis=false --set "output.snapshot_strains=[]"
        --set output.xdmf=false)
# each configuration: energy budget, sensors, kinetic magnitude, dynamic moment tensors
set_of() {
    echo "--set output.energy_budget=$1 --set sensors.count=$2 --set ae.kinetic_magnitude=$3 --set ae.dynamic_moments=$4"
}
declare -A config=(
    [none]="$(set_of false 0 false false)"
    [energy_budget]="$(set_of true 0 false false)"
    [sensors_20]="$(set_of false 20 false false)"
    [kinetic_magnitude]="$(set_of false 0 true false)"
    [dynamic_moments]="$(set_of false 0 false true)"
    [all]="$(set_of true 20 true true)"
)
order=(none energy_budget sensors_20 kinetic_magnitude dynamic_moments all)
rows=()
for rep in $(seq 1 "$reps"); do
    for name in "${order[@]}"; do
        log="$out/$name-$rep.log"
        # shellcheck disable=SC2086 # the configuration is a word list on purpose
        "$build/aedem" run cases/ji2013_uniaxial.toml --out "$out/$name-$rep" "${common[@]}" ${config[$name]} > "$log"
        read -r seconds us steps <<< "$(grep '^wall time' "$log" |
            sed -E 's/^wall time +([0-9.]+) s \(([0-9.]+) us per step over ([0-9]+) steps.*/\1 \2 \3/')"
        breaks=$(grep '^wall time' "$log" | sed -E 's/.*, ([0-9]+) breaks.*/\1/')
        rows+=("{\"config\": \"$name\", \"repetition\": $rep, \"wall_seconds\": $seconds, \"us_per_step\": $us, \"steps\": $steps, \"breaks\": $breaks}")
        echo "$name $rep: $us us per step, $breaks breaks" >&2
    done
done
{
    echo "{\"date\": \"$(date -u +%FT%TZ)\", \"version\": \"$("$build/aedem" --version 2>/dev/null | head -1)\","
    echo " \"cpu\": \"$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //')\", \"runs\": ["
    (IFS=,; echo "${rows[*]}")
    echo "]}"
} > bench/results/recorder_costs.json
echo "wrote bench/results/recorder_costs.json" >&2
