#!/usr/bin/python3
"""Error against run time: runs the variants of one case that a study file lists and compares each with the most
accurate run of its axis. `aedem study STUDY.toml` calls this.

Usage: study.py AEDEM_BINARY STUDY.toml [--out DIR] [--reuse] [--only AXIS ...]
(--reuse: keep the runs of an interrupted study whose command is unchanged)

Study file (TOML):
    case = "cases/ji2013_uniaxial.toml"   # relative to the study file's folder's parent or absolute
    threads = 2
    set = ["output.figures=false"]        # applied to every variant
    recommend_from = ["time step"]        # axes that share the first axis' specimen (default: all)
    seeds = [2, 3]                        # optional: the global reference run again with these case.seed values
    [[variant]]
    name = "dt x1"
    axis = "time step"                    # variants are compared within their axis
    reference = true                      # the axis' most accurate run
    set = ["integration.dt=7.5e-8"]
    threads = 1                           # optional, overrides the study's

Writes DIR/study.csv, DIR/study.md and DIR/study.png (error against wall time, the Pareto front marked) and keeps
each run's results.h5 under DIR/runs/<name>/. Errors (relative, against the axis reference):
- l2_to_peak, l2_to_end: relative L2 of the stress-strain curve over [0, reference peak strain] and [0, end];
- modulus, peak_stress, peak_strain, kaiser_strain (AE onset by count), breaks, events, b_mle;
- err_energy_residual: the run's own energy-balance residual at the end over its platen work (absolute, not against
  the reference; nan for runs without output.energy_budget).
Wall time is the run's stepping time as aedem reports it (setup and analysis excluded), measured in the same study.

Seed spread (with `seeds`): the global reference (the first axis' reference) is run again with each listed
case.seed; for every metric the spread is the standard deviation over those runs and the reference (n - 1) over
their mean (for the L2 metrics: the root mean square of the seed runs' L2 against the reference). Each variant's
errors are then stated against it: DIR/study.md marks the errors above the seed spread, study.csv gives
`above_seed_spread`, and DIR/seed_spread.csv the spreads. An error below the spread cannot be told from a change
of seed.
"""
import csv
import json
import math
import os
import re
import subprocess
import sys
import tomllib

import h5py
import numpy as np

METRICS = ["l2_to_peak", "l2_to_end", "modulus", "peak_stress", "peak_strain", "kaiser_strain", "breaks", "events",
           "b_mle"]


def measure(path):
    with h5py.File(path, "r") as f:
        strain = f["observables/strain/value"][()]
        stress = 0.5 * (f["observables/stress_top/value"][()] + f["observables/stress_bottom/value"][()])
        g = "analysis/gutenberg_richter/"
        k = int(np.argmax(stress))
        return {
            "strain": strain, "stress": stress,
            "modulus": float(f["analysis/specimen/elastic_modulus"][0]),
            "peak_stress": float(stress[k]), "peak_strain": float(strain[k]),
            "kaiser_strain": float(f["analysis/kaiser/strain_by_count"][0]),
            "breaks": float(len(f["events/breaks/time"])), "events": float(len(f["events/ae/id"])),
            "b_mle": float(f[g + "b_mle"][0]) if len(f["events/ae/id"]) else float("nan"),
            "particles": int(len(f["particles/specimen/id"])),
            "energy_residual": (abs(float(f["observables/energy_residual/value"][-1])) /
                                float(f["observables/platen_work/value"][-1])
                                if "observables/energy_residual" in f and f["observables/platen_work/value"][-1] > 0
                                else float("nan")),
        }


def rel_l2(m, ref, upto):
    grid = np.linspace(0.0, upto, 400)
    a = np.interp(grid, m["strain"], m["stress"])
    b = np.interp(grid, ref["strain"], ref["stress"])
    den = math.sqrt(np.trapz(b * b, grid))
    return math.sqrt(np.trapz((a - b) ** 2, grid)) / den if den > 0 else float("nan")


def errors(m, ref):
    out = {"l2_to_peak": rel_l2(m, ref, ref["peak_strain"]),
           "l2_to_end": rel_l2(m, ref, min(m["strain"][-1], ref["strain"][-1]))}
    for key in METRICS[2:]:
        r = ref[key]
        out[key] = abs(m[key] - r) / abs(r) if r not in (0.0,) and not math.isnan(r) else float("nan")
    return out


