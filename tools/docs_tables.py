#!/usr/bin/python3
"""Writes the tables of README.md from committed results, so no number in them is copied by hand.

Usage: docs_tables.py [--check]

- README.md's paper table from cases/results/ji2013_ensemble/ensemble.json (tools/ensemble.py: the paper case
  over seeds), with the targets each figure is held to;
- README.md's speed table from bench/results/bench_kernels.json (Google Benchmark medians);
- docs/calibration.md's tables: the readings (cases/results/ji2013_readings/summary.md), the calibration
  trail (cases/results/ji2013_calibration/calibration.md and trail.csv) and the ensemble
  (cases/results/ji2013_ensemble/ensemble.md), the dashpot fix's one-seed comparison
  (cases/results/ji2013_dashpot_fix/summary.md) and the local-damping comparison after the peak
  (cases/results/ji2013_local_damping/summary.md).
Each table sits between <!-- NAME:begin --> and <!-- NAME:end -->. With --check nothing is written and the
exit code is 1 if a file differs from what the results give.
"""
import csv
import json
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def paper_table(e):
    st, n = e["statistics"], len(e["seeds"])

    def ms(key, fmt="{:.3g}", scale=1.0):
        v = st[key]
        return f"{fmt.format(scale * v['mean'])} +- {fmt.format(scale * v['sd'])}"

    def within(key, ref, rel):
        return "yes" if abs(st[key]["mean"] - ref) <= rel * ref else "no"

    b = st["b_lsq"]
    b_in = "inside" if b["ci_lo"] <= 2.29 <= b["ci_hi"] else ("above" if 2.29 > b["ci_hi"] else "below")
    peak = st["peak_MPa"]["mean"]
    rows = [
        ("elastic modulus, linear stage", "9.67 GPa", ms("modulus_GPa", "{:.2f}") + " GPa",
         f"mean within 5 %: {within('modulus_GPa', 9.67, 0.05)}",
         "least-squares slope of stress against strain, pre-peak samples at 10-50 % of the peak"),
        ("tangent, strain 0-0.0015 / 0.004-0.006", "linear", ms("tangent_initial_GPa", "{:.2f}") + " / " +
         ms("tangent_mid_GPa", "{:.2f}") + " GPa", "", "least-squares slopes over the two strain ranges"),
        ("peak", "strain about 0.015", ms("peak_MPa", "{:.0f}") + " MPa at strain " + ms("peak_strain", "{:.4f}"),
         f"mean peak strain within 10 %: {within('peak_strain', 0.015, 0.10)}", "largest stress sample"),
        ("AE onset by number", "0.012", ms("onset_strain_count", "{:.4f}"),
         f"mean within 10 %: {within('onset_strain_count', 0.012, 0.10)}",
         "strain where the cumulative event count reaches 1 % of its total"),
        ("AE onset by energy", "0.012", ms("onset_strain_energy", "{:.4f}"),
         f"mean within 10 %: {within('onset_strain_energy', 0.012, 0.10)}", "the same on the cumulative AE energy"),
        ("largest stress drop within strain 0.001", "gradual softening", ms("steepest_drop_over_peak", "{:.2f}") +
         " of the peak", f"below one half in every seed: {'yes' if st['steepest_drop_over_peak']['max'] < 0.5 else 'no'}",
         "after the peak"),
        ("stress at strain 0.02 / 0.025", "softening to 0.025", ms("stress_0.02_MPa", "{:.0f}") + " / " +
         ms("stress_0.025_MPa", "{:.0f}") + " MPa",
         f"at 0.02 at least a quarter of the mean peak in every seed: "
         f"{'yes' if st['stress_0.02_MPa']['min'] >= 0.25 * peak else 'no'}", "interpolated"),
        ("particles inside the initial box (+1 diameter) at 0.025", "the specimen standing (Fig. 6f)",
         ms("inside_box_fraction", "{:.3f}"),
         f"at least 0.95 in every seed: {'yes' if st['inside_box_fraction']['min'] >= 0.95 else 'no'}",
         "last snapshot"),
        ("breaks / AE events", "not given", ms("breaks", "{:.0f}") + " / " + ms("events", "{:.0f}"), "",
         "events: breaks within Lc and Tc, connected"),
        ("b value, high-energy portion", "2.29 (least squares)",
         f"least squares {ms('b_lsq', '{:.2f}')}, 95 % interval of the mean {b['ci_lo']:.2f}-{b['ci_hi']:.2f}; "
         f"maximum likelihood {ms('b_mle', '{:.2f}')}", f"2.29 {b_in} the interval",
         "eq. 5 magnitudes of each event's largest break energy (the paper's dE_Kmax)"),
    ]
    out = [f"| quantity | paper | aedem, mean +- sd over {n} seeds | target met | how it is computed |",
           "| --- | --- | --- | --- | --- |"]
    out += [f"| {a} | {p} | {c} | {t} | {d} |" for a, p, c, t, d in rows]
    return "\n".join(out)


