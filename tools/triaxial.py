#!/usr/bin/python3
"""Triaxial study: the strength envelope, the elastic constants and the b value against the confining pressure.

Usage: triaxial.py ENSEMBLE_DIR [ENSEMBLE_DIR ...] --out DIR

Each ENSEMBLE_DIR is an `aedem ensemble` of one case at one confining pressure (its runs/seed_*/results.h5 and
ensemble_runs.csv, made by tools/summarize.py). Rules:
- per run, sigma3 = the side walls' mean stress at the peak of the deviator sigma1 - sigma3 (0 for a test without
  confinement) and sigma1 = the axial stress there;
- the envelope: sigma1 = sigma_c + k sigma3 by least squares over every run; Mohr-Coulomb gives
  phi = asin((k - 1) / (k + 1)) and c = sigma_c (1 - sin phi) / (2 cos phi); their standard errors come from the
  fit's covariance, propagated to first order;
- per pressure: the mean and the standard deviation (n - 1) over the seeds of every figure.
Writes DIR/triaxial.json, DIR/triaxial.md and DIR/triaxial.png (deviator against axial strain per pressure, the
Mohr circles of the mean peaks with the envelope, b against the confining pressure).
"""
import argparse
import csv
import glob
import json
import math
import os

import h5py
import numpy as np

FIGURES = [("confining_MPa", "sigma3 at the peak (MPa)"), ("peak_axial_MPa", "sigma1 at the peak (MPa)"),
           ("peak_MPa", "peak deviator (MPa)"), ("peak_strain", "peak strain"), ("modulus_GPa", "E, platens (GPa)"),
           ("gauge_modulus_GPa", "E, interior gauges (GPa)"), ("poisson_ratio", "Poisson ratio"),
           ("dilatancy_over_peak", "onset of dilatancy / peak deviator"), ("onset_strain_count", "AE onset strain"),
           ("events", "AE events"), ("b_mle", "b, maximum likelihood"), ("b_lsq", "b, least squares")]


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return float("nan")


def read_runs(folder):
    with open(os.path.join(folder, "ensemble_runs.csv")) as f:
        rows = [{k: (v if k == "status" else number(v)) for k, v in r.items()} for r in csv.DictReader(f)]
    for r in rows:
        if not math.isfinite(r.get("confining_MPa", float("nan"))):  # a test without confinement
            r["confining_MPa"], r["peak_axial_MPa"] = 0.0, r["peak_MPa"]
        r["dilatancy_over_peak"] = r.get("dilatancy_MPa", float("nan")) / r["peak_MPa"]
        r["folder"] = os.path.join(folder, "runs", f"seed_{int(r['seed'])}")
    return rows


def stats(values):
    v = np.array([x for x in values if math.isfinite(x)], dtype=float)
    if len(v) == 0:
        return {"n": 0, "mean": float("nan"), "sd": float("nan"), "min": float("nan"), "max": float("nan")}
    return {"n": len(v), "mean": float(v.mean()), "sd": float(v.std(ddof=1)) if len(v) > 1 else float("nan"),
            "min": float(v.min()), "max": float(v.max())}


def envelope(sigma3, sigma1):
    """Least squares sigma1 = sigma_c + k sigma3, then Mohr-Coulomb c and phi with first-order standard errors."""
    x, y = np.asarray(sigma3, float), np.asarray(sigma1, float)
    a = np.vstack([np.ones_like(x), x]).T
    coef, res, _, _ = np.linalg.lstsq(a, y, rcond=None)
    sc, k = coef
    dof = len(x) - 2
    resid = y - a @ coef
    s2 = float(resid @ resid) / dof if dof > 0 else float("nan")
    cov = s2 * np.linalg.inv(a.T @ a)
    sin_phi = (k - 1) / (k + 1)
    phi = math.asin(sin_phi)
    c = sc * (1 - sin_phi) / (2 * math.cos(phi))
    # derivatives: dphi/dk = 1 / ((k + 1) sqrt(k)); c = sigma_c / (2 sqrt(k))
    dphi_dk = 1 / ((k + 1) * math.sqrt(k))
    grad_c = np.array([1 / (2 * math.sqrt(k)), -sc / (4 * k ** 1.5)])
    return {"sigma_c_MPa": float(sc), "k": float(k), "phi_deg": math.degrees(phi),
            "phi_se_deg": math.degrees(dphi_dk * math.sqrt(cov[1, 1])) if dof > 0 else float("nan"),
            "c_MPa": float(c), "c_se_MPa": float(math.sqrt(grad_c @ cov @ grad_c)) if dof > 0 else float("nan"),
            "rms_residual_MPa": math.sqrt(s2) if dof > 0 else float("nan"), "runs": len(x)}


def target_pressure(run_folder):
    """The confinement the run was made with (MPa; 0 without)."""
    with h5py.File(os.path.join(run_folder, "results.h5"), "r") as f:
        d = f["parameters/derived"]
        return float(d["confining_pressure"][0]) / 1e6 if "confining_pressure" in d else 0.0


def made_with(folder):
    path = sorted(glob.glob(os.path.join(folder, "runs", "seed_*", "results.h5")))[0]
    with h5py.File(path, "r") as f:
        p = f["parameters"]
        return {"version": p["version"][()].decode(), "case_file": p["case_file"][()].decode(),
                "argv": p["argv"][()].decode()}


