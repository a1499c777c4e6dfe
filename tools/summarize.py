#!/usr/bin/python3
"""Summary of a uniaxial or triaxial run for the README: counts, modulus, peak, break onset.

Usage: summarize.py OUT/results.h5 [--json]

Rules (stated so the numbers can be checked):
- stress = mean of the top and bottom platen stresses (compression positive);
  a triaxial test's stress is the deviator, minus the side walls' mean stress
  (sigma3), and its summary adds sigma3 and sigma1 at the peak;
- the interior gauges' Poisson ratio, modulus and onset of dilatancy as the
  analysis wrote them;
- elastic modulus = least-squares slope of stress against strain over the
  samples before the peak whose stress lies between 10 % and 50 % of the peak;
- tangent moduli: least-squares slopes over strains [0, 0.0015] (initial) and
  [0.004, 0.006] (mid); equal for a linear elastic stage;
- peak = largest stress sample, and its strain;
- break onset = platen strain at the first break; also the strains by which
  1 % and 10 % of all breaks had happened;
- stress at strains 0.02 and 0.025 (interpolated), and the steepest drop: the
  largest fall of stress within 0.001 of strain after the peak, over the peak;
- particles still inside the initial box grown by one mean diameter on each
  side, at the last snapshot;
- AE: events, onset strains by count and by energy, b by least squares and by
  maximum likelihood (with Mc and the Shi-Bolt sigma), and the kinetic-magnitude
  b by maximum likelihood, as the run's analysis wrote them;
- energy residual: |input - held - lost| at the end over the platen work
  (runs with the energy budget).
"""
import json
import sys

import h5py
import numpy as np


def series(f, name):
    return f[f"observables/{name}/value"][()]


def summarize(path):
    with h5py.File(path, "r") as f:
        strain = series(f, "strain")
        time = f["observables/strain/time"][()]
        stress = 0.5 * (series(f, "stress_top") + series(f, "stress_bottom"))
        confined = "observables/confining_stress_x" in f
        if confined:  # a triaxial test: the curve is the deviator sigma1 - sigma3
            sigma3 = 0.5 * (series(f, "confining_stress_x") + series(f, "confining_stress_y"))
            sigma1 = stress
            stress = sigma1 - sigma3
        breaks_t = f["events/breaks/time"][()]
        mode = f["events/breaks/mode"][()]
        d = f["parameters/derived"]
        out = {
            "particles": int(d["particle_count"][0]),
            "bonds": int(d["bond_count"][0]),
            "solid_fraction": float(d["solid_fraction"][0]) if "solid_fraction" in d else float("nan"),
            "coordination": float(d["mean_coordination"][0]),
            "status": f.attrs["status"].decode() if isinstance(f.attrs["status"], bytes) else f.attrs["status"],
        }
    k = int(np.argmax(stress))
    peak = stress[k]
    if confined:
        out.update({"confining_MPa": float(sigma3[k]) / 1e6, "peak_axial_MPa": float(sigma1[k]) / 1e6})
    sel = (np.arange(len(stress)) < k) & (stress >= 0.1 * peak) & (stress <= 0.5 * peak)
    modulus = np.polyfit(strain[sel], stress[sel], 1)[0] if sel.sum() >= 2 else float("nan")
    strain_at = lambda t: float(np.interp(t, time, strain))

    def tangent(lo, hi):
        sel = (strain >= lo) & (strain <= hi) & (np.arange(len(stress)) <= k)
        return float(np.polyfit(strain[sel], stress[sel], 1)[0]) / 1e9 if sel.sum() >= 3 else float("nan")
    n = len(breaks_t)
    out.update({
        "final_strain": float(strain[-1]),
        "modulus_GPa": modulus / 1e9,
        "tangent_initial_GPa": tangent(0.0, 0.0015),
        "tangent_mid_GPa": tangent(0.004, 0.006),
        "peak_MPa": peak / 1e6,
        "peak_strain": float(strain[k]),
        "breaks": n,
        "tensile_fraction": float(np.mean(mode == 0)) if n else float("nan"),
        "first_break_strain": strain_at(breaks_t[0]) if n else float("nan"),
        "strain_1pct_breaks": strain_at(np.sort(breaks_t)[max(0, int(0.01 * n) - 1)]) if n else float("nan"),
        "strain_10pct_breaks": strain_at(np.sort(breaks_t)[max(0, int(0.10 * n) - 1)]) if n else float("nan"),
    })
    drop = 0.0
    for q in range(k, len(stress)):
        later = (strain >= strain[q]) & (strain <= strain[q] + 0.001)
        drop = max(drop, float(stress[q] - stress[later].min()))
    out.update({
        "stress_0.02_MPa": float(np.interp(0.02, strain, stress)) / 1e6 if strain[-1] >= 0.02 - 1e-6 else float("nan"),
        "stress_0.025_MPa": float(np.interp(0.025, strain, stress)) / 1e6 if strain[-1] >= 0.025 - 1e-6 else float("nan"),
        "steepest_drop_over_peak": drop / peak,
    })
    with h5py.File(path, "r") as f:
        out.update(inside_box(f))
        out.update(ae_summary(f))
        out.update(ae_science(f))
        out.update(gauges(f))
        if "observables/energy_residual" in f and f["observables/platen_work/value"][-1] > 0:
            out["energy_residual_over_work"] = (abs(float(f["observables/energy_residual/value"][-1])) /
                                                float(f["observables/platen_work/value"][-1]))
    return out