def markdown_table(path):
    """The first Markdown table of a committed results file."""
    with open(os.path.join(ROOT, path)) as f:
        lines = [l.rstrip("\n") for l in f]
    table = [l for l in lines if l.startswith("|")]
    first = next(i for i, l in enumerate(lines) if l.startswith("|"))
    block = []
    for l in lines[first:]:
        if not l.startswith("|"):
            break
        block.append(l)
    return "\n".join(block) if table else ""


def calibration_trail():
    d = "cases/results/ji2013_calibration"
    with open(os.path.join(ROOT, d, "trail.csv")) as f:
        rows = list(csv.DictReader(f))
    keys = [k for k in rows[0] if k != "trial"]
    out = ["| trial | " + " | ".join(keys) + " |", "| --- |" + " --- |" * len(keys)]
    for r in rows:
        cells = []
        for k in keys:
            v = float(r[k])
            cells.append(f"{100 * v:+.1f} %" if k.startswith("error_") else f"{v:.4g}")
        out.append(f"| {r['trial']} | " + " | ".join(cells) + " |")
    with open(os.path.join(ROOT, d, "calibration.json")) as f:
        c = json.load(f)
    found = ", ".join(f"{k} = {v:.4g}" for k, v in c["values"].items())
    out += ["", f"Status: {c['status']} after {c['trials']} trials: {found}."]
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


def replace_tables(text, tables):
    for name, table in tables:
        pattern = re.compile(f"(<!-- {name}:begin -->\n)(?:.*?\n)?(<!-- {name}:end -->)", re.S)
        if not pattern.search(text):
            raise SystemExit(f"no {name} markers")
        text = pattern.sub(lambda m: m.group(1) + table + "\n" + m.group(2), text)
    return text


def main():
    check = "--check" in sys.argv[1:]
    with open(os.path.join(ROOT, "cases/results/ji2013_ensemble/ensemble.json")) as f:
        ensemble = json.load(f)
    with open(os.path.join(ROOT, "bench/results/bench_kernels.json")) as f:
        bench = json.load(f)
    files = {
        "README.md": [("paper-table", paper_table(ensemble)), ("speed-table", speed_table(bench))],
        "docs/calibration.md": [("readings-table", markdown_table("cases/results/ji2013_readings/summary.md")),
                                ("calibration-trail", calibration_trail()),
                                ("ensemble-table", markdown_table("cases/results/ji2013_ensemble/ensemble.md")),
                                ("dashpot-fix-table", markdown_table("cases/results/ji2013_dashpot_fix/summary.md")),
                                ("damping-table", markdown_table("cases/results/ji2013_local_damping/summary.md"))],
    }
    differ = []
    for name, tables in files.items():
        path = os.path.join(ROOT, name)
        with open(path) as f:
            text = f.read()
        new = replace_tables(text, tables)
        if new == text:
            continue
        differ.append(name)
        if not check:
            with open(path, "w") as f:
                f.write(new)
    if check:
        if differ:
            print(f"{', '.join(differ)}: tables differ from the committed results: run /usr/bin/python3 tools/docs_tables.py")
            return 1
        print("README.md and docs/calibration.md tables match the committed results")
    return 0


if __name__ == "__main__":
    sys.exit(main())
