#!/usr/bin/python3
"""An ensemble of seeds of one case: every figure with its mean, spread and interval.
`aedem ensemble CASE --seeds N` calls this.

Usage: ensemble.py AEDEM_BINARY CASE --seeds N [--first-seed S] [--out DIR] [--threads T] [--jobs J]
                   [--set key=value ...] [--title TEXT]

Seed k sets case.seed (the packing, the bond strengths and every other draw of the run). The runs go to
DIR/runs/seed_<k>/ (default DIR: out/ensemble_<case name>), J at a time with T threads each (default: T = 1 and
J = the cores). A seed whose results.h5 is complete and was made with the same case text, overrides and aedem
version is reused, so an interrupted ensemble finishes where it stopped.

Per seed: the summary of tools/summarize.py. Over the seeds, for every figure: n, mean, standard deviation
(n - 1), the 95 % interval of the mean (Student t), min and max. Writes DIR/ensemble_runs.csv (one row per seed),
DIR/ensemble.csv and DIR/ensemble.md (the statistics), DIR/ensemble.json (both), and figures:
DIR/stress_strain_envelope.png (every seed, the mean and the min-max band, the case's [reference] values marked, if it declares any) and
DIR/gutenberg_richter_band.png (cumulative counts of every seed and their band).
"""
import csv
import hashlib
import json
import math
import os
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from summarize import summarize  # noqa: E402

# Student t, two-sided 95 %, by degrees of freedom (1.96 beyond the table)
T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262, 10: 2.228,
       11: 2.201, 12: 2.179, 13: 2.160, 14: 2.145, 15: 2.131, 16: 2.120, 17: 2.110, 18: 2.101, 19: 2.093, 20: 2.086,
       25: 2.060, 30: 2.042, 40: 2.021, 60: 2.000, 120: 1.980}

