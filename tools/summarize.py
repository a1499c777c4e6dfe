#!/usr/bin/python3
"""Summary of a uniaxial run for the README: counts, modulus, peak, break onset.

Usage: summarize.py OUT/results.h5 [--markdown]

Rules (stated so the numbers can be checked):
- stress = mean of the top and bottom platen stresses (compression positive);
- elastic modulus = least-squares slope of stress against strain over the
  samples before the peak whose stress lies between 10 % and 50 % of the peak;
- peak = largest stress sample, and its strain;
- break onset = platen strain at the first break; also the strains by which
  1 % and 10 % of all breaks had happened.
"""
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
    sel = (np.arange(len(stress)) < k) & (stress >= 0.1 * peak) & (stress <= 0.5 * peak)
    modulus = np.polyfit(strain[sel], stress[sel], 1)[0] if sel.sum() >= 2 else float("nan")
    strain_at = lambda t: float(np.interp(t, time, strain))
    n = len(breaks_t)
    out.update({
        "final_strain": float(strain[-1]),
        "modulus_GPa": modulus / 1e9,
        "peak_MPa": peak / 1e6,
        "peak_strain": float(strain[k]),
        "breaks": n,
        "tensile_fraction": float(np.mean(mode == 0)) if n else float("nan"),
        "first_break_strain": strain_at(breaks_t[0]) if n else float("nan"),
        "strain_1pct_breaks": strain_at(np.sort(breaks_t)[max(0, int(0.01 * n) - 1)]) if n else float("nan"),
        "strain_10pct_breaks": strain_at(np.sort(breaks_t)[max(0, int(0.10 * n) - 1)]) if n else float("nan"),
    })
    return out


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 1
    s = summarize(sys.argv[1])
    for key, value in s.items():
        print(f"{key:22} {value:.6g}" if isinstance(value, float) else f"{key:22} {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
