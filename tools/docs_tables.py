#!/usr/bin/python3
"""Writes the tables of README.md from committed results, so no number in them is copied by hand.

Usage: docs_tables.py [--check]

- the paper table from cases/results/ji2013_uniaxial/summary.json (tools/summarize.py --json
  on the paper case's results.h5);
- the speed table from bench/results/bench_kernels.json (Google Benchmark medians).
Each table sits between <!-- NAME:begin --> and <!-- NAME:end --> in README.md. With --check
nothing is written and the exit code is 1 if README.md differs from what the results give.
"""
import json
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def paper_table(s):
    pct = lambda x, ref: f"{100 * (x - ref) / ref:+.0f} %"
    rows = [
        ("particles", "3262", f"{s['particles']}, {s['bonds']} bonds ({s['coordination']:.2f} per particle)",
         "generator; pairs touching in the relaxed packing are bonded"),
        ("elastic modulus, linear stage", "9.67 GPa", f"{s['modulus_GPa']:.2f} GPa ({pct(s['modulus_GPa'], 9.67)})",
         "least-squares slope of stress against strain, pre-peak samples at 10-50 % of the peak"),
        ("peak stress", "at strain about 0.015", f"{s['peak_MPa']:.0f} MPa at strain {s['peak_strain']:.4f}",
         "largest stress sample"),
        ("AE onset by number / by energy", "0.012 / 0.012",
         f"{s['onset_strain_count']:.4f} / {s['onset_strain_energy']:.4f}",
         "strain where the cumulative event count (energy) reaches 1 % of its total"),
        ("after the peak", "gradual softening to 0.025, the specimen standing",
         f"stress falls by {100 * s['steepest_drop_over_peak']:.0f} % of the peak within strain 0.001; "
         f"{s['stress_0.02_MPa']:.1f} MPa at 0.02; {100 * s['inside_box_fraction']:.1f} % of the particles "
         f"inside the initial box (+1 diameter) at {s['inside_box_strain']:.3f}",
         "`/observables`, last snapshot"),
        ("AE", "not given", f"{s['breaks']} breaks ({100 * s['tensile_fraction']:.0f} % tensile), {s['events']} events",
         "events: breaks within Lc and Tc, connected"),
        ("b value, high-energy portion", "2.29",
         f"least squares {s['b_lsq']:.2f} (M {s['b_lsq_from']:.1f} to {s['b_lsq_to']:.1f}); maximum likelihood "
         f"{s['b_mle']:.2f} +- {s['b_mle_sigma']:.2f}, Mc {s['mc']:.1f}",
         "eq. 5 magnitudes of each event's largest break energy (the paper's dE_Kmax); one seed (see below)"),
    ]
    out = ["| quantity | paper | aedem | how it is computed |", "| --- | --- | --- | --- |"]
    out += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in rows]
    return "\n".join(out)


def speed_table(bench):
    med = {b["run_name"]: b for b in bench["benchmarks"] if b.get("aggregate_name") == "median"}
    def us(name):
        b = med[name]
        scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[b["time_unit"]]
        return b["real_time"] * scale
    ref = us("paper_step_reference/min_time:2.000/real_time")
    rows = [("reference kernel (the oracle)", 1, ref)]
    for label, name in (("fast kernel, double", "paper_step_fast"), ("fast kernel, mixed precision", "paper_step_fast_mixed")):
        for t in (1, 2):
            rows.append((label, t, us(f"{name}/{t}/min_time:2.000/real_time")))
    out = ["| paper specimen, one step | threads | us per step (median) | vs reference |", "| --- | --- | --- | --- |"]
    out += [f"| {a} | {t} | {v:.0f} | {ref / v:.1f} x |" for a, t, v in rows]
    return "\n".join(out)


def main():
    check = "--check" in sys.argv[1:]
    with open(os.path.join(ROOT, "cases/results/ji2013_uniaxial/summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(ROOT, "bench/results/bench_kernels.json")) as f:
        bench = json.load(f)
    path = os.path.join(ROOT, "README.md")
    with open(path) as f:
        text = f.read()
    new = text
    for name, table in (("paper-table", paper_table(summary)), ("speed-table", speed_table(bench))):
        pattern = re.compile(f"(<!-- {name}:begin -->\n)(?:.*?\n)?(<!-- {name}:end -->)", re.S)
        if not pattern.search(new):
            print(f"README.md has no {name} markers")
            return 1
        new = pattern.sub(lambda m: m.group(1) + table + "\n" + m.group(2), new)
    if check:
        if new != text:
            print("README.md tables differ from the committed results: run /usr/bin/python3 tools/docs_tables.py")
            return 1
        print("README.md tables match the committed results")
        return 0
    with open(path, "w") as f:
        f.write(new)
    return 0


if __name__ == "__main__":
    sys.exit(main())