FIELDS = [("modulus_GPa", "elastic modulus (GPa)"), ("tangent_initial_GPa", "tangent, strain 0-0.0015 (GPa)"),
          ("tangent_mid_GPa", "tangent, strain 0.004-0.006 (GPa)"), ("peak_MPa", "peak stress (MPa)"),
          ("peak_strain", "peak strain"), ("peak_reached", "peak reached: specimen failed (share of seeds)"), ("stress_0.02_MPa", "stress at strain 0.02 (MPa)"),
          ("stress_0.025_MPa", "stress at strain 0.025 (MPa)"),
          ("steepest_drop_over_peak", "largest drop within 0.001 / peak"),
          ("onset_strain_count", "AE onset strain, by number"), ("onset_strain_energy", "AE onset strain, by energy"),
          ("first_break_strain", "first break strain"), ("breaks", "breaks"), ("events", "AE events"),
          ("b_lsq", "b, least squares"), ("b_mle", "b, maximum likelihood"), ("mc", "Mc"),
          ("b_mle_kinetic", "b, kinetic magnitudes (MLE)"), ("energy_residual_over_work", "energy residual / platen work"),
          ("inside_box_fraction", "inside the initial box + 1 diameter at the end"),
          ("mw_min", "Mw, smallest"), ("mw_median", "Mw, median"), ("mw_max", "Mw, largest"),
          ("b_mle_mw", "b of Mw (MLE)"), ("mc_mw", "Mc of Mw"),
          *[(f"{field}_{r}", f"{label}, {name}") for r, name in
            (("largest_break", "largest break"), ("event_sum", "event sum"), ("kinetic", "kinetic"),
             ("moment", "moment magnitude")) for field, label in
            (("b_lsq", "b (least squares)"), ("b_mle", "b (MLE)"), ("mc", "Mc"), ("lsq_from", "LSQ fit from M"),
             ("lsq_to", "LSQ fit to M"))],
          ("source_tensile_fraction", "source type tensile (fraction of events)"),
          ("source_shear_fraction", "source type shear"), ("source_mixed_fraction", "source type mixed"),
          ("source_closing_fraction", "source type closing"),
          ("mw_static_median", "Mw of the static tensors, median"),
          ("source_tensile_fraction_static", "static tensors: source type tensile"),
          ("source_closing_fraction_static", "static tensors: source type closing"),
          ("closing_fraction_single_break", "single-break events: source type closing"),
          ("compressed_break_fraction", "breaks whose bond was in compression (released force pushes apart)"),
          ("detection_1", "detected by 1 sensor (acceleration picks)"),
          ("detection_4", "detected by 4 sensors"), ("detection_20", "detected by 20 sensors"),
          ("detection_1_kinetic_energy", "detected by 1 sensor, kinetic-energy picks"),
          ("detection_20_kinetic_energy", "detected by 20 sensors, kinetic-energy picks"),
          ("matched_pick_fraction", "picks matched to an event"),
          ("isolated_events", "events alone in time"), ("located", "events located"),
          ("location_error_median_mm", "location error, median (mm)"),
          ("location_error_p90_mm", "location error, 90th percentile (mm)"),
          ("located_fraction", "share of the events alone in time located inside"),
          ("p_wave_speed", "P-wave speed of location (m/s; the calibration shots')"),
          ("p_wave_speed_modulus", "P-wave speed from the static modulus (m/s)"),
          ("onsets", "softening onsets (bonds past their strength)"),
          ("onsets_isolated", "softening onsets alone in time"), ("onsets_located", "softening onsets located"),
          ("onsets_located_fraction", "share of the onsets alone in time located inside"),
          ("onset_error_median_mm", "onset location error, median (mm)"),
          ("onset_error_p90_mm", "onset location error, 90th percentile (mm)"),
          ("poisson_ratio", "Poisson ratio (interior gauges)"), ("gauge_modulus_GPa", "modulus, interior gauges (GPa)"),
          ("dilatancy_strain", "onset of dilatancy, strain"), ("dilatancy_MPa", "onset of dilatancy, stress (MPa)"),
          ("confining_MPa", "confining stress at the peak (MPa)"), ("peak_axial_MPa", "sigma1 at the peak (MPa)"),
          ("brazilian_MPa", "Brazilian tensile strength 2 F / (pi D t) (MPa)")]


def t95(dof):
    if dof in T95:
        return T95[dof]
    known = sorted(T95)
    larger = [d for d in known if d > dof]
    return T95[larger[0]] if larger else 1.96


def statistics(values):
    v = np.array([x for x in values if x is not None and math.isfinite(x)], dtype=float)
    n = len(v)
    if n == 0:
        return {"n": 0, "mean": float("nan"), "sd": float("nan"), "ci_lo": float("nan"), "ci_hi": float("nan"),
                "min": float("nan"), "max": float("nan")}
    mean = float(v.mean())
    sd = float(v.std(ddof=1)) if n > 1 else float("nan")
    half = t95(n - 1) * sd / math.sqrt(n) if n > 1 else float("nan")
    return {"n": n, "mean": mean, "sd": sd, "ci_lo": mean - half, "ci_hi": mean + half,
            "min": float(v.min()), "max": float(v.max())}


