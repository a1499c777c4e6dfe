#!/usr/bin/python3
"""Calibration: finds values of open case keys that give stated targets. `aedem calibrate` calls this.

Usage: calibrate.py AEDEM_BINARY CASE --vary KEY=LO:HI --target FIELD=VALUE [--vary ... --target ...]
                    [--tolerance REL] [--max-trials N] [--cheap-set key=value ...] [--set key=value ...]
                    [--threads T] [--out DIR] [--verify-seeds N]

Each --vary is paired with the --target of the same position: the key is moved within [LO, HI] to bring the
summary field (tools/summarize.py: modulus_GPa, peak_strain, onset_strain_count, ...) to its target. Method:
Gauss-Seidel sweeps over the pairs; in each, a one-dimensional root search on the pair's relative error, by the
secant through the last two trials, kept inside a bracket once the error has changed sign (Illinois regula
falsi), starting from the two ends of the range. It assumes each field moves monotonically with its key near the
solution; a pair whose error has the same sign at both ends is reported as out of reach. Stops when every target
is within --tolerance (relative, default 0.02) or after --max-trials runs (default 12).

Trials run at the case's settings plus --set and --cheap-set (e.g. --cheap-set platens.top_velocity=0.3: a
cheaper loading rate whose error the accuracy study measured); each trial is printed and written to DIR/trail.csv
(default DIR: out/calibrate_<case name>), with its run under DIR/trials/<n>/. A trial already run with the same
values is reused. With --verify-seeds N the result is checked at the case's own rate (without --cheap-set) over
an ensemble of N seeds (tools/ensemble.py), whose means are compared with the targets in DIR/calibration.md.
"""
import csv
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from summarize import summarize  # noqa: E402


def parse(argv):
    if len(argv) < 2:
        raise SystemExit(__doc__)
    a = {"aedem": argv[0], "case": argv[1], "vary": [], "target": [], "tolerance": 0.02, "max_trials": 12,
         "cheap": [], "sets": [], "threads": 2, "out": None, "verify": 0}
    k = 2
    while k < len(argv):
        key = argv[k]
        if k + 1 >= len(argv):
            raise SystemExit(f"calibrate: '{key}' needs a value")
        value = argv[k + 1]
        if key == "--vary":
            name, _, rng = value.partition("=")
            lo, _, hi = rng.partition(":")
            try:
                lo, hi = float(lo), float(hi)
            except ValueError:
                raise SystemExit(f"calibrate: --vary {value}: give KEY=LO:HI with numbers")
            if not (name and lo < hi):
                raise SystemExit(f"calibrate: --vary {value}: give KEY=LO:HI with LO < HI")
            a["vary"].append((name, lo, hi))
        elif key == "--target":
            name, _, v = value.partition("=")
            try:
                a["target"].append((name, float(v)))
            except ValueError:
                raise SystemExit(f"calibrate: --target {value}: give FIELD=VALUE with a number")
        elif key in ("--tolerance", "--max-trials", "--threads", "--verify-seeds"):
            try:
                number = float(value) if key == "--tolerance" else int(value)
            except ValueError:
                raise SystemExit(f"calibrate: {key} {value} is not a number")
            if number <= 0 and key != "--verify-seeds":
                raise SystemExit(f"calibrate: {key} must be positive")
            a[{"--tolerance": "tolerance", "--max-trials": "max_trials", "--threads": "threads",
               "--verify-seeds": "verify"}[key]] = number
        elif key == "--cheap-set":
            a["cheap"].append(value)
        elif key == "--set":
            a["sets"].append(value)
        elif key == "--out":
            a["out"] = value
        else:
            raise SystemExit(f"calibrate: unknown option '{key}'\n\n{__doc__}")
        k += 2
    if not a["vary"] or len(a["vary"]) != len(a["target"]):
        raise SystemExit("calibrate: give one --target for each --vary (paired by position)")
    if not os.path.isfile(a["case"]):
        raise SystemExit(f"calibrate: no case file '{a['case']}'")
    return a


class Trials:
    def __init__(self, a, out):
        self.a, self.out, self.rows, self.cache = a, out, [], {}

    def run(self, values):
        key = tuple(f"{v:.10g}" for v in values)
        if key in self.cache:
            return self.cache[key]
        if len(self.rows) >= self.a["max_trials"]:
            raise StopIteration
        n = len(self.rows) + 1
        d = os.path.join(self.out, "trials", f"{n:03d}")
        os.makedirs(d, exist_ok=True)
        cmd = [self.a["aedem"], "run", self.a["case"], "--out", d, "--overwrite", "--threads", str(self.a["threads"]),
               "--set", "output.figures=false"]
        for s in self.a["sets"] + self.a["cheap"]:
            cmd += ["--set", s]
        for (name, _, _), v in zip(self.a["vary"], values):
            cmd += ["--set", f"{name}={v:.10g}"]
        with open(d + ".log", "w") as log:
            code = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode
        if code != 0:
            raise SystemExit(f"calibrate: trial {n} failed (exit {code}); see {d}.log")
        s = summarize(os.path.join(d, "results.h5"))
        row = {"trial": n}
        row.update({name: v for (name, _, _), v in zip(self.a["vary"], values)})
        for field, target in self.a["target"]:
            row[field] = s.get(field, float("nan"))
            row[f"error_{field}"] = (row[field] - target) / target
        self.rows.append(row)
        self.cache[key] = row
        print("trial {:3d}: {}  ->  {}".format(
            n, ", ".join(f"{name} = {v:.5g}" for (name, _, _), v in zip(self.a["vary"], values)),
            ", ".join(f"{field} = {row[field]:.5g} ({100 * row['error_' + field]:+.1f} %)"
                      for field, _ in self.a["target"])), flush=True)
        return row


