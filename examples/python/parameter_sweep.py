#!/usr/bin/python3
"""A parameter sweep from Python: the bonds' mean tensile strength against the largest stress and the breaks.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/parameter_sweep.py [--out out/sweep] [--case CASE]

Each value is one run of the case (default: the 200-sphere pack, seconds each) into OUT/<value>; the
figure OUT/sweep.png plots the largest stress reached (up to strain 0.008: for strong bonds that may be before their
peak) and the number of breaks against the strength.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import aedem  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SMALL = os.path.join(HERE, "..", "..", "cases", "scenes", "small_pack.toml")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/sweep")
    ap.add_argument("--case", default=SMALL)
    ap.add_argument("--strengths", default="60e6,100e6,140e6", help="mean tensile strengths (Pa), comma-separated")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    strengths = [float(s) for s in a.strengths.split(",")]
    peaks, breaks = [], []
    for sigma in strengths:
        case = aedem.Case.load(a.case)
        case.set("bonds.tensile_strength_mean", sigma)
        case.set("loading.final_strain", 0.008)
        case.set("output.figures", False)
        sim = aedem.Simulation(case, out=os.path.join(a.out, f"{sigma:.3g}"), threads=1, overwrite=True)
        sim.run()
        res = sim.results()
        sim.close()
        stress = res["observables/stress_top/value"]
        peaks.append(float(np.max(stress)))
        breaks.append(len(res.breaks))
        print(f"tensile strength {sigma / 1e6:6.1f} MPa: largest stress {peaks[-1] / 1e6:6.1f} MPa, {breaks[-1]} breaks")
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(np.array(strengths) / 1e6, np.array(peaks) / 1e6, "ko-")
    ax.set_xlabel("mean bond tensile strength (MPa)")
    ax.set_ylabel("largest stress to strain 0.008 (MPa)")
    ax2 = ax.twinx()
    ax2.plot(np.array(strengths) / 1e6, breaks, "rs--")
    ax2.set_ylabel("bond breaks", color="r")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "sweep.png"), dpi=120)
    print(f"figure {os.path.join(a.out, 'sweep.png')}")


if __name__ == "__main__":
    main()