def parse(argv):
    if len(argv) < 2:
        raise SystemExit(__doc__)
    a = {"aedem": argv[0], "case": argv[1], "seeds": None, "first": 1, "out": None, "threads": 1, "jobs": None,
         "sets": [], "title": None}
    k = 2
    while k < len(argv):
        key = argv[k]
        if key not in ("--seeds", "--first-seed", "--out", "--threads", "--jobs", "--set", "--title") or k + 1 >= len(argv):
            raise SystemExit(f"ensemble: unknown or incomplete option '{key}'\n\n{__doc__}")
        value = argv[k + 1]
        if key == "--set":
            a["sets"].append(value)
        elif key in ("--seeds", "--first-seed", "--threads", "--jobs"):
            try:
                number = int(value)
            except ValueError:
                raise SystemExit(f"ensemble: {key} needs a whole number, got '{value}'")
            if number < (0 if key == "--first-seed" else 1):
                raise SystemExit(f"ensemble: {key} {number} is out of range")
            a[{"--seeds": "seeds", "--first-seed": "first", "--threads": "threads", "--jobs": "jobs"}[key]] = number
        else:
            a[key[2:]] = value
        k += 2
    if a["seeds"] is None:
        raise SystemExit("ensemble: --seeds N is required")
    if any(s.startswith("case.seed=") for s in a["sets"]):
        raise SystemExit("ensemble: case.seed is the ensemble's axis; use --first-seed")
    if not os.path.isfile(a["case"]):
        raise SystemExit(f"ensemble: no case file '{a['case']}'")
    if a["jobs"] is None:
        a["jobs"] = max(1, (os.cpu_count() or 1) // a["threads"])
    return a


def fingerprint(a, seed):
    with open(a["case"], "rb") as f:
        case = hashlib.sha256(f.read()).hexdigest()
    version = subprocess.run([a["aedem"], "--version"], capture_output=True, text=True).stdout.strip()
    return {"case_sha256": case, "sets": a["sets"], "seed": seed, "version": version}


def finished(run_dir, stamp):
    path = os.path.join(run_dir, "results.h5")
    marker = os.path.join(run_dir, "ensemble_run.json")
    if not (os.path.isfile(path) and os.path.isfile(marker)):
        return False
    try:
        with open(marker) as f:
            if json.load(f) != stamp:
                return False
        with h5py.File(path, "r") as f:
            status = f.attrs["status"]
            return (status.decode() if isinstance(status, bytes) else status) == "completed"
    except (OSError, ValueError, KeyError):
        return False


def run_all(a, out):
    seeds = list(range(a["first"], a["first"] + a["seeds"]))
    pending, dirs = [], {}
    for seed in seeds:
        d = os.path.join(out, "runs", f"seed_{seed}")
        dirs[seed] = d
        stamp = fingerprint(a, seed)
        if finished(d, stamp):
            print(f"seed {seed}: reused {d}/results.h5", flush=True)
        else:
            pending.append((seed, stamp))
    running = []
    failed = []

    def reap(block):
        nonlocal running
        still = []
        for seed, proc, log, stamp in running:
            code = proc.wait() if block else proc.poll()
            if code is None:
                still.append((seed, proc, log, stamp))
                continue
            log.close()
            if code == 0:
                with open(os.path.join(dirs[seed], "ensemble_run.json"), "w") as f:
                    json.dump(stamp, f)
                print(f"seed {seed}: done", flush=True)
            else:
                failed.append(seed)
                print(f"seed {seed}: failed (exit {code}), see {dirs[seed]}.log", flush=True)
            block = False
        running = still

    for seed, stamp in pending:
        while len(running) >= a["jobs"]:
            reap(True)
        os.makedirs(os.path.dirname(dirs[seed]), exist_ok=True)
        cmd = [a["aedem"], "run", a["case"], "--out", dirs[seed], "--overwrite", "--threads", str(a["threads"]),
               "--set", f"case.seed={seed}"]
        for s in a["sets"]:
            cmd += ["--set", s]
        print(f"seed {seed}: {' '.join(cmd)}", flush=True)
        log = open(dirs[seed] + ".log", "w")
        running.append((seed, subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT), log, stamp))
    while running:
        reap(True)
    if failed:
        raise SystemExit(f"ensemble: seeds {failed} failed; the finished ones are kept for a rerun")
    return seeds, dirs


def fmt(v):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    a = abs(v)
    return f"{v:.0f}" if a >= 100 else f"{v:.3g}" if a >= 0.1 else f"{v:.4f}" if a >= 1e-3 else f"{v:.3g}"


