#!/usr/bin/env bash
# The paper case's AE science over seeds: moment tensors (dynamic and static),
# source types, detection by the virtual transducers, source location. The
# case as it is over eight seeds (two single-thread runs at a time, about 40
# minutes on a 2-core machine), the figures of the first seed, and one seed without
# local damping up to strain 0.012 (before the peak: the events are alone in
# time), which shows what the damping does to the waves the sensors locate
# from. Keeps the summaries and figures (not the runs) in
# cases/results/ji2013_ae_science/; the README's and docs/ae.md's tables are
# made from them by tools/docs_tables.py.
# Usage: cases/studies/ae_science.sh [aedem binary] [seeds]
set -euo pipefail
cd "$(dirname "$0")/../.."
aedem=${1:-build/aedem}
seeds=${2:-8}
scratch=${AEDEM_SCRATCH:-out/ji2013_ensemble}
keep=cases/results/ji2013_ae_science
mkdir -p "$keep"
"$aedem" ensemble cases/ji2013_uniaxial.toml --seeds "$seeds" --first-seed 2013 --threads 1 --jobs 2 \
    --set output.figures=false --out "$scratch"
cp "$scratch"/ensemble.{json,md,csv} "$scratch"/ensemble_runs.csv "$keep/"
"$aedem" plot "$scratch/runs/seed_2013"
cp "$scratch"/runs/seed_2013/figures/{moment_tensors,location,fig9_sensors}.png "$keep/"
"$aedem" run cases/ji2013_uniaxial.toml --out out/ae_location_undamped --overwrite --threads 1 \
    --set integration.local_damping=0 --set loading.final_strain=0.012 --set output.figures=false
# the run's summary with what made it (case, overrides, seed, version)
/usr/bin/python3 - out/ae_location_undamped/results.h5 "$keep/undamped_prepeak.json" <<'PY'
import json, subprocess, sys
import h5py
summary = json.loads(subprocess.run(["/usr/bin/python3", "tools/summarize.py", sys.argv[1], "--json"], check=True,
                                    capture_output=True, text=True).stdout)
with h5py.File(sys.argv[1], "r") as f:
    p = f["parameters"]
    summary["made_with"] = {"argv": p["argv"][()].decode(), "version": p["version"][()].decode(),
                            "seed": int(p["seed"][0]), "case_file": p["case_file"][()].decode()}
with open(sys.argv[2], "w") as out:
    json.dump(summary, out, indent=1, sort_keys=True)
PY
