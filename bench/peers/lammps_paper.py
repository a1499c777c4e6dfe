#!/usr/bin/python3
"""aedem against LAMMPS on the paper specimen, one after the other in one run.

LAMMPS (Debian's `lammps`, installed on demand: `apt-get install lammps`) runs the simpler model on the same spheres and
bonds: harmonic bonds (central springs, no moments, no breakage test) and gran/hooke contacts with friction, the
paper's time step, on 1 and on 2 MPI ranks (one thread each). aedem runs its full model on the same specimen on 1 and
2 threads (bench_kernels' paper_step_fast, and paper_step_fast_mixed on 1 thread). Both take the specimen from one short aedem run's results.h5
(initial positions, radii, bonds), so the packing and the bond list are the same. LAMMPS steps the specimen at rest;
aedem is timed twice: its kernel on the loaded specimen (bench_kernels, the kernel alone) and the first 5000 steps of
the paper run from the specimen at rest (the whole run loop with the AE recorders on). Then aedem's laws alone: their
arithmetic on data in L1 (bench_scaling's bond_law_l1, contact_law_l1) times the loaded specimen's bonds and touching
contacts, the time its full model could not beat on this CPU with no overhead at all. Above 1 in the ratios, aedem is
faster.

The host's speed drifts (its second core most), so the timings are taken in alternated rounds (`--rounds N`, 5 by
default): each round runs LAMMPS and aedem on 1 core, then both on 2, and the table reports each one's median over the
rounds (the rounds are kept in the JSON).

The same is then done, in the same run, on a specimen of the same grains with about 10^5 spheres (the paper's box
scaled up; `--large N` sets the count, 0 leaves it out): LAMMPS and aedem's whole run loop at rest, fewer steps.

Usage: bench/peers/lammps_paper.py [build dir] [--large N] [--rounds N]. Writes bench/results/peers_lammps.json.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
STEPS = 5000
DT = 7.5e-8
DENSITY = 2500.0
KN = 3.3e8  # N/m, the order of the paper's contact stiffness; the cost does not depend on it
BOND_K = 0.5 * KN  # LAMMPS' harmonic energy K (r - r0)^2: a spring of 2 K = KN


PAPER_COUNT, PAPER_BOX = 3262, 0.1
LARGE_STEPS = 500


def size_sets(count):
    """The paper's grains, `count` of them: the box scaled to keep the packing's density (none: the paper's)."""
    if not count:
        return []
    edge = PAPER_BOX * (count / PAPER_COUNT) ** (1.0 / 3.0)
    return ["--set", f"specimen.count={count}", "--set", f"specimen.box=[{edge:.6g}, {edge:.6g}, {edge:.6g}]"]


def height_ratio(count):
    """The paper's height over the specimen's: the strain a step's platen travel makes, relative to the paper's."""
    return (PAPER_COUNT / count) ** (1.0 / 3.0) if count else 1.0


def specimen(build, tmp, count=0):
    out = os.path.join(tmp, f"spec{count}")
    subprocess.run([os.path.join(build, "aedem"), "run", "cases/ji2013_uniaxial.toml", "--out", out,
                    "--set", "loading.final_strain=0.00001", "--set", "output.figures=false",
                    "--set", "output.ae_analysis=false", "--threads", "1", *size_sets(count)],
                   cwd=ROOT, check=True, capture_output=True)
    with h5py.File(os.path.join(out, "results.h5"), "r") as f:
        x = f["particles/specimen/initial_position"][()]
        r = f["particles/specimen/radius"][()]
        ids = f["particles/specimen/id"][()]
        bonds = f["connectivity/bonds"][()]
        rest = f["bonds/rest_distance"][()]
    return x, r, ids, bonds, rest


def write_data(path, x, r, ids, bonds, rest):
    lo, hi = x.min(axis=0) - 0.02, x.max(axis=0) + 0.02
    index = {int(i): k + 1 for k, i in enumerate(ids)}
    with open(path, "w") as f:
        f.write("aedem paper specimen\n\n")
        # one bond type per bond: each its own rest length, so the specimen starts at rest as in aedem
        f.write(f"{len(x)} atoms\n1 atom types\n{len(bonds)} bonds\n{len(bonds)} bond types\n\n")
        for d, (a, b) in enumerate(zip(lo, hi)):
            f.write(f"{a:.9g} {b:.9g} {'xyz'[d]}lo {'xyz'[d]}hi\n")
        f.write("\nAtoms # hybrid sphere bond\n\n")
        for k in range(len(x)):
            f.write(f"{k + 1} 1 {x[k, 0]:.12g} {x[k, 1]:.12g} {x[k, 2]:.12g} {2 * r[k]:.12g} {DENSITY} 1\n")
        f.write("\nBond Coeffs # harmonic\n\n")
        for k in range(len(bonds)):
            f.write(f"{k + 1} {BOND_K:.6g} {rest[k]:.12g}\n")
        f.write("\nBonds\n\n")
        for k, (a, b) in enumerate(bonds):
            f.write(f"{k + 1} {k + 1} {index[int(a)]} {index[int(b)]}\n")


def run_lammps(tmp, rest, steps=STEPS, data="paper.data", ranks=1):
    kn = KN
    script = f"""units si
atom_style hybrid sphere bond
boundary f f f
newton off
comm_modify vel yes
bond_style harmonic
read_data {tmp}/{data}
pair_style gran/hooke {kn:.6g} NULL 0.0 NULL 0.5 0
pair_coeff * *
special_bonds lj 1 1 1
comm_modify cutoff 0.02
neighbor {0.1 * 7e-3:.6g} bin
neigh_modify delay 0 every 1 check yes
fix 1 all nve/sphere
timestep {DT}
thermo {steps}
run {steps}
"""
    with open(os.path.join(tmp, "in.paper"), "w") as f:
        f.write(script)
    env = dict(os.environ, OMP_NUM_THREADS="1", OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    launch = ["mpirun", "-np", str(ranks), "--bind-to", "none"] if ranks > 1 else []
    p = subprocess.run([*launch, "lmp", "-in", os.path.join(tmp, "in.paper"), "-log", "none"], cwd=tmp, env=env,
                       capture_output=True, text=True, check=True)
    m = re.search(r"Loop time of ([0-9.e+-]+) on (\d+) procs for (\d+) steps", p.stdout)
    pairs = re.search(r"Total # of neighbors = (\d+)", p.stdout)
    return {"us_per_step": 1e6 * float(m.group(1)) / int(m.group(3)), "steps": int(m.group(3)),
            "neighbour_pairs": int(pairs.group(1)) if pairs else None,
            "version": p.stdout.splitlines()[0].strip()}


def run_aedem_start(build, tmp, count=0, steps=STEPS, threads=1):
    """The first `steps` steps of the paper run, from the same specimen at rest (the state LAMMPS runs)."""
    out = os.path.join(tmp, f"start{count}")
    p = subprocess.run([os.path.join(build, "aedem"), "run", "cases/ji2013_uniaxial.toml", "--out", out,
                        "--set", f"loading.final_strain={0.025 * steps / 1111104 * height_ratio(count):.9g}",
                        "--set", "output.figures=false",
                        "--set", "output.ae_analysis=false", "--threads", str(threads), "--fixed-threads", "--overwrite",
                        *size_sets(count)],
                       cwd=ROOT, check=True, capture_output=True, text=True)
    m = re.search(r"^wall time +[0-9.]+ s \(([0-9.]+) us per step over (\d+) steps", p.stdout, re.M)
    return {"us_per_step": float(m.group(1)), "steps": int(m.group(2))}


def medians(build, bench, pattern, repetitions=3):
    out = subprocess.run([os.path.join(build, "bench", bench), f"--benchmark_filter={pattern}",
                          f"--benchmark_repetitions={repetitions}", "--benchmark_report_aggregates_only=true",
                          "--benchmark_format=json"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    # one repetition reports no aggregates: its one reading is the median
    wanted = "median" if repetitions > 1 else None
    return {b["run_name"]: b for b in json.loads(out)["benchmarks"] if b.get("aggregate_name") == wanted}


def run_aedem(build):
    med = medians(build, "bench_kernels", "paper_step_fast(_mixed)?/1/")
    d, m = med["paper_step_fast/1/min_time:2.000/real_time"], med["paper_step_fast_mixed/1/min_time:2.000/real_time"]
    return {"double_us_per_step": d["real_time"], "mixed_us_per_step": m["real_time"],
            "bonds": d["bonds"], "touching_contacts": d["contacts"]}


def run_aedem_kernel(build, threads):
    """bench_kernels' paper_step_fast on `threads` threads, once (a round's reading)."""
    med = medians(build, "bench_kernels", f"paper_step_fast/{threads}/", repetitions=1)
    return med[f"paper_step_fast/{threads}/min_time:2.000/real_time"]["real_time"]


def rounds_on_cores(build, tmp, rest, rounds):
    """LAMMPS and aedem alternated, 1 core then 2 in each round; every reading kept."""
    out = []
    for k in range(rounds):
        row = {}
        for cores in (1, 2):
            row[f"lammps_{cores}"] = run_lammps(tmp, rest, ranks=cores)["us_per_step"]
            row[f"aedem_start_{cores}"] = run_aedem_start(build, tmp, threads=cores)["us_per_step"]
            row[f"aedem_kernel_{cores}"] = run_aedem_kernel(build, cores)
        print(f"round {k + 1}: " + ", ".join(f"{n} {v:.0f}" for n, v in row.items()), file=sys.stderr)
        out.append(row)
    return out


def median(values):
    return float(np.median(np.asarray(values, dtype=float)))


def run_floor(build, kernel):
    """aedem's laws alone: their arithmetic on data in L1 (bench_scaling's bond_law_l1 and contact_law_l1) times the
    loaded specimen's bonds and touching contacts. No gathers, scatters, integration or neighbour search: what the
    full model's step could not beat on this CPU even with no overhead at all."""
    med = medians(build, "bench_scaling", "law_l1")
    out = {}
    for real, name in (("double", "double"), ("float", "mixed")):
        bond_ns = med[f"bond_law_l1<{real}>/min_time:1.000"]["ns_per_bond"] * 1e9
        contact_ns = med[f"contact_law_l1<{real}>/min_time:1.000"]["ns_per_contact"] * 1e9
        out[f"{name}_ns_per_bond"] = bond_ns
        out[f"{name}_ns_per_contact"] = contact_ns
        out[f"{name}_us_per_step"] = 1e-3 * (bond_ns * kernel["bonds"] + contact_ns * kernel["touching_contacts"])
    return out


def cpu():
    with open("/proc/cpuinfo") as f:
        text = f.read()
    name = re.search(r"^model name\s*:\s*(.*)$", text, re.M)
    return {"model": name.group(1).strip() if name else "unknown", "avx512": " avx512f" in text}


def main():
    args = sys.argv[1:]
    large, rounds = 100000, 5
    if "--rounds" in args:
        k = args.index("--rounds")
        rounds = int(args[k + 1])
        del args[k:k + 2]
    if "--large" in args:
        k = args.index("--large")
        large = int(args[k + 1])
        del args[k:k + 2]
    build = os.path.abspath(args[0] if args else os.path.join(ROOT, "build"))
    if shutil.which("lmp") is None:
        print("lmp not found: apt-get install lammps", file=sys.stderr)
        return 2
    tmp = tempfile.mkdtemp()
    try:
        x, r, ids, bonds, rest = specimen(build, tmp)
        write_data(os.path.join(tmp, "paper.data"), x, r, ids, bonds, rest)
        lammps = run_lammps(tmp, rest)
        aedem = run_aedem(build)
        floor = run_floor(build, aedem)
        aedem_start = run_aedem_start(build, tmp)
        on_cores = rounds_on_cores(build, tmp, rest, rounds)
        big = None
        if large:
            xl, rl, idsl, bondsl, restl = specimen(build, tmp, large)
            write_data(os.path.join(tmp, "large.data"), xl, rl, idsl, bondsl, restl)
            lammps_large = run_lammps(tmp, restl, LARGE_STEPS, "large.data")
            aedem_large = run_aedem_start(build, tmp, large, LARGE_STEPS)
            big = {"spheres": int(len(xl)), "bonds": int(len(bondsl)),
                   "lammps_harmonic_gran_hooke_1_rank_at_rest": lammps_large,
                   "aedem_full_model_1_thread_at_rest_whole_run_loop": aedem_large,
                   "lammps_over_aedem_at_rest": lammps_large["us_per_step"] / aedem_large["us_per_step"]}
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    result = {"spheres": int(len(x)), "bonds": int(len(bonds)),
              "lammps_harmonic_gran_hooke_1_rank_at_rest": lammps,
              "aedem_full_model_1_thread_loaded_kernel_only": aedem,
              "aedem_full_model_1_thread_at_rest_whole_run_loop": aedem_start,
              "lammps_over_aedem_at_rest": lammps["us_per_step"] / aedem_start["us_per_step"],
              "lammps_over_aedem_loaded_double": lammps["us_per_step"] / aedem["double_us_per_step"],
              "lammps_over_aedem_loaded_mixed": lammps["us_per_step"] / aedem["mixed_us_per_step"],
              "aedem_laws_alone_1_thread_loaded": floor,
              "lammps_over_aedem_laws_alone_double": lammps["us_per_step"] / floor["double_us_per_step"],
              "lammps_over_aedem_laws_alone_mixed": lammps["us_per_step"] / floor["mixed_us_per_step"],
              "cpu": cpu()}
    cores = {"rounds": on_cores}
    for c in (1, 2):
        for name in ("lammps", "aedem_start", "aedem_kernel"):
            cores[f"{name}_{c}_median"] = median([r[f"{name}_{c}"] for r in on_cores])
        cores[f"lammps_over_aedem_at_rest_{c}"] = cores[f"lammps_{c}_median"] / cores[f"aedem_start_{c}_median"]
    result["on_1_and_2_cores"] = cores
    if big:
        result["large"] = big
    result["date"] = subprocess.run(["date", "-u", "+%Y-%m-%dT%H:%M:%SZ"], capture_output=True, text=True).stdout.strip()
    result["version"] = subprocess.run([os.path.join(build, "aedem"), "--version"], capture_output=True,
                                       text=True).stdout.strip()
    with open(os.path.join(ROOT, "bench/results/peers_lammps.json"), "w") as f:
        json.dump(result, f, indent=1)
    print(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