def reference_marks(path):
    """The values the case declares under [reference] (tools read them from /parameters/resolved_config): the
    source's name and {field: value}, empty when the case declares none."""
    import tomllib
    with h5py.File(path, "r") as f:
        config = tomllib.loads(f["parameters/resolved_config"][()].decode())
    r = config.get("reference", {})
    marks = {}
    if r.get("youngs_modulus", 0) > 0:
        marks["modulus_GPa"] = r["youngs_modulus"] / 1e9
    if r.get("peak_strain", 0) > 0:
        marks["peak_strain"] = r["peak_strain"]
    if r.get("onset_strain", 0) > 0:
        marks["onset_strain_count"] = marks["onset_strain_energy"] = r["onset_strain"]
    if r.get("b_value", 0) > 0:
        marks["b_lsq"] = r["b_value"]
    return (r.get("source") or "reference"), marks


def figures(out, seeds, dirs, rows, source, ref):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = {}
    runs = []
    for seed in seeds:
        with h5py.File(os.path.join(dirs[seed], "results.h5"), "r") as f:
            strain = f["observables/strain/value"][()]
            stress = 0.5 * (f["observables/stress_top/value"][()] + f["observables/stress_bottom/value"][()]) / 1e6
        runs.append((strain, stress))
    # the axis from the data: the largest strain any seed reached
    top = max((float(np.nanmax(s)) for s, _ in runs if len(s)), default=0.0) or 1.0
    grid = np.linspace(0.0, top, 501)
    curves = []
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for strain, stress in runs:
        ax.plot(strain, stress, lw=0.6, color="0.6")
        curves.append(np.interp(grid, strain, stress, right=np.nan))
    c = np.array(curves)
    ax.fill_between(grid, np.nanmin(c, axis=0), np.nanmax(c, axis=0), color="C0", alpha=0.2, label="min-max of seeds")
    ax.plot(grid, np.nanmean(c, axis=0), color="C0", lw=1.6, label=f"mean of {len(seeds)} seeds")
    # reference lines only where the case declares them ([reference] in the case file)
    if "peak_strain" in ref:
        ax.axvline(ref["peak_strain"], color="C3", ls="--", lw=1, label=f"{source}: peak strain {ref['peak_strain']:g}")
    if "onset_strain_count" in ref:
        ax.axvline(ref["onset_strain_count"], color="C2", ls=":", lw=1,
                   label=f"{source}: AE onset {ref['onset_strain_count']:g}")
    if "modulus_GPa" in ref:
        e = np.linspace(0, 0.25 * top, 2)
        ax.plot(e, ref["modulus_GPa"] * 1e3 * e, color="C3", lw=1, label=f"{source}: E = {ref['modulus_GPa']:g} GPa")
    ax.set_xlabel("axial strain")
    ax.set_ylabel("axial stress (MPa)")
    ax.set_xlim(0, top)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7)
    labels["stress_strain_envelope.png"] = [t.get_text() for t in ax.get_legend().get_texts()]
    ax.set_title("Stress-strain curves over seeds", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "stress_strain_envelope.png"), dpi=130)
    plt.close(fig)

    magnitudes = []
    for seed in seeds:
        with h5py.File(os.path.join(dirs[seed], "results.h5"), "r") as f:
            if "events/ae/magnitude" in f:
                m = f["events/ae/magnitude"][()]
                magnitudes.append(m[np.isfinite(m)])
    every = np.concatenate(magnitudes) if magnitudes else np.array([0.0])
    mgrid = np.arange(np.floor(10 * every.min()) / 10, every.max() + 0.1, 0.1) if every.size else np.array([0.0])
    counts = []
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for m in magnitudes:
        n = np.array([(m >= x).sum() for x in mgrid], dtype=float)
        counts.append(n)
        ax.semilogy(mgrid, np.where(n > 0, n, np.nan), lw=0.6, color="0.6")
    if counts:
        c = np.array(counts)
        c[c == 0] = np.nan
        ax.fill_between(mgrid, np.nanmin(c, axis=0), np.nanmax(c, axis=0), color="C0", alpha=0.2,
                        label="min-max of seeds")
        ax.semilogy(mgrid, np.exp(np.nanmean(np.log(c), axis=0)), color="C0", lw=1.6, label="geometric mean")
    b = [r.get("b_lsq") for r in rows]
    st = statistics(b)
    ax.set_title(f"Gutenberg-Richter over {len(seeds)} seeds: b (least squares) {fmt(st['mean'])} +- {fmt(st['sd'])}"
                 + (f" ({source} {ref['b_lsq']:g})" if "b_lsq" in ref else ""), fontsize=9)
    ax.set_xlabel("magnitude M (eq. 5)")
    ax.set_ylabel("events with magnitude >= M")
    ax.legend(fontsize=7)
    labels["gutenberg_richter_band.png"] = [t.get_text() for t in ax.get_legend().get_texts()] + [ax.get_title()]
    fig.tight_layout()
    fig.savefig(os.path.join(out, "gutenberg_richter_band.png"), dpi=130)
    plt.close(fig)
    return labels