def gauges(f):
    """The interior gauges' Poisson ratio and modulus, the onset of dilatancy, and a Brazilian disc's tensile
    strength, as the analysis wrote them."""
    out = {}
    if "analysis/brazilian/tensile_strength" in f:
        out["brazilian_MPa"] = float(f["analysis/brazilian/tensile_strength"][0]) / 1e6
    g = "analysis/specimen/"
    if g + "peak_reached" in f:  # 1: the specimen failed at its peak; 0: the peak is the largest stress so far
        out["peak_reached"] = float(f[g + "peak_reached"][0])
    if g + "poisson_ratio" not in f:
        return out
    value = lambda name: float(f[g + name][0])
    out.update({"poisson_ratio": value("poisson_ratio"), "gauge_modulus_GPa": value("gauge_modulus") / 1e9,
                "dilatancy_strain": value("dilatancy_onset_strain"), "dilatancy_MPa": value("dilatancy_onset_stress") / 1e6})
    return out


def inside_box(f):
    if "particles/specimen/position" not in f:
        return {}
    initial = f["particles/specimen/initial_position"][()]
    last = f["particles/specimen/position/value"][-1]
    d = float(f["parameters/derived/mean_diameter"][0])
    lo, hi = initial.min(axis=0) - d, initial.max(axis=0) + d
    inside = np.all((last >= lo) & (last <= hi), axis=1)
    return {"inside_box_fraction": float(inside.mean()),
            "inside_box_strain": float(f["particles/specimen/strain/value"][-1])}


def ae_summary(f):
    if "analysis/kaiser" not in f:
        return {}
    g, k = f["analysis/gutenberg_richter"], f["analysis/kaiser"]
    scalar = lambda d, name: float(d[name][0])
    return {
        "events": int(len(f["events/ae/id"])),
        "onset_strain_count": scalar(k, "strain_by_count"),
        "onset_strain_energy": scalar(k, "strain_by_energy"),
        "b_lsq": scalar(g, "b_lsq"), "b_lsq_from": scalar(g, "b_lsq_from"), "b_lsq_to": scalar(g, "b_lsq_to"),
        "b_mle": scalar(g, "b_mle"), "b_mle_sigma": scalar(g, "b_mle_shi_bolt_sigma"), "mc": scalar(g, "mc"),
        "modulus_for_tc_GPa": scalar(f["analysis/specimen"], "elastic_modulus") / 1e9,
        "b_mle_kinetic": (scalar(f["analysis/gutenberg_richter_kinetic"], "b_mle")
                          if "analysis/gutenberg_richter_kinetic" in f else float("nan")),
    }


def magnitude_readings(f):
    """Each magnitude reading's b by least squares and maximum likelihood (/analysis/magnitude_readings)."""
    g = "analysis/magnitude_readings/"
    if g + "reading" not in f:
        return {}
    out = {}
    for k, name in enumerate(n.decode() if isinstance(n, bytes) else str(n) for n in f[g + "reading"][()]):
        for field in ("b_lsq", "b_mle", "mc", "lsq_from", "lsq_to"):
            out[f"{field}_{name}"] = float(f[g + field][k])
    return out