def errors(a, row):
    return [row[f"error_{field}"] for field, _ in a["target"]]


def solve_one(a, trials, values, i):
    """Moves values[i] to zero the i-th error (Illinois regula falsi inside [LO, HI]); None if out of reach."""
    _, lo, hi = a["vary"][i]
    tol = a["tolerance"]
    v = list(values)

    def error_at(x):
        v[i] = x
        return errors(a, trials.run(v))[i]

    x0, e0 = lo, error_at(lo)
    x1, e1 = hi, error_at(hi)
    if not (math.isfinite(e0) and math.isfinite(e1)) or e0 * e1 > 0:
        return None
    for x, e in ((x0, e0), (x1, e1)):
        if abs(e) <= tol:
            return x
    side = 0
    while True:
        x = (x0 * e1 - x1 * e0) / (e1 - e0)
        e = error_at(x)
        if not math.isfinite(e):
            return None
        if abs(e) <= tol:
            return x
        if e * e1 > 0:  # x replaces the HI end; a second time in a row halves the other end's weight
            x1, e1 = x, e
            if side == 1:
                e0 *= 0.5
            side = 1
        else:
            x0, e0 = x, e
            if side == -1:
                e1 *= 0.5
            side = -1


def main(argv):
    a = parse(argv)
    name = os.path.splitext(os.path.basename(a["case"]))[0]
    out = a["out"] or os.path.join("out", f"calibrate_{name}")
    os.makedirs(out, exist_ok=True)
    trials = Trials(a, out)
    values = [0.5 * (lo + hi) for _, lo, hi in a["vary"]]
    status, unreachable = "not converged within --max-trials", []
    try:
        for sweep in range(10):
            unreachable = []
            for i in range(len(values)):
                x = solve_one(a, trials, values, i)
                if x is None:
                    unreachable.append(a["vary"][i][0])
                else:
                    values[i] = x
            if unreachable:
                status = "out of reach within the ranges: " + ", ".join(unreachable)
                break
            final = trials.run(values)
            if all(abs(e) <= a["tolerance"] for e in errors(a, final)):
                status = "converged"
                break
    except StopIteration:
        pass
    with open(os.path.join(out, "trail.csv"), "w", newline="") as f:
        keys = list(trials.rows[0].keys()) if trials.rows else ["trial"]
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(trials.rows)
    best = min(trials.rows, key=lambda r: max(abs(e) for e in errors(a, r))) if trials.rows else None
    result = {"status": status, "case": a["case"], "sets": a["sets"], "cheap_sets": a["cheap"],
              "tolerance": a["tolerance"], "trials": len(trials.rows),
              "values": {n: best[n] for n, _, _ in a["vary"]} if best else {},
              "measured": {fld: best[fld] for fld, _ in a["target"]} if best else {},
              "targets": dict(a["target"])}
    lines = [f"# Calibration of {name}", "", f"status: {status}, {len(trials.rows)} trials "
             f"(settings: {' '.join(a['sets'] + a['cheap']) or 'the case as it is'})", "",
             "| key | value |", "| --- | --- |"]
    lines += [f"| {n} | {v:.5g} |" for n, v in result["values"].items()]
    lines += ["", "| target | wanted | reached |", "| --- | --- | --- |"]
    lines += [f"| {fld} | {t:.5g} | {result['measured'].get(fld, float('nan')):.5g} |" for fld, t in a["target"]]
    if a["verify"] > 0 and best:
        ens_out = os.path.join(out, "verify")
        cmd = [sys.executable, os.path.join(os.path.dirname(os.path.abspath(__file__)), "ensemble.py"), a["aedem"],
               a["case"], "--seeds", str(a["verify"]), "--out", ens_out]
        for s in a["sets"]:
            cmd += ["--set", s]
        for n, v in result["values"].items():
            cmd += ["--set", f"{n}={v:.10g}"]
        print("verifying at the case's own settings:", " ".join(cmd), flush=True)
        if subprocess.run(cmd).returncode != 0:
            raise SystemExit("calibrate: the verification ensemble failed")
        with open(os.path.join(ens_out, "ensemble.json")) as f:
            st = json.load(f)["statistics"]
        lines += ["", f"Verification over {a['verify']} seeds at the case's own settings (mean, 95 % interval):", "",
                  "| target | wanted | mean | interval |", "| --- | --- | --- | --- |"]
        for fld, t in a["target"]:
            s = st.get(fld, {})
            lines.append(f"| {fld} | {t:.5g} | {s.get('mean', float('nan')):.5g} | "
                         f"{s.get('ci_lo', float('nan')):.5g} - {s.get('ci_hi', float('nan')):.5g} |")
        result["verification"] = {fld: st.get(fld) for fld, _ in a["target"]}
    with open(os.path.join(out, "calibration.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(out, "calibration.json"), "w") as f:
        json.dump(result, f, indent=1, sort_keys=True)
    print("\n".join(lines))
    return 0 if status == "converged" else 3


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
