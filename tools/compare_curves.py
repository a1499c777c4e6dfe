#!/usr/bin/python3
"""Several runs' loading curves in one figure: axial stress against the platen strain, against the lateral gauges'
expansion, and the platens' speed ratio over time (the loading observable: +1 at the nominal speed; a Class II run's
servo goes below 0 where it backs off).

Usage: compare_curves.py --out DIR [--title TEXT] NAME=OUT/results.h5 ...

Writes DIR/curves.png. Runs are told apart by name; a name ending in "(Class II)" is drawn dashed, in the colour of
the run of the same name without it, and the expansion axis then spans twice the Class II runs' range.
"""
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot import save, stress_of  # noqa: E402


def curves(path):
    with h5py.File(path, "r") as f:
        o = f["observables"]
        expansion = -0.5 * (o["lateral_strain_x/value"][()] + o["lateral_strain_y/value"][()])
        return (o["strain/value"][()], stress_of(f) / 1e6, expansion, o["strain/time"][()] * 1e3,
                o["loading/value"][()])


def main(argv):
    out, title, runs = None, "", []
    k = 0
    while k < len(argv):
        if argv[k] in ("--out", "--title"):
            out, title = (argv[k + 1], title) if argv[k] == "--out" else (out, argv[k + 1])
            k += 2
            continue
        name, _, path = argv[k].partition("=")
        if not path:
            print(f"compare_curves.py: '{argv[k]}' is not NAME=OUT/results.h5", file=sys.stderr)
            return 2
        runs.append((name, path))
        k += 1
    if not out or not runs:
        print(__doc__, file=sys.stderr)
        return 2
    os.makedirs(out, exist_ok=True)
    fig, axes = plt.subplots(1, 3, figsize=(15.0, 4.6), layout="constrained")
    colours, widest = {}, {}  # the largest expansion of each run
    for name, path in runs:
        strain, stress, expansion, time_ms, speed = curves(path)
        widest[name] = np.nanmax(expansion)
        seed = name.replace("(Class II)", "").strip()
        colour = colours.setdefault(seed, f"C{len(colours)}")
        style = "--" if name.endswith("(Class II)") else "-"
        axes[0].plot(strain, stress, style, color=colour, lw=1.2, label=name)
        axes[1].plot(expansion, stress, style, color=colour, lw=1.2, label=name)
        axes[2].plot(time_ms, speed, style, color=colour, lw=1.0, label=name)
    axes[0].set(xlabel="platen strain", ylabel="axial stress (MPa)")
    # the expansion axis to twice the Class II runs' end (their range), else every run's
    servo = [n for n, _ in runs if n.endswith("(Class II)")] or [n for n, _ in runs]
    reach = max(widest[n] for n in servo) * (2.0 if len(servo) < len(runs) else 1.05)
    axes[1].set(xlabel="lateral expansion (gauges)", ylabel="axial stress (MPa)", xlim=(0, reach))
    axes[2].set(xlabel="time (ms)", ylabel="platen speed / nominal")
    axes[0].legend(fontsize=8)
    if title:
        fig.suptitle(title)
    written = []
    save(fig, out, "curves.png", written)
    print(written[0])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