def main(argv):
    a = parse(argv)
    name = os.path.splitext(os.path.basename(a["case"]))[0]
    out = a["out"] or os.path.join("out", f"ensemble_{name}")
    os.makedirs(out, exist_ok=True)
    seeds, dirs = run_all(a, out)
    rows = []
    for seed in seeds:
        s = summarize(os.path.join(dirs[seed], "results.h5"))
        s["seed"] = seed
        rows.append(s)
    keys = ["seed"] + sorted({k for r in rows for k in r if k != "seed"})
    with open(os.path.join(out, "ensemble_runs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in keys})
    stats = {key: statistics([r.get(key) for r in rows]) for key, _ in FIELDS}
    with open(os.path.join(out, "ensemble.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["field", "n", "mean", "sd", "ci95_lo", "ci95_hi", "min", "max"])
        for key, _ in FIELDS:
            s = stats[key]
            w.writerow([key, s["n"], s["mean"], s["sd"], s["ci_lo"], s["ci_hi"], s["min"], s["max"]])
    command = "aedem ensemble " + " ".join([a["case"], "--seeds", str(a["seeds"]), "--first-seed", str(a["first"]),
                                            "--threads", str(a["threads"])] + [f"--set {s}" for s in a["sets"]])
    source, ref = reference_marks(os.path.join(dirs[seeds[0]], "results.h5"))
    # a reference column only for a case that declares reference values
    lines = [f"# {a['title'] or 'Ensemble of ' + name}", "",
             f"{len(seeds)} seeds ({seeds[0]}-{seeds[-1]}), made with `{command}`", "",
             f"| figure |{f' {source} |' if ref else ''} mean | sd | 95 % interval of the mean | min - max | n |",
             "| --- |" + (" --- |" if ref else "") + " --- | --- | --- | --- | --- |"]
    for key, label in FIELDS:
        s = stats[key]
        lines.append(f"| {label} |{f' {fmt(ref.get(key))} |' if ref else ''} {fmt(s['mean'])} | {fmt(s['sd'])} | "
                     f"{fmt(s['ci_lo'])} - {fmt(s['ci_hi'])} | {fmt(s['min'])} - {fmt(s['max'])} | {s['n']} |")
    lines += ["", "Rules: tools/summarize.py (per seed); sd with n - 1; the interval is mean +- t(0.975, n - 1) sd / sqrt(n).",
              "", "Figures: stress_strain_envelope.png, gutenberg_richter_band.png.", ""]
    with open(os.path.join(out, "ensemble.md"), "w") as f:
        f.write("\n".join(lines))
    labels = figures(out, seeds, dirs, rows, source, ref)
    with open(os.path.join(out, "ensemble.json"), "w") as f:
        json.dump({"command": command, "seeds": seeds, "statistics": stats, "runs": rows,
                   "reference": {"source": source, "values": ref} if ref else {}, "figure_labels": labels}, f,
                  indent=1, sort_keys=True, allow_nan=True)
    print("\n".join(lines))
    print(f"written: {out}/ensemble.md, ensemble.csv, ensemble_runs.csv, ensemble.json and the figures")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