def run_variant(binary, case, out_dir, sets, threads, reuse):
    cmd = [binary, "run", case, "--out", out_dir, "--overwrite", "--threads", str(threads)]
    for s in sets:
        cmd += ["--set", s]
    record = os.path.join(out_dir, "study_run.json")
    if reuse and os.path.exists(record):  # `--reuse`: a run of an interrupted study with the same command
        with open(record) as f:
            r = json.load(f)
        if r["cmd"] == cmd[1:]:
            return r["wall"], r["steps"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: exit {p.returncode}\n{p.stderr[-2000:]}")
    wall = float(re.search(r"wall time\s+([0-9.]+) s", p.stdout).group(1))
    steps = int(re.search(r"over (\d+) steps", p.stdout).group(1))
    with open(record, "w") as f:
        json.dump({"cmd": cmd[1:], "wall": wall, "steps": steps}, f)
    return wall, steps


def pareto(rows):
    """Rows not beaten by another of the same axis in both wall time and l2_to_peak."""
    front = set()
    for r in rows:
        if not any(o is not r and o["axis"] == r["axis"] and o["wall_s"] <= r["wall_s"] and
                   o["err_l2_to_peak"] <= r["err_l2_to_peak"] and
                   (o["wall_s"] < r["wall_s"] or o["err_l2_to_peak"] < r["err_l2_to_peak"]) for o in rows):
            front.add(r["name"])
    return front


def recommend(rows, floor):
    """The fastest run whose errors against the study's global reference stay under the bounds; a bound below the
    round-off floor (what changing only the thread count does) cannot be met and is replaced by that floor."""
    bounds = {"modulus": 0.01, "peak_stress": 0.01, "events": 0.05, "b_mle": 0.05}
    used = {k: max(b, floor.get(k, 0.0)) for k, b in bounds.items()}
    ok = [r for r in rows if r["global"] is not None and
          all(math.isnan(r["global"][k]) or r["global"][k] <= used[k] for k in bounds)]
    return (min(ok, key=lambda r: r["wall_s"]) if ok else None), used


def seed_spread(ref, seed_runs):
    """Relative spread of each metric over the reference and its seed runs (see the module doc)."""
    spread = {}
    for key in METRICS[:2]:
        upto = lambda m: ref["peak_strain"] if key == "l2_to_peak" else min(m["strain"][-1], ref["strain"][-1])  # noqa
        e = [rel_l2(m, ref, upto(m)) for m in seed_runs]
        spread[key] = math.sqrt(sum(x * x for x in e) / len(e))
    for key in METRICS[2:]:
        v = np.array([ref[key]] + [m[key] for m in seed_runs], dtype=float)
        v = v[np.isfinite(v)]
        spread[key] = float(v.std(ddof=1) / abs(v.mean())) if len(v) > 1 and v.mean() != 0 else float("nan")
    return spread


def write_outputs(rows, out, floor, spread=None):
    keys = ["axis", "name", "reference", "threads", "particles", "steps", "wall_s", "us_per_step"] + \
           [f"err_{k}" for k in METRICS] + ["err_energy_residual"] + METRICS[2:] + \
           (["above_seed_spread"] if spread else [])
    if spread:
        for r in rows:
            r["above_seed_spread"] = " ".join(k for k in METRICS if not r["reference"] and
                                              math.isfinite(spread[k]) and r[f"err_{k}"] > spread[k])
        with open(os.path.join(out, "seed_spread.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["metric", "relative_spread", "seeds"])
            for k in METRICS:
                w.writerow([k, spread[k], spread["_n"]])
    with open(os.path.join(out, "study.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)
    front = pareto(rows)
    rec, used = recommend(rows, floor)
    lines = ["| axis | variant | wall (s) | us/step | L2 to peak | L2 to end | modulus | peak stress | peak strain | "
             "Kaiser strain | breaks | events | b (MLE) | energy residual |", "| --- " * 14 + "|"]
    pct = lambda v: "ref" if v == 0.0 else ("n/a" if math.isnan(v) else f"{100 * v:.2f} %")  # noqa: E731
    residual = lambda v: "n/a" if math.isnan(v) else f"{100 * v:.3f} %"  # noqa: E731
    for r in rows:
        mark = " *" if r["name"] in front else ""
        flag = lambda k: "" if not spread or r["reference"] or not r[f"err_{k}"] > spread[k] else " !"  # noqa: E731
        lines.append(f"| {r['axis']} | {r['name']}{mark} | {r['wall_s']:.1f} | {r['us_per_step']:.0f} | " +
                     " | ".join(pct(0.0 if r["reference"] else r[f"err_{k}"]) + flag(k) for k in METRICS) +
                     " | " + residual(r["err_energy_residual"]) + " |")
    if spread:
        lines.append(f"| seed spread | {spread['_n']} seeds | | | " +
                     " | ".join(pct(spread[k]) if spread[k] != 0.0 else "0 %" for k in METRICS) + " | |")
    lines.append("")
    lines.append("`*`: on the Pareto front of its axis (no run of the axis is both faster and closer to the "
                 "reference in L2 to peak). Energy residual: the run's own balance residual at the end over its "
                 "platen work (not against the reference).")
    lines.append("")
    if spread:
        lines.append("Seed spread: the global reference run with " + f"{spread['_n']} seeds (the case's own and "
                     "`seeds`); `!` marks an error above it. An error below the seed spread cannot be told from a "
                     "change of seed.")
        lines.append("")
    if floor:
        lines.append("Round-off floor (the threads axis: the same run on another thread count): " +
                     ", ".join(f"{k} {100 * v:.2f} %" for k, v in floor.items()) + ".")
        lines.append("")
    lines.append("Recommended: the fastest run whose modulus and peak-stress errors stay under 1 % and AE-count and b "
                 "errors under 5 % against the global reference (the first axis' reference), each bound raised to the "
                 "round-off floor where that is higher (bounds used: " +
                 ", ".join(f"{k} {100 * v:.1f} %" for k, v in used.items()) + "): " +
                 (f"**{rec['name']}** ({rec['axis']}, {rec['wall_s']:.1f} s; modulus {100 * rec['global']['modulus']:.2f} %, "
                  f"peak {100 * rec['global']['peak_stress']:.2f} %, events {100 * rec['global']['events']:.2f} %, "
                  f"b {100 * rec['global']['b_mle']:.2f} %)" if rec else "none reaches those bounds"))
    with open(os.path.join(out, "study.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for axis in dict.fromkeys(r["axis"] for r in rows):
        sel = [r for r in rows if r["axis"] == axis and not r["reference"]]
        if not sel:
            continue
        ax.loglog([r["wall_s"] for r in sel], [max(r["err_l2_to_peak"], 1e-16) for r in sel], "o-", label=axis)
        for r in sel:
            ax.annotate(r["name"], (r["wall_s"], max(r["err_l2_to_peak"], 1e-16)), fontsize=7, xytext=(3, 3),
                        textcoords="offset points")
    ax.set_xlabel("wall time of the run (s)")
    ax.set_ylabel("relative L2 error of stress-strain to the peak")
    ax.set_title("error against run time (each axis against its most accurate run)")
    ax.legend(fontsize=8)
    fig.savefig(os.path.join(out, "study.png"), dpi=120, bbox_inches="tight")
    plt.close(fig)
    return rec


def main(argv):
    if len(argv) < 3:
        print(__doc__)
        return 1
    binary, study_path = os.path.abspath(argv[1]), argv[2]
    out = argv[argv.index("--out") + 1] if "--out" in argv else os.path.join(
        "out", "study_" + os.path.splitext(os.path.basename(study_path))[0])
    only = [a for a in argv[argv.index("--only") + 1:] if a != "--reuse"] if "--only" in argv else None
    try:
        with open(study_path, "rb") as f:
            study = tomllib.load(f)
    except OSError as e:
        print(f"aedem study: {study_path}: cannot read: {e.strerror}", file=sys.stderr)
        return 1
    except tomllib.TOMLDecodeError as e:
        print(f"aedem study: {study_path}: {e}", file=sys.stderr)
        return 1
    for key in study:
        if key not in ("case", "threads", "set", "variant", "description", "recommend_from", "seeds"):
            print(f"aedem study: {study_path}: unknown key '{key}'", file=sys.stderr)
            return 1
    case = study["case"]
    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    variants = [v for v in study["variant"] if only is None or v["axis"] in only]
    axes = {}
    for v in variants:
        axes.setdefault(v["axis"], []).append(v)
    for axis, vs in axes.items():
        if sum(bool(v.get("reference", False)) for v in vs) != 1:
            print(f"aedem study: {study_path}: axis '{axis}' needs exactly one variant with reference = true",
                  file=sys.stderr)
            return 1
    rows = []
    measured_all = {}
    global_dir = None
    comparable = study.get("recommend_from", list(axes))
    done = {}  # identical settings run once (an axis reference is often another axis' variant)
    for axis, vs in axes.items():
        measured = {}
        for v in vs:
            name = v["name"]
            run_dir = os.path.join(out, "runs", re.sub(r"[^A-Za-z0-9_.-]+", "_", f"{axis}_{name}"))
            threads = v.get("threads", study.get("threads", 2))
            sets = study.get("set", []) + v.get("set", [])
            key = (tuple(sorted(sets)), threads)
            if key not in done:
                wall, steps = run_variant(binary, case, run_dir, sets, threads, "--reuse" in argv)
                done[key] = (run_dir, wall, steps)
            run_dir, wall, steps = done[key]
            m = measure(os.path.join(run_dir, "results.h5"))
            measured[name] = (v, m, wall, steps, threads)
            measured_all[name] = m
            if global_dir is None and v.get("reference", False):
                global_dir = run_dir
            print(f"study: {axis:12} {name:24} {wall:8.1f} s  {steps} steps  peak {m['peak_stress'] / 1e6:.1f} MPa "
                  f"breaks {m['breaks']:.0f}", flush=True)
        ref = next(m for v, m, *_ in measured.values() if v.get("reference", False))
        for name, (v, m, wall, steps, threads) in measured.items():
            e = errors(m, ref)
            row = {"axis": axis, "name": name, "reference": bool(v.get("reference", False)), "threads": threads,
                   "particles": m["particles"], "steps": steps, "wall_s": wall, "us_per_step": 1e6 * wall / steps,
                   "err_energy_residual": m["energy_residual"]}
            row.update({f"err_{k}": e[k] for k in METRICS})
            row.update({k: m[k] for k in METRICS[2:]})
            rows.append(row)
    # errors against the global reference (the first axis' reference) for the axes that share its specimen
    gm = measure(os.path.join(global_dir, "results.h5")) if global_dir else None
    floor = {}
    for r in rows:
        r["global"] = errors(measured_all[r["name"]], gm) if gm and r["axis"] in comparable else None
        if r["axis"] == "threads" and not r["reference"]:
            for k in ("modulus", "peak_stress", "events", "b_mle"):
                floor[k] = max(floor.get(k, 0.0), r[f"err_{k}"])
    spread = None
    seeds = study.get("seeds", [])
    if seeds and global_dir:
        if not (isinstance(seeds, list) and all(isinstance(x, int) for x in seeds)):
            print(f"aedem study: {study_path}: seeds must be a list of whole numbers", file=sys.stderr)
            return 1
        ref_variant = next(v for v in variants if v.get("reference", False))
        sets = study.get("set", []) + ref_variant.get("set", [])
        threads = ref_variant.get("threads", study.get("threads", 2))
        seed_runs = []
        for seed in seeds:
            run_dir = os.path.join(out, "runs", f"seed_{seed}")
            wall, steps = run_variant(binary, case, run_dir, sets + [f"case.seed={seed}"], threads, "--reuse" in argv)
            seed_runs.append(measure(os.path.join(run_dir, "results.h5")))
            print(f"study: seed {seed:<6} {ref_variant['name']:24} {wall:8.1f} s  peak "
                  f"{seed_runs[-1]['peak_stress'] / 1e6:.1f} MPa breaks {seed_runs[-1]['breaks']:.0f}", flush=True)
        spread = seed_spread(gm, seed_runs)
        spread["_n"] = len(seeds) + 1
    rec = write_outputs(rows, out, floor, spread)
    print(f"study: wrote {out}/study.csv, study.md, study.png; recommended: {rec['name'] if rec else 'none'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
