#!/usr/bin/python3
"""Side by side: the summary (tools/summarize.py) of several runs, as CSV and Markdown.

Usage: compare_runs.py --out DIR [--title TEXT] [--command TEXT] NAME=OUT/results.h5 ...

Writes DIR/summary.csv (every summary field) and DIR/summary.md (the fields a calibration looks at:
modulus, peak, AE onset, the post-peak figures, breaks, events, b), with the command that made the runs.
"""
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from summarize import summarize  # noqa: E402

COLUMNS = [("modulus_GPa", "E (GPa)", "{:.2f}"), ("tangent_initial_GPa", "tangent 0-0.0015 (GPa)", "{:.1f}"),
           ("tangent_mid_GPa", "tangent 0.004-0.006 (GPa)", "{:.1f}"), ("peak_MPa", "peak (MPa)", "{:.0f}"),
           ("peak_strain", "peak strain", "{:.4f}"), ("onset_strain_count", "onset, number", "{:.4f}"),
           ("onset_strain_energy", "onset, energy", "{:.4f}"),
           ("steepest_drop_over_peak", "largest drop in 0.001 / peak", "{:.2f}"),
           ("stress_0.02_MPa", "stress at 0.02 (MPa)", "{:.1f}"), ("inside_box_fraction", "inside box at end", "{:.3f}"),
           ("breaks", "breaks", "{}"), ("events", "events", "{}"), ("b_lsq", "b LSQ", "{:.2f}"), ("b_mle", "b MLE", "{:.2f}")]


def main(argv):
    out, title, command, runs = None, "runs compared", "", []
    k = 0
    while k < len(argv):
        if argv[k] in ("--out", "--title", "--command"):
            value = argv[k + 1]
            if argv[k] == "--out":
                out = value
            elif argv[k] == "--title":
                title = value
            else:
                command = value
            k += 2
            continue
        name, _, path = argv[k].partition("=")
        runs.append((name, path))
        k += 1
    if not out or not runs:
        print(__doc__)
        return 1
    os.makedirs(out, exist_ok=True)
    rows = [(name, summarize(path)) for name, path in runs]
    keys = sorted({key for _, s in rows for key in s})
    with open(os.path.join(out, "summary.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["variant"] + keys)
        for name, s in rows:
            w.writerow([name] + [s.get(key, "") for key in keys])
    fmt = lambda pattern, v: pattern.format(v) if isinstance(v, (int, float)) else str(v)
    lines = [f"# {title}", ""]
    if command:
        lines += ["Made by:", "", "```sh", command, "```", ""]
    lines += ["| variant | " + " | ".join(c[1] for c in COLUMNS) + " |", "| --- " * (len(COLUMNS) + 1) + "|"]
    for name, s in rows:
        lines.append(f"| {name} | " + " | ".join(fmt(c[2], s.get(c[0], float("nan"))) for c in COLUMNS) + " |")
    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
