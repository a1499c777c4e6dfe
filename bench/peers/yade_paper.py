#!/usr/bin/python3
"""aedem against Yade's JCFpm on the paper specimen, one after the other in one run.

Yade (Debian's `yade`, installed on demand: `apt-get install yade`) steps the paper specimen's own spheres and bonds
at rest with JCFpm (Scholtes & Donze: cohesive bonds carrying normal and shear force, no moments; a tensile and a
Mohr-Coulomb breakage test per bond; frictional contacts), the paper's time step, one thread. The spheres and the
bond list come from one short aedem run's results.h5, as for bench/peers/lammps_paper.py, whose aedem measurements
(kernel alone on the loaded specimen, and the paper run's first 5000 steps from rest) this script reuses. Above 1 in
the ratios, aedem is faster.

The same, in the same run, on about 10^5 spheres of the same grains (bench/peers/lammps_paper.py's large specimen):
Yade and aedem's whole run loop at rest, fewer steps.

Usage: bench/peers/yade_paper.py [build dir]. Writes bench/results/peers_yade.json.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile


HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from lammps_paper import DENSITY, DT, ROOT, run_aedem, run_aedem_start, specimen  # noqa: E402

STEPS = 2000
LARGE_STEPS = 200
LARGE = 100000
YOUNG = 9.67e9  # Pa, the order of the specimen's modulus; the cost does not depend on it


def write_spec(path, x, r, ids, bonds, rest):
    index = {int(i): k for k, i in enumerate(ids)}
    pairs = [(index[int(a)], index[int(b)]) for a, b in bonds]
    ratio = max(rest[k] / (r[a] + r[b]) for k, (a, b) in enumerate(pairs))
    with open(path, "w") as f:
        json.dump({"x": x.tolist(), "r": r.tolist(), "bonds": pairs, "dt": DT, "density": DENSITY,
                   "young": YOUNG, "poisson": 0.25, "friction": 0.5,
                   # every bonded pair found in the first step's detection, and a little more
                   "detection_factor": 1.01 * max(ratio, 1.0)}, f)


def run_yade(tmp, steps=STEPS, name="spec"):
    env = dict(os.environ, AEDEM_YADE_SPEC=os.path.join(tmp, f"{name}.json"),
               AEDEM_YADE_OUT=os.path.join(tmp, "yade.json"), AEDEM_YADE_STEPS=str(steps), OMP_NUM_THREADS="1")
    subprocess.run(["yade", "-n", "-x", "-j1", os.path.join(HERE, "yade_jcfpm.py")], cwd=tmp, env=env, check=True,
                   capture_output=True, text=True)
    with open(os.path.join(tmp, "yade.json")) as f:
        return json.load(f)


def main():
    build = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build"))
    if shutil.which("yade") is None:
        print("yade not found: apt-get install yade", file=sys.stderr)
        return 2
    tmp = tempfile.mkdtemp()
    try:
        x, r, ids, bonds, rest = specimen(build, tmp)
        write_spec(os.path.join(tmp, "spec.json"), x, r, ids, bonds, rest)
        yade = run_yade(tmp)
        aedem = run_aedem(build)
        aedem_start = run_aedem_start(build, tmp)
        xl, rl, idsl, bondsl, restl = specimen(build, tmp, LARGE)
        write_spec(os.path.join(tmp, "large.json"), xl, rl, idsl, bondsl, restl)
        yade_large = run_yade(tmp, LARGE_STEPS, "large")
        aedem_large = run_aedem_start(build, tmp, LARGE, LARGE_STEPS)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    for held, made in ((yade["cohesive_bonds"], len(bonds)), (yade_large["cohesive_bonds"], len(bondsl))):
        if held != made:
            print(f"Yade holds {held} cohesive bonds, the specimen {made}", file=sys.stderr)
            return 1
    result = {"spheres": int(len(x)), "bonds": int(len(bonds)),
              "yade_jcfpm_1_thread_at_rest": yade,
              "aedem_full_model_1_thread_loaded_kernel_only": aedem,
              "aedem_full_model_1_thread_at_rest_whole_run_loop": aedem_start,
              "yade_over_aedem_at_rest": yade["us_per_step"] / aedem_start["us_per_step"],
              "yade_over_aedem_loaded_double": yade["us_per_step"] / aedem["double_us_per_step"],
              "yade_over_aedem_loaded_mixed": yade["us_per_step"] / aedem["mixed_us_per_step"],
              "ns_per_bond_step": {"yade": 1e3 * yade["us_per_step"] / len(bonds),
                                   "aedem_at_rest": 1e3 * aedem_start["us_per_step"] / len(bonds)},
              "large": {"spheres": int(len(xl)), "bonds": int(len(bondsl)), "yade_jcfpm_1_thread_at_rest": yade_large,
                        "aedem_full_model_1_thread_at_rest_whole_run_loop": aedem_large,
                        "yade_over_aedem_at_rest": yade_large["us_per_step"] / aedem_large["us_per_step"],
                        "ns_per_bond_step": {"yade": 1e3 * yade_large["us_per_step"] / len(bondsl),
                                             "aedem_at_rest": 1e3 * aedem_large["us_per_step"] / len(bondsl)}},
              "date": subprocess.run(["date", "-u", "+%Y-%m-%dT%H:%M:%SZ"], capture_output=True, text=True).stdout.strip(),
              "version": subprocess.run([os.path.join(build, "aedem"), "--version"], capture_output=True,
                                        text=True).stdout.strip()}
    with open(os.path.join(ROOT, "bench/results/peers_yade.json"), "w") as f:
        json.dump(result, f, indent=1)
    print(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
