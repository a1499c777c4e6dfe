# Sourced by the variant studies: runs the paper case once per variant, two at
# a time, one thread each, then tables them with tools/compare_runs.py.
# Reads the caller's arrays `names` (a row each), `changes` (its key=value
# settings, space-separated) and `common` (aedem run options for every run).
# Usage: run_variants OUT RESULTS_DIR TITLE COMMAND
run_variants() {
    local out=$1 results=$2 title=$3 command=$4
    mkdir -p "$out/runs"
    local args=() pids=() k name dir s p
    for k in "${!names[@]}"; do
        name=${names[$k]}
        dir="$out/runs/$(echo "$name" | tr -c 'a-z0-9.\n' '_')"
        local sets=()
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
    /usr/bin/python3 tools/compare_runs.py --out "$results" --title "$title" --command "$command" "${args[@]}"
}
