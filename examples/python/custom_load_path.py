#!/usr/bin/python3
"""A custom load path: load, hold the platen still, then load again.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/custom_load_path.py [--out out/hold] [--case CASE]

The top platen is stopped at `--hold-strain` for `--hold-steps` steps (the breaks during the hold are counted; the
elastic bonds keep the stress while no bond breaks) and then driven on at its speed
until the case's end; a hold uses steps of the case's own end time, so the case ends at a smaller strain
than it would without the hold. The figure OUT/load_path.png shows the stress and the breaks against time.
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
    ap.add_argument("--out", default="out/hold")
    ap.add_argument("--case", default=SMALL)
    ap.add_argument("--hold-strain", type=float, default=0.003)
    ap.add_argument("--hold-steps", type=int, default=20000)
    a = ap.parse_args()
    case = aedem.Case.load(a.case)
    case.set("loading.final_strain", 0.008)
    case.set("output.figures", False)
    sim = aedem.Simulation(case, out=a.out, threads=1, overwrite=True)
    sim.run(until_strain=a.hold_strain)
    moving = sim.platen_velocity("top")
    sim.set_platen_velocity((0.0, 0.0, 0.0))
    breaks_before = len(sim.breaks)
    sim.run(steps=a.hold_steps)
    print(f"held at strain {sim.strain:.5f} for {a.hold_steps} steps: {len(sim.breaks) - breaks_before} breaks "
          f"during the hold")
    sim.set_platen_velocity(moving)
    sim.run()
    sim.close()
    res = aedem.open(a.out)
    t, stress = res.series("stress_top")
    breaks = res.breaks
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(t * 1e3, stress / 1e6, "k-")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("axial stress (MPa)")
    ax2 = ax.twinx()
    ax2.plot(np.sort(breaks["time"]) * 1e3, np.arange(1, len(breaks) + 1), "r-")
    ax2.set_ylabel("cumulative breaks", color="r")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "load_path.png"), dpi=120)
    print(f"figure {os.path.join(a.out, 'load_path.png')}")


if __name__ == "__main__":
    main()