def ae_science(f):
    """Moment magnitudes and source types, the sensors' detection rates and the location error."""
    out = magnitude_readings(f)
    e = "events/ae/"
    if e + "mw" in f and len(f[e + "mw"]):
        mw = f[e + "mw"][()]
        ok = np.isfinite(mw)
        kinds = np.bincount(f[e + "source_type"][()][ok], minlength=4)
        total = max(int(kinds.sum()), 1)
        g = f["analysis/gutenberg_richter_mw"]
        out.update({"mw_min": float(mw[ok].min()), "mw_median": float(np.median(mw[ok])), "mw_max": float(mw[ok].max()),
                    "b_mle_mw": float(g["b_mle"][0]), "mc_mw": float(g["mc"][0]),
                    "source_tensile_fraction": kinds[0] / total, "source_shear_fraction": kinds[1] / total,
                    "source_mixed_fraction": kinds[2] / total, "source_closing_fraction": kinds[3] / total})
        rule = f[e + "moment_tensor"].attrs.get("rule", "")
        if "dynamic" in (rule.decode() if isinstance(rule, bytes) else str(rule)):  # the static readings beside them
            mws = f[e + "mw_static"][()]
            oks = np.isfinite(mws)
            ks = np.bincount(f[e + "source_type_static"][()][oks], minlength=4)
            out.update({"mw_static_median": float(np.median(mws[oks])),
                        "source_tensile_fraction_static": ks[0] / max(int(ks.sum()), 1),
                        "source_closing_fraction_static": ks[3] / max(int(ks.sum()), 1)})
        # a bond whose released force pushes its spheres apart was in compression when it broke
        b = "events/breaks/"
        push = (f[b + "force_x"][()] * f[b + "branch_x"][()] + f[b + "force_y"][()] * f[b + "branch_y"][()] +
                f[b + "force_z"][()] * f[b + "branch_z"][()])
        out["compressed_break_fraction"] = float(np.mean(push > 0)) if len(push) else float("nan")
        single = f[e + "break_count"][()] == 1
        kinds = f[e + "source_type"][()]
        out["closing_fraction_single_break"] = float(np.mean(kinds[single & ok] == 3)) if np.any(single & ok) else float("nan")
    a = "analysis/sensors/"
    if a + "sensor_count" in f:
        k = list(f[a + "sensor_count"][()])
        rate = f[a + "detection_rate"][()]
        before = f[a + "detection_rate_kinetic_energy"][()] if a + "detection_rate_kinetic_energy" in f else None
        for n in (1, 4, 20):
            if n in k:
                out[f"detection_{n}"] = float(rate[k.index(n)])
                if before is not None:
                    out[f"detection_{n}_kinetic_energy"] = float(before[k.index(n)])
        out["matched_pick_fraction"] = float(f[a + "matched_pick_fraction"][0])
    g = "analysis/location/"
    if g + "error" in f:
        isolated = g + "isolated" if g + "isolated" in f else g + "isolated_events"  # earlier files
        located = int(f[g + "located_inside"][0]) if g + "located_inside" in f else int(len(f[g + "event"]))
        out.update({"located": located, "isolated_events": int(f[isolated][0]),
                    "location_error_median_mm": 1e3 * float(f[g + "error_median"][0]),
                    "location_error_p90_mm": 1e3 * float(f[g + "error_p90"][0]),
                    "p_wave_speed": float(f[g + "p_wave_speed"][0])})
        out["located_fraction"] = located / out["isolated_events"] if out["isolated_events"] else float("nan")
        if g + "p_wave_speed_modulus" in f:
            out["p_wave_speed_modulus"] = float(f[g + "p_wave_speed_modulus"][0])
    g = "analysis/location_softening/"
    if g + "error" in f:
        iso = int(f[g + "isolated"][0])
        out.update({"onsets": int(len(f["events/softening/time"])), "onsets_isolated": iso,
                    "onsets_located": int(f[g + "located_inside"][0]),
                    "onsets_located_fraction": int(f[g + "located_inside"][0]) / iso if iso else float("nan"),
                    "onset_error_median_mm": 1e3 * float(f[g + "error_median"][0]),
                    "onset_error_p90_mm": 1e3 * float(f[g + "error_p90"][0])})
    return out


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 1
    s = summarize(sys.argv[1])
    if "--json" in sys.argv[2:]:
        print(json.dumps(s, indent=1, sort_keys=True))
        return 0
    for key, value in s.items():
        print(f"{key:22} {value:.6g}" if isinstance(value, float) else f"{key:22} {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