def draw(groups, env, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(16, 4.8))
    colours = plt.cm.viridis(np.linspace(0, 0.85, len(groups)))
    for (p, rows), colour in zip(groups, colours):
        for q, r in enumerate(rows):
            with h5py.File(os.path.join(r["folder"], "results.h5"), "r") as f:
                o = f["observables"]
                strain = o["strain/value"][()]
                axial = 0.5 * (o["stress_top/value"][()] + o["stress_bottom/value"][()])
                if "confining_stress_x" in o:
                    axial = axial - 0.5 * (o["confining_stress_x/value"][()] + o["confining_stress_y/value"][()])
            ax[0].plot(strain, axial / 1e6, color=colour, lw=1.2 if q == 0 else 0.6, alpha=1 if q == 0 else 0.5,
                       label=f"sigma3 = {p:g} MPa" if q == 0 else None)
    ax[0].set(xlabel="axial strain (platens)", ylabel="deviator sigma1 - sigma3 (MPa)",
              title="stress-strain curves (every seed)")
    ax[0].legend()
    sig = np.linspace(0, max(stats([r["peak_axial_MPa"] for r in rows])["mean"] for _, rows in groups) * 1.05, 200)
    for (p, rows), colour in zip(groups, colours):
        s1 = stats([r["peak_axial_MPa"] for r in rows])["mean"]
        s3 = stats([r["confining_MPa"] for r in rows])["mean"]
        centre, radius = 0.5 * (s1 + s3), 0.5 * (s1 - s3)
        t = np.linspace(0, np.pi, 200)
        ax[1].plot(centre + radius * np.cos(t), radius * np.sin(t), color=colour, label=f"{p:g} MPa")
    phi = math.radians(env["phi_deg"])
    ax[1].plot(sig, env["c_MPa"] + sig * math.tan(phi), "k--",
               label=f"c = {env['c_MPa']:.1f} MPa, phi = {env['phi_deg']:.1f} deg")
    ax[1].set(xlabel="normal stress (MPa)", ylabel="shear stress (MPa)", title="Mohr circles of the mean peaks",
              aspect="equal")
    ax[1].set_ylim(bottom=0)
    ax[1].legend(fontsize=8)
    pressures = [p for p, _ in groups]
    for key, marker, label in (("b_mle", "o", "b, maximum likelihood"), ("b_lsq", "s", "b, least squares")):
        m = [stats([r[key] for r in rows]) for _, rows in groups]
        ax[2].errorbar(pressures, [s["mean"] for s in m], yerr=[s["sd"] if math.isfinite(s["sd"]) else 0 for s in m],
                       marker=marker, capsize=4, label=label)
    ax[2].set(xlabel="confining pressure (MPa)", ylabel="b", title="b value against confinement (mean +- sd over seeds)")
    ax[2].legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "triaxial.png"), dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("ensembles", nargs="+")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    groups = []
    for folder in a.ensembles:
        rows = read_runs(folder)
        groups.append((target_pressure(rows[0]["folder"]), rows))
    groups.sort(key=lambda g: g[0])
    everyone = [r for _, rows in groups for r in rows]
    env = envelope([r["confining_MPa"] for r in everyone], [r["peak_axial_MPa"] for r in everyone])
    per = [{"pressure_MPa": p, "seeds": [int(r["seed"]) for r in rows],
            **{key: stats([r[key] for r in rows]) for key, _ in FIGURES}} for p, rows in groups]
    ucs = [s for s in per if s["pressure_MPa"] == 0]
    result = {"envelope": env, "per_pressure": per, "made_with": made_with(a.ensembles[0]),
              "ucs_MPa": ucs[0]["peak_axial_MPa"]["mean"] if ucs else float("nan")}
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "triaxial.json"), "w") as f:
        json.dump(result, f, indent=1, sort_keys=True)
    fmt = lambda s: f"{s['mean']:.4g} +- {s['sd']:.2g}" if math.isfinite(s["sd"]) else f"{s['mean']:.4g}"
    lines = [f"# Triaxial study of {result['made_with']['case_file']}", "",
             f"Made with {result['made_with']['version']} from {result['made_with']['case_file']}; "
             "mean +- sd over the seeds (tools/triaxial.py states the rules).", "",
             "| figure | " + " | ".join(f"{s['pressure_MPa']:g} MPa" for s in per) + " |",
             "| --- |" + " --- |" * len(per)]
    for key, label in FIGURES:
        lines.append(f"| {label} | " + " | ".join(fmt(s[key]) for s in per) + " |")
    lines += ["", f"Envelope over {env['runs']} runs: sigma1 = {env['sigma_c_MPa']:.1f} MPa + {env['k']:.3f} sigma3 "
              f"(rms residual {env['rms_residual_MPa']:.2f} MPa): c = {env['c_MPa']:.1f} +- {env['c_se_MPa']:.1f} MPa, "
              f"phi = {env['phi_deg']:.1f} +- {env['phi_se_deg']:.1f} degrees.", "", "Figure: triaxial.png.", ""]
    with open(os.path.join(a.out, "triaxial.md"), "w") as f:
        f.write("\n".join(lines))
    draw(groups, env, a.out)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
