#!/usr/bin/python3
"""Writes the tables of README.md from committed results, so no number in them is copied by hand.

Usage: docs_tables.py [--check]

- README.md's paper table from cases/results/ji2013_ensemble/ensemble.json (tools/ensemble.py: the paper case
  over seeds), with the targets each figure is held to;
- README.md's speed table from bench/results/bench_kernels.json (Google Benchmark medians), and its AE-science
  table from cases/results/ji2013_ae_science/ensemble.json (moment tensors, sensors, location over seeds);
- docs/performance.md's tables: part by part (bench/results/bench_phases.json), against the floor (with
  bench_bound.json), scaling (bench_scaling.json), the whole paper run (paper_run.json, bench/paper_run.sh), the
  wait policies (wait_policy_*.json) and LAMMPS on the same specimen (peers_lammps.json, bench/peers/lammps_paper.py);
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
import math
import os
import re
import statistics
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


def medians(bench):
    return {b["run_name"]: b for b in bench["benchmarks"] if b.get("aggregate_name") == "median"}


def rolling_cost_table(bench):
    """The paper step with and without rolling resistance, medians of one interleaved run (bench_rolling.json)."""
    m = medians(bench)
    us = lambda name: m[f"{name}/min_time:2.000/real_time"]["real_time"]
    out = ["| paper specimen, one step (loaded to strain 5e-4) | threads | us per step (median) | with / without |",
           "| --- | --- | --- | --- |"]
    for t in (1, 2):
        on, off = us(f"paper_step_fast/{t}"), us(f"paper_step_fast_without_rolling/{t}")
        out.append(f"| without rolling resistance | {t} | {off:.0f} | |")
        out.append(f"| with rolling resistance (the case as shipped) | {t} | {on:.0f} | {on / off:.3f} |")
    out.append("")
    out.append(f"Medians of 5 repetitions, interleaved, {bench['context']['date'][:10]}, AMD EPYC (AVX-512), "
               "`bench/results/bench_rolling.json`.")
    return "\n".join(out)


def profile_table(profile):
    """A whole paper run's samples by part (bench/results/profile_paper_run.json, bench/profile_summary.py)."""
    out = ["| part | share of the run | what it is | largest symbols |", "| --- | --- | --- | --- |"]
    for p in sorted(profile["parts"], key=lambda p: -p["share"]):
        # template arguments shortened: the kernel's specialisation is named once, below the table
        names = ", ".join(f"`{re.sub(r'<.*>::', '::', s).replace('aedem::', '')}`" for s in p["top_symbols"][:2])
        out.append(f"| {p['part']} | {100 * p['share']:.1f} % | {p['meaning']} | {names} |")
    r, m = profile["run"], profile["machine"]
    out += ["", f"{r['steps']} steps in {r['wall_seconds']:.0f} s ({r['us_per_step']:.0f} us per step under the "
            f"profiler, {r['breaks']} breaks), {m['cpu']} ({'AVX-512' if m['avx512'] else 'AVX2'}), {m['cores']} "
            f"cores, {profile.get('captured', '')}: `{profile['command']}`. The kernel: "
            "`FastKernel<double, bonds, rotation, ContactModel<friction, rolling>, dashpots>`."]
    return "\n".join(out)


def speed_table(bench):
    med = medians(bench)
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
    one = us("paper_step_busy/1/min_time:4.000/real_time")
    for label, arg, threads in (("beside a busy process: fast, double", 1, "1"),
                                ("beside a busy process: fast, double, every step", 2, "2"),
                                ("beside a busy process: fast, double, thread governor", 0, "2 at most")):
        v = us(f"paper_step_busy/{arg}/min_time:4.000/real_time")
        out.append(f"| {label} | {threads} | {v:.0f} | {one / v:.2f} x the 1-thread run |")
    return "\n".join(out) + f"\n\nMedians of {bench['context']['date'][:10]}."


def phase_table(phases):
    """docs/performance.md: the parts of a step at each size, 1 and 2 threads (bench_phases.json)."""
    med = medians(phases)
    out = ["| spheres | bonds | threads | precision | total | pack | bonds | contacts | platens | integrate | wait | other | rebuild check | topology | ns per bond | ns per contact |",
           "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for n in (3, 15, 32, 48, 64, 100):
        for name, label in (("phases_fast", "double"), ("phases_fast_mixed", "mixed")):
            for t in (1, 2):
                b = med.get(f"{name}/{n}/{t}/min_time:1.000/real_time")
                if not b:
                    continue
                c = lambda k: b[k]
                out.append(f"| {c('particles'):,.0f} | {c('bonds'):,.0f} | {t} | {label} | {c('us_total'):,.1f} | {c('us_zero'):,.1f} | "
                           f"{c('us_bonds'):,.1f} | {c('us_contacts'):,.1f} | {c('us_platens'):,.1f} | {c('us_integrate'):,.1f} | "
                           f"{c('us_wait'):,.1f} | {c('us_other'):,.1f} | {c('us_rebuild'):,.1f} | {c('us_topology'):,.1f} | "
                           f"{c('ns_per_bond'):.1f} | {c('ns_per_contact'):.1f} |".replace(",", " "))
    return "\n".join(out)


def scaling_table(scaling):
    """docs/performance.md: whole steps from the paper's size to 10^6 spheres (bench_scaling.json)."""
    med = medians(scaling)
    def ms(name):
        b = med.get(name)
        if not b:
            return None, None
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0}[b["time_unit"]]
        return b["real_time"] * scale, b
    out = ["| spheres | bonds | fast, 1 thread (ms/step) | fast, 2 threads | 2 vs 1 | reference, 1 thread | fast (2 threads) vs reference | ns per bond-step (2 threads) |",
           "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for n in (3, 15, 32, 48, 64, 100):
        one, b = ms(f"lattice_step_fast/{n}/1/min_time:1.000/real_time")
        two, _ = ms(f"lattice_step_fast/{n}/2/min_time:1.000/real_time")
        ref, _ = ms(f"lattice_step_reference/{n}/min_time:1.000/real_time")
        if one is None or two is None:
            continue
        refs = f"{ref:.3g}" if ref else "(not run)"
        vs = f"{ref / two:.1f} x" if ref else ""
        out.append(f"| {b['particles']:,.0f} | {b['bonds']:,.0f} | {one:.3g} | {two:.3g} | {one / two:.2f} x | {refs} | {vs} | "
                   f"{1e6 * two / b['bonds']:.0f} |".replace(",", " "))
    return "\n".join(out)


def paper_run_table(run):
    """docs/performance.md: the whole paper run, timed by itself (bench/paper_run.sh)."""
    out = ["| precision | threads (at most) | wall time (s) | us per step | steps | threads used |", "| --- | --- | --- | --- | --- | --- |"]
    for r in run["runs"]:
        out.append(f"| {r['precision']} | {r['threads']} | {r['wall_seconds']:.0f} | {r['us_per_step']:.0f} | {r['steps']} | {r['threads_used']} |")
    out.append("")
    cpu = run.get("cpu")
    where = f" on {cpu['model']} ({'AVX-512' if cpu['avx512'] else 'AVX2, no AVX-512'})" if cpu else ""
    out.append(f"Measured {run['date'][:10]} with {run['version']}{where}.")
    return "\n".join(out)


def wait_table():
    """docs/performance.md: libgomp's wait policy, quiet and busy (bench/wait_policy.sh)."""
    rows = []
    for name, label in (("default", "default (spin, then sleep)"), ("passive", "OMP_WAIT_POLICY=passive"),
                        ("spincount", "GOMP_SPINCOUNT=10000")):
        with open(os.path.join(ROOT, f"bench/results/wait_policy_{name}.json")) as f:
            med = medians(json.load(f))
        v = lambda n: med[n]["real_time"]
        rows.append(f"| {label} | {v('paper_step_fast/1/min_time:2.000/real_time'):.0f} | {v('paper_step_fast/2/min_time:2.000/real_time'):.0f} | "
                    f"{v('paper_step_busy/1/min_time:4.000/real_time'):.0f} | {v('paper_step_busy/2/min_time:4.000/real_time'):.0f} | "
                    f"{v('paper_step_busy/0/min_time:4.000/real_time'):.0f} |")
    head = ["| wait policy | quiet, 1 thread | quiet, 2 threads | busy, 1 thread | busy, 2 threads every step | busy, governor (2 at most) |",
            "| --- | --- | --- | --- | --- | --- |"]
    return "\n".join(head + rows)


def grouped(n):
    """12345 -> '12 345', as the tables write counts."""
    return f"{n:,}".replace(",", " ")


def peers_table(peers):
    """docs/performance.md: LAMMPS' simpler model and aedem on the paper specimen (bench/peers/lammps_paper.py)."""
    l = peers["lammps_harmonic_gran_hooke_1_rank_at_rest"]
    a = peers["aedem_full_model_1_thread_at_rest_whole_run_loop"]
    k = peers["aedem_full_model_1_thread_loaded_kernel_only"]
    out = ["| code, model, state | us per step | LAMMPS / aedem |", "| --- | --- | --- |",
           f"| {l['version']}: harmonic bonds + gran/hooke, 1 rank, specimen at rest | {l['us_per_step']:.0f} | |",
           f"| aedem, full model, 1 thread, the paper run's first {a['steps']} steps (AE recorders on) | {a['us_per_step']:.0f} | "
           f"{peers['lammps_over_aedem_at_rest']:.2f} |",
           f"| aedem kernel alone, loaded specimen, double | {k['double_us_per_step']:.0f} | {peers['lammps_over_aedem_loaded_double']:.2f} |",
           f"| aedem kernel alone, loaded specimen, mixed | {k['mixed_us_per_step']:.0f} | {peers['lammps_over_aedem_loaded_mixed']:.2f} |"]
    floor = peers.get("aedem_laws_alone_1_thread_loaded")
    if floor:
        for name in ("double", "mixed"):
            out.append(f"| aedem's laws alone, {name}: the bond law on every bond ({floor[name + '_ns_per_bond']:.1f} ns) "
                       f"and the contact law on every touching pair ({floor[name + '_ns_per_contact']:.1f} ns), data in L1 "
                       f"| {floor[name + '_us_per_step']:.0f} | {peers['lammps_over_aedem_laws_alone_' + name]:.2f} |")
    tail = f"\n\n{peers['spheres']} spheres, {peers['bonds']} bonds."
    if "large" in peers:
        g = peers["large"]
        lg, ag = g["lammps_harmonic_gran_hooke_1_rank_at_rest"], g["aedem_full_model_1_thread_at_rest_whole_run_loop"]
        out += [f"| {grouped(g['spheres'])} spheres, {grouped(g['bonds'])} bonds: LAMMPS, harmonic + gran/hooke, 1 rank, "
                f"at rest | {lg['us_per_step']:.0f} | |",
                f"| {grouped(g['spheres'])} spheres: aedem, full model, 1 thread, the same run loop, {ag['steps']} steps | "
                f"{ag['us_per_step']:.0f} | {g['lammps_over_aedem_at_rest']:.2f} |"]
        where = ""
        if "cpu" in peers:
            where = f" on {peers['cpu']['model']} ({'AVX-512' if peers['cpu']['avx512'] else 'AVX2, no AVX-512'})"
        tail = (f"\n\nThe paper specimen: {peers['spheres']} spheres, {peers['bonds']} bonds; the large one: the paper's "
                f"grains in its box scaled up. Measured {peers['date'][:10]} with {peers['version']}{where}.")
    if floor:
        half = 0.5 * peers["lammps_harmonic_gran_hooke_1_rank_at_rest"]["us_per_step"]
        fastest = min(floor["double_us_per_step"], floor["mixed_us_per_step"])
        verdict = ("beyond this CPU for aedem's model even if its step were nothing but its laws' arithmetic"
                   if fastest > half else "within the reach of aedem's laws' arithmetic on this CPU")
        tail += (f" A 2 x lead over LAMMPS' model on the paper specimen means {half:.0f} us per step; aedem's laws "
                 f"alone take {floor['double_us_per_step']:.0f} (double) and {floor['mixed_us_per_step']:.0f} us "
                 f"(mixed): such a lead is {verdict}.")
    cores = peers.get("on_1_and_2_cores")
    if cores:
        n = len(cores["rounds"])
        tail += ("\n\nOn 1 and 2 cores, in the same run: LAMMPS on 1 and 2 MPI ranks and aedem on 1 and 2 threads, "
                 f"alternated in {n} rounds (each round 1 core, then 2), medians of the rounds (us per step):\n\n"
                 "| cores | LAMMPS, harmonic + gran/hooke, at rest | aedem, full model, the paper run's first "
                 f"{a['steps']} steps | LAMMPS / aedem | aedem kernel alone, loaded specimen, double | "
                 "LAMMPS / aedem kernel |\n| --- | --- | --- | --- | --- | --- |\n")
        rows = []
        for c in (1, 2):
            lm, st, kn = cores[f"lammps_{c}_median"], cores[f"aedem_start_{c}_median"], cores[f"aedem_kernel_{c}_median"]
            rows.append(f"| {c} | {lm:.0f} | {st:.0f} | {lm / st:.2f} | {kn:.0f} | {lm / kn:.2f} |")
        spread = {c: (min(r[f"aedem_start_{c}"] for r in cores["rounds"]),
                      max(r[f"aedem_start_{c}"] for r in cores["rounds"])) for c in (1, 2)}
        tail += "\n".join(rows) + (
            f"\n\nThe rounds' range, aedem's run loop: {spread[1][0]:.0f}-{spread[1][1]:.0f} us on 1 thread, "
            f"{spread[2][0]:.0f}-{spread[2][1]:.0f} us on 2; 2 threads over 1: aedem "
            f"{cores['aedem_start_1_median'] / cores['aedem_start_2_median']:.2f} x, LAMMPS "
            f"{cores['lammps_1_median'] / cores['lammps_2_median']:.2f} x.")
    return "\n".join(out) + tail


def readme_peers_table(peers):
    """README.md: LAMMPS' simpler model against aedem's kernel and its laws alone (bench/peers/lammps_paper.py), on 1
    and 2 cores (medians of the alternated rounds) where the run has them."""
    l = peers["lammps_harmonic_gran_hooke_1_rank_at_rest"]
    k = peers["aedem_full_model_1_thread_loaded_kernel_only"]
    floor = peers["aedem_laws_alone_1_thread_loaded"]
    cores = peers.get("on_1_and_2_cores")
    l1 = cores["lammps_1_median"] if cores else l["us_per_step"]
    k1 = cores["aedem_kernel_1_median"] if cores else k["double_us_per_step"]
    half = 0.5 * l1
    two = cores is not None
    head = ("| paper specimen | 1 core: us per step | LAMMPS / this | 2 cores | LAMMPS / this |" if two else
            "| paper specimen, 1 core | us per step | LAMMPS / this |")
    out = [head, "| --- | --- | --- |" + (" --- | --- |" if two else "")]

    def row(name, v1, ratio1, v2=None, ratio2=None):
        r = f"| {name} | {v1:.0f} |" + (f" {ratio1} |" if ratio1 else " |")
        if two:
            r += (f" {v2:.0f} |" + (f" {ratio2} |" if ratio2 else " |")) if v2 is not None else " | |"
        return r
    out.append(row("LAMMPS: harmonic bonds (central springs) + gran/hooke contacts", l1, "",
                   cores["lammps_2_median"] if two else None, ""))
    out.append(row("aedem: full model (parallel bonds with moments and damage, frictional contacts), double", k1,
                   f"{l1 / k1:.2f}", cores["aedem_kernel_2_median"] if two else None,
                   f"{cores['lammps_2_median'] / cores['aedem_kernel_2_median']:.2f}" if two else None))
    out.append(row("aedem: full model, mixed precision", k["mixed_us_per_step"], f"{l1 / k['mixed_us_per_step']:.2f}"))
    out.append(row("aedem's laws alone (their arithmetic on data in L1, no overhead), double",
                   floor["double_us_per_step"], f"{l1 / floor['double_us_per_step']:.2f}"))
    out.append(row("aedem's laws alone, mixed precision", floor["mixed_us_per_step"],
                   f"{l1 / floor['mixed_us_per_step']:.2f}"))
    cpu = peers.get("cpu", {})
    verdict = ("more than half of LAMMPS' step: a 2 x lead over LAMMPS' simpler model is beyond aedem's model on "
               "this CPU" if min(floor["double_us_per_step"], floor["mixed_us_per_step"]) > half else
               "less than half of LAMMPS' step")
    rounds = f", medians of {len(cores['rounds'])} alternated rounds" if two else ""
    return ("\n".join(out) + f"\n\nMeasured {peers['date'][:10]} with {peers['version']} on {cpu.get('model', '?')} "
            f"({'AVX-512' if cpu.get('avx512') else 'AVX2'}){rounds}. The laws alone take {verdict}.")


def comm_model_table(model):
    """docs/performance.md: bytes and messages per rank per step across ranks, and projected scaling (tools/comm_model.py)."""
    nets = list(model["inputs"]["interconnects"])
    short = {n: n.split(" (")[0] for n in nets}
    by = {(r["interconnect"], r["spheres"], r["ranks"]): r for r in model["strong"]}
    out = ["| spheres | ranks | spheres per rank (most) | ghosts held (most) | partners (most) | kB sent per step | "
           + " | ".join(f"strong efficiency, {short[n]}" for n in nets) + " |",
           "| --- | --- | --- | --- | --- | --- | " + " | ".join("---" for _ in nets) + " |"]
    sizes = sorted({r["spheres"] for r in model["strong"]})
    for n in sizes:
        if n < 10**6 * 0.9:
            continue
        for p in (2, 8, 64, 512, 1024):
            rows = [by.get((net, n, p)) for net in nets]
            if rows[0] is None:
                continue
            r = rows[0]
            out.append(f"| {grouped(n)} | {p} | {grouped(r['owned_max'])} | {grouped(r['ghosts_held_max'])} | "
                       f"{r['messages'] // 2} | {r['bytes'] / 1e3:.0f} | "
                       + " | ".join(f"{x['efficiency']:.2f}" for x in rows) + " |")
    weak = {(r["interconnect"], r["spheres_per_rank"], r["ranks"]): r for r in model["weak"]}
    out += ["", "| spheres per rank | ranks | " + " | ".join(f"weak efficiency, {short[n]}" for n in nets) + " |",
            "| --- | --- | " + " | ".join("---" for _ in nets) + " |"]
    for per in sorted({r["spheres_per_rank"] for r in model["weak"]}):
        for p in (8, 64, 1024):
            rows = [weak[(net, per, p)] for net in nets]
            out.append(f"| {grouped(per)} | {p} | " + " | ".join(f"{x['efficiency']:.2f}" for x in rows) + " |")
    return "\n".join(out) + (f"\n\nCompute: the lattice step measured on one 2-core node on "
                              f"{model['inputs']['node_steps_date'][:10]}; halo {model['inputs']['halo_m'] * 1e3:.2f} mm.")


def readme_mpi_table(scaling, model):
    """README.md: measured steps on 1, 2 and 4 ranks, and the projected scaling from the communication model."""
    ctx = scaling["context"]
    out = ["| one step, 1 thread per rank | 1 rank (fast kernel) | 2 ranks | 4 ranks (oversubscribed) |",
           "| --- | --- | --- | --- |"]
    for c, m in ((c, c["us_per_step_median"]) for c in scaling["cases"]):
        unit, f = ("ms", 1e-3) if m["fast_1"] > 5000 else ("us", 1.0)
        out.append(f"| {c['name']} | {m['fast_1'] * f:.3g} {unit} | {m['split_2'] * f:.3g} {unit} "
                   f"({m['fast_1'] / m['split_2']:.2f} x) | {m['split_4'] * f:.3g} {unit} ({m['fast_1'] / m['split_4']:.2f} x) |")
    strong = {(r["interconnect"], r["spheres"], r["ranks"]): r["efficiency"] for r in model["strong"]}
    weak = {(r["interconnect"], r["spheres_per_rank"], r["ranks"]): r["efficiency"] for r in model["weak"]}
    nets = list(model["inputs"]["interconnects"])
    big = max(r["spheres"] for r in model["strong"])
    e_strong = " / ".join(f"{strong[(n, big, 1024)]:.2f}" for n in nets)
    e_weak = " / ".join(f"{weak[(n, 100000, 1024)]:.2f}" for n in nets)
    names = " / ".join(n.split(" (")[0] for n in nets)
    return ("\n".join(out) + f"\n\nMedians of {ctx['rounds']} alternated rounds in one `mpirun -np {ctx['world_ranks']}` "
            f"job on {ctx['cpu']} ({ctx['cores']} cores; `bench/run_mpi_scaling.sh`). Projected by the communication "
            f"model (`docs/performance.md`: counted ghosts and partners of real decompositions, the measured node "
            f"step, no overlap of communication and computation, {names}): {grouped(big)} spheres on 1024 ranks "
            f"{e_strong} strong-scaling efficiency; 10^5 spheres per rank on 1024 ranks {e_weak} weak.")


def mpi_table(scaling):
    """docs/performance.md: the steps on 1, 2 and 4 ranks part by part, with what each rank holds."""
    out = ["| specimen | ranks | fast kernel | distributed kernel | speed-up over the fast kernel | "
           "+ rank 0's gather after every step | owned (most) | ghosts (most) |",
           "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for c, m in ((c, c["us_per_step_median"]) for c in scaling["cases"]):
        for n in (1, 2, 4):
            held = c["held_most"].get(str(n), {})
            fast = f"{m['fast_1']:.0f}" if n == 1 else ""
            out.append(f"| {c['name']} | {n} | {fast} | {m[f'split_{n}']:.0f} | {m['fast_1'] / m[f'split_{n}']:.2f} x | "
                       f"{m[f'mirrored_{n}']:.0f} | {grouped(held.get('owned', 0))} | {grouped(held.get('ghosts', 0))} |")
    return "\n".join(out) + (f"\n\nus per step, medians of {scaling['context']['rounds']} rounds alternated in one job; "
                              f"halo {scaling['cases'][0]['halo_m'] * 1e3:.2f} mm (paper specimen), "
                              f"{scaling['cases'][-1]['halo_m'] * 1e3:.2f} mm (lattice).")


def peers_yade_table(peers):
    """docs/performance.md: Yade's JCFpm and aedem on the paper specimen (bench/peers/yade_paper.py)."""
    y = peers["yade_jcfpm_1_thread_at_rest"]
    a = peers["aedem_full_model_1_thread_at_rest_whole_run_loop"]
    k = peers["aedem_full_model_1_thread_loaded_kernel_only"]
    ns = peers["ns_per_bond_step"]
    out = ["| code, model, state | us per step | ns per bond-step | Yade / aedem |", "| --- | --- | --- | --- |",
           f"| {y['version']}: JCFpm, 1 thread, specimen at rest | {y['us_per_step']:.0f} | {ns['yade']:.0f} | |",
           f"| aedem, full model, 1 thread, the paper run's first {a['steps']} steps (AE recorders on) | "
           f"{a['us_per_step']:.0f} | {ns['aedem_at_rest']:.0f} | {peers['yade_over_aedem_at_rest']:.1f} |",
           f"| aedem kernel alone, loaded specimen, double | {k['double_us_per_step']:.0f} | | "
           f"{peers['yade_over_aedem_loaded_double']:.1f} |",
           f"| aedem kernel alone, loaded specimen, mixed | {k['mixed_us_per_step']:.0f} | | "
           f"{peers['yade_over_aedem_loaded_mixed']:.1f} |"]
    tail = (f"\n\n{peers['spheres']} spheres, {peers['bonds']} bonds (Yade holds the same "
            f"{y['cohesive_bonds']} as cohesive interactions).")
    if "large" in peers:
        g = peers["large"]
        yg, ag, ng = g["yade_jcfpm_1_thread_at_rest"], g["aedem_full_model_1_thread_at_rest_whole_run_loop"], g["ns_per_bond_step"]
        out += [f"| {grouped(g['spheres'])} spheres, {grouped(g['bonds'])} bonds: Yade, JCFpm, 1 thread, at rest | "
                f"{yg['us_per_step']:.0f} | {ng['yade']:.0f} | |",
                f"| {grouped(g['spheres'])} spheres: aedem, full model, 1 thread, the same run loop, {ag['steps']} steps | "
                f"{ag['us_per_step']:.0f} | {ng['aedem_at_rest']:.0f} | {g['yade_over_aedem_at_rest']:.1f} |"]
        tail = (f"\n\nThe paper specimen: {peers['spheres']} spheres, {peers['bonds']} bonds (Yade holds the same "
                f"{y['cohesive_bonds']} as cohesive interactions); the large one: the paper's grains in its box scaled "
                f"up ({grouped(yg['cohesive_bonds'])} cohesive in Yade). Measured {peers['date'][:10]} with {peers['version']}.")
    return "\n".join(out) + tail


def recorder_table(costs):
    """docs/performance.md: what each AE recorder costs (bench/recorder_costs.sh)."""
    runs = {}
    for r in costs["runs"]:
        runs.setdefault(r["config"], []).append(r)
    median = lambda rs: statistics.median(r["us_per_step"] for r in rs)
    base = median(runs["none"])
    labels = (("none", "none"), ("energy_budget", "energy budget (losses summed every step)"),
              ("sensors_20", "20 virtual sensors (every 10 steps)"),
              ("kinetic_magnitude", "kinetic magnitude (watches around each break)"),
              ("dynamic_moments", "dynamic moment tensors (sources around each break)"),
              ("all", "all four (the paper case)"))
    out = ["| recorders on | us per step (median) | over none | runs (us per step) | breaks |",
           "| --- | --- | --- | --- | --- |"]
    for key, label in labels:
        if key not in runs:  # measured before that recorder existed
            continue
        rs = runs[key]
        m = median(rs)
        over = "" if key == "none" else f"{m - base:+.0f} us ({100 * (m - base) / base:+.1f} %)"
        each = ", ".join(f"{r['us_per_step']:.0f}" for r in rs)
        breaks = ", ".join(sorted({str(r["breaks"]) for r in rs}))
        out.append(f"| {label} | {m:.0f} | {over} | {each} | {breaks} |")
    return "\n".join(out) + f"\n\nMeasured {costs['date'][:10]} with {costs['version']} on {costs['cpu']}."


PRECISION_METRICS = (("modulus_GPa", "modulus (GPa)", 3), ("peak_MPa", "peak stress (MPa)", 2),
                     ("peak_strain", "peak strain", 5), ("first_break_strain", "first break strain", 5),
                     ("breaks", "breaks", 0), ("events", "AE events", 0), ("b_mle", "b (MLE)", 2),
                     ("b_lsq", "b (least squares)", 2), ("onset_strain_count", "AE onset strain (count)", 5),
                     ("stress_0.02_MPa", "stress at strain 0.02 (MPa)", 2),
                     ("energy_residual_over_work", "energy residual / platen work", 6))


def precision_table(double, mixed):
    """docs/accuracy.md: double against mixed precision over the same seeds (two `aedem ensemble` runs)."""
    out = ["| quantity | double: mean +- sd | mixed: mean +- sd | mixed - double | over its standard error |",
           "| --- | --- | --- | --- | --- |"]
    beyond = []
    for key, label, digits in PRECISION_METRICS:
        a, b = double["statistics"][key], mixed["statistics"][key]
        se = math.sqrt(a["sd"] ** 2 / a["n"] + b["sd"] ** 2 / b["n"])
        diff = b["mean"] - a["mean"]
        z = diff / se if se > 0 else (0.0 if diff == 0 else math.inf)
        if abs(z) > 2:
            beyond.append(label)
        f = lambda v: f"{v:.{digits}f}"
        out.append(f"| {label} | {f(a['mean'])} +- {f(a['sd'])} | {f(b['mean'])} +- {f(b['sd'])} | {diff:+.{digits + 1}f} | {z:+.2f} |")
    n = double["statistics"]["breaks"]["n"]
    verdict = ("every difference within 2 standard errors" if not beyond else
               "beyond 2 standard errors: " + ", ".join(beyond))
    return "\n".join(out) + f"\n\n{n} seeds each ({double['command']}; the same with mixed precision): {verdict}."


def floor_table(phases, bound):
    """docs/performance.md: the paper-size step part by part against its floor (one thread)."""
    med, lim = medians(phases), medians(bound)
    out = ["| part (3 375 spheres, 1 thread) | precision | us per step | floor (us) | x floor | the floor |",
           "| --- | --- | --- | --- | --- | --- |"]
    for name, real, label in (("phases_fast", "double", "double"), ("phases_fast_mixed", "float", "mixed")):
        b = med[f"{name}/15/1/min_time:1.000/real_time"]
        bond_ns = lim[f"bond_law_l1<{real}>/min_time:1.000"]["ns_per_bond"] * 1e9
        contact_ns = lim[f"contact_law_l1<{real}>/min_time:1.000"]["ns_per_contact"] * 1e9
        bonds_floor = bond_ns * b["bonds"] * 1e-3
        contacts_floor = contact_ns * b["contacts"] * 1e-3
        rest = b["us_total"] - b["us_bonds"] - b["us_contacts"]
        rows = [("bond loop", b["us_bonds"], bonds_floor,
                 f"bond law alone in L1, {bond_ns:.1f} ns per bond x {b['bonds']:.0f} bonds"),
                ("contact loop", b["us_contacts"], contacts_floor,
                 f"contact law alone in L1, {contact_ns:.1f} ns per touching pair x {b['contacts']:.0f}"),
                ("the rest (pack, integrate, rebuild check, topology, platens)", rest, None,
                 "no arithmetic floor measured: streams over the particles"),
                ("whole step", b["us_total"], None, "")]
        for part, v, f, why in rows:
            fs = f"{f:.0f}" if f else ""
            xs = f"{v / f:.1f} x" if f else ""
            out.append(f"| {part} | {label} | {v:.0f} | {fs} | {xs} | {why} |")
    return "\n".join(out) + (f"\n\nThe step measured {phases['context']['date'][:10]}, the floors "
                              f"{bound['context']['date'][:10]}, on the same machine.")


def ae_science_table(e):
    """The paper case's AE science over seeds: moment magnitudes, source types, detection, location."""
    st, n = e["statistics"], len(e["seeds"])

    def ms(key, fmt="{:.2f}", scale=1.0):
        v = st[key]
        return f"{fmt.format(scale * v['mean'])} +- {fmt.format(scale * v['sd'])}"

    pct = lambda key: ms(key, "{:.0f}", 100.0)
    dynamic = st.get("source_closing_fraction_static", {}).get("n", 0) > 0

    def interval(key):
        v = st[key]
        return f"{v['mean']:.2f} (95 % interval {v['ci_lo']:.2f} - {v['ci_hi']:.2f})"

    reading = ("the dynamic tensor (Hazzard & Young: the force changes its broken bonds' particles exert on their "
               "surroundings)" if dynamic else "the static tensor (the force dipoles its breaks release)")
    rows = [
        ("Mw, smallest / median / largest", f"{ms('mw_min')} / {ms('mw_median')} / {ms('mw_max')}",
         f"Hanks-Kanamori from each event's moment tensor, {reading}"),
        ("b of Mw (maximum likelihood), Mc", f"{interval('b_mle_mw')}, Mc {ms('mc_mw')}",
         "the b rules of the energy magnitudes, on Mw"),
        ("source type: tensile / shear / mixed / closing (% of events)",
         f"{pct('source_tensile_fraction')} / {pct('source_shear_fraction')} / {pct('source_mixed_fraction')} / "
         f"{pct('source_closing_fraction')}",
         "Vavrycuk decomposition, Ohtsu's DC 40 / 60 % thresholds"),
    ]
    if dynamic:
        rows.append(("static tensors: tensile / closing (% of events), median Mw",
                     f"{pct('source_tensile_fraction_static')} / {pct('source_closing_fraction_static')}, "
                     f"{ms('mw_static_median')}", "the force dipoles the breaks release, same events"))
        rows.append(("closing among single-break events / breaks of a bond in compression (%)",
                     f"{pct('closing_fraction_single_break')} / {pct('compressed_break_fraction')}",
                     "a bond that breaks (by its bending stress) while its normal force is compressive releases "
                     "an implosive dipole"))
    rows += [
        ("events detected by 1 / 4 / 20 sensors (%)",
         f"{pct('detection_1')} / {pct('detection_4')} / {pct('detection_20')}",
         "picks on each transducer face's normal acceleration, matched to events"),
        ("the same, picking on the sensors' kinetic energy (%)",
         f"{pct('detection_1_kinetic_energy')} / - / {pct('detection_20_kinetic_energy')}", "the former picker, same runs"),
        ("picks matched to an event (%)", pct("matched_pick_fraction"), "the rest fall outside every event's travel-time window"),
        ("events alone in time / located inside the specimen", f"{ms('isolated_events', '{:.0f}')} / "
         f"{ms('located', '{:.0f}')}", "6 picks or more: moveout association on a grid, then Geiger's method"),
        ("location error, median / 90th percentile (mm)",
         f"{ms('location_error_median_mm', '{:.0f}')} / {ms('location_error_p90_mm', '{:.0f}')}",
         "distance to the event's break centroid, events located inside the specimen (a 100 mm cube)"),
    ]
    out = [f"| quantity | aedem, mean +- sd over {n} seeds | how |", "| --- | --- | --- |"]
    out += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    out.append("")
    out.append(f"Seeds {e['seeds'][0]}-{e['seeds'][-1]}, made with `{e['command']}`.")
    return "\n".join(out)


def magnitude_readings_table(e):
    """Each magnitude reading's b over the seeds, least squares and maximum likelihood under the same rules."""
    st, n = e["statistics"], len(e["seeds"])

    def cell(key, fmt="{:.2f}"):
        v = st.get(key)
        if not v or v.get("n", 0) == 0:
            return "-"
        return f"{fmt.format(v['mean'])} ({fmt.format(v['ci_lo'])} - {fmt.format(v['ci_hi'])})"

    out = [f"| reading | b, least squares (95 % interval, {n} seeds) | its fit, M from / to | b, maximum likelihood | "
           "Mc |", "| --- | --- | --- | --- | --- |"]
    for key, name in (("largest_break", "largest single-break strain energy (the paper case's)"),
                      ("event_sum", "event-summed strain energy"), ("kinetic", "Hazzard & Young kinetic energy"),
                      ("moment", "moment magnitude Mw (dynamic tensor)")):
        frm, to = st.get(f"lsq_from_{key}"), st.get(f"lsq_to_{key}")
        fit = f"{frm['mean']:.2f} / {to['mean']:.2f}" if frm and to and frm.get("n") else "-"
        out.append(f"| {name} | {cell('b_lsq_' + key)} | {fit} | {cell('b_mle_' + key)} | {cell('mc_' + key)} |")
    return "\n".join(out)


def ae_location_table(paper, waves):
    """Location of the AE events and of the bonds' softening onsets: the paper case and the wave-run case, each over
    its seeds (mean, with the 95 % interval of the mean)."""
    def cell(st, key, fmt="{:.0f}", scale=1.0):
        v = st.get(key)
        if not v or v.get("n", 0) == 0:
            return "-"
        return (f"{fmt.format(scale * v['mean'])} ({fmt.format(scale * v['ci_lo'])} - "
                f"{fmt.format(scale * v['ci_hi'])})")

    out = ["| run | sources | alone in time | located inside (%) | error median (mm) | error 90 % (mm) | Vp of "
           "location / of the static modulus (m/s) |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for name, e in (("the paper case (local damping 0.1, 0.03 m/s, 20 sensors, to strain 0.025)", paper),
                    ("the wave-run case (no local damping, 0.01 m/s, 40 sensors, to strain 0.018)", waves)):
        st, n = e["statistics"], len(e["seeds"])
        speeds = f"{cell(st, 'p_wave_speed')} / {cell(st, 'p_wave_speed_modulus')}"
        out.append(f"| {name}, {n} seeds | AE events | {cell(st, 'isolated_events')} | "
                   f"{cell(st, 'located_fraction', scale=100.0)} | {cell(st, 'location_error_median_mm')} | "
                   f"{cell(st, 'location_error_p90_mm')} | {speeds} |")
        out.append(f"| | softening onsets | {cell(st, 'onsets_isolated')} | "
                   f"{cell(st, 'onsets_located_fraction', scale=100.0)} | {cell(st, 'onset_error_median_mm')} | "
                   f"{cell(st, 'onset_error_p90_mm')} | |")
    return "\n".join(out)


def class_ii_table(constant, servo):
    """The paper case over seeds at the constant platen rate and under Class II control (each at its own end)."""
    def cell(e, key, f):
        if key in e["statistics"]:
            v = e["statistics"][key]
            return f"{f.format(v['mean'])} +- {f.format(v['sd'])}"
        values = [r[key] for r in e["runs"] if key in r and r[key] == r[key]]
        mean = sum(values) / len(values)
        sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (len(values) - 1)) if len(values) > 1 else float("nan")
        return f"{f.format(mean)} +- {f.format(sd)}"
    rows = [("peak stress (MPa)", "peak_MPa", "{:.0f}"), ("peak strain", "peak_strain", "{:.4f}"),
            ("AE onset by number", "onset_strain_count", "{:.4f}"),
            ("AE onset by energy", "onset_strain_energy", "{:.4f}"),
            ("largest drop within strain 0.001 / peak", "steepest_drop_over_peak", "{:.2f}"),
            ("breaks", "breaks", "{:.0f}"), ("AE events", "events", "{:.0f}"), ("b, maximum likelihood", "b_mle", "{:.2f}")]
    out = [f"| figure | constant rate, {len(constant['seeds'])} seeds | Class II, {len(servo['seeds'])} seeds |",
           "| --- | --- | --- |"]
    for label, key, f in rows:
        out.append(f"| {label} | {cell(constant, key, f)} | {cell(servo, key, f)} |")
    return "\n".join(out)


def rock_table(triaxial, tension, brazilian, core):
    """The paper's rock in the standard tests: strengths, elastic constants, envelope, b against confinement."""
    per = {round(p["pressure_MPa"]): p for p in triaxial["per_pressure"]}
    env, ts = triaxial["envelope"], tension["statistics"]
    ms = lambda v, f="{:.3g}": f"{f.format(v['mean'])} +- {f.format(v['sd'])}"
    ucs, t = per[0]["peak_axial_MPa"], ts["peak_MPa"]
    ratio = ucs["mean"] / t["mean"]
    ratio_sd = ratio * math.hypot(ucs["sd"] / ucs["mean"], t["sd"] / t["mean"])
    confined = sorted(p for p in per if p > 0)
    seeds = lambda p: len(per[p]["seeds"])
    rows = [
        ("uniaxial compressive strength (UCS)", f"{ms(ucs, '{:.0f}')} MPa ({seeds(0)} seeds)", "largest stress, no confinement"),
        ("elastic modulus: platens / interior gauges", f"{ms(per[0]['modulus_GPa'], '{:.2f}')} / "
         f"{ms(per[0]['gauge_modulus_GPa'], '{:.2f}')} GPa", "linear stage (10-50 % of the peak) of the uniaxial test"),
        ("Poisson ratio", ms(per[0]["poisson_ratio"], "{:.3f}"), "interior gauges, the same stage (docs/rock_tests.md)"),
        ("onset of dilatancy / UCS", ms(per[0]["dilatancy_over_peak"], "{:.2f}"), "where the volumetric strain turns"),
        ("tensile strength, direct", f"{ms(t, '{:.1f}')} MPa ({len(tension['seeds'])} seeds)",
         "largest mean grip stress, end layers gripped"),
        ("UCS / tensile strength", f"{ratio:.1f} +- {ratio_sd:.1f}", "laboratory rock: about 10-20"),
        ("tensile strength, Brazilian disc 100 x 50 mm", f"{ms(brazilian['statistics']['brazilian_MPa'], '{:.1f}')} MPa "
         f"({len(brazilian['seeds'])} seeds)", "2 F / (pi D t), flats at 2 x 10 degrees; Brazilian / direct "
         f"{brazilian['statistics']['brazilian_MPa']['mean'] / t['mean']:.2f}"),
        ("UCS of a 50 x 100 mm core", f"{ms(core['statistics']['peak_MPa'], '{:.0f}')} MPa, E "
         f"{ms(core['statistics']['modulus_GPa'], '{:.2f}')} GPa ({len(core['seeds'])} seeds)",
         "the cube's material and grain size, about 630 spheres"),
        ("sigma1 at the peak, sigma3 = " + " / ".join(f"{p} MPa" for p in confined),
         " / ".join(ms(per[p]["peak_axial_MPa"], "{:.0f}") for p in confined) + " MPa",
         f"side walls servo-controlled to sigma3, {seeds(confined[0])} seeds each"),
        ("cohesion c, friction angle phi", f"{env['c_MPa']:.1f} +- {env['c_se_MPa']:.1f} MPa, "
         f"{env['phi_deg']:.1f} +- {env['phi_se_deg']:.1f} degrees",
         f"Mohr-Coulomb least squares over the {env['runs']} runs' peaks (standard errors)"),
        ("b (maximum likelihood), sigma3 = " + " / ".join(f"{p}" for p in sorted(per)) + " MPa",
         " / ".join(ms(per[p]["b_mle"], "{:.2f}") for p in sorted(per)), "the paper case's b rules at each pressure"),
        ("b (least squares), the same pressures", " / ".join(ms(per[p]["b_lsq"], "{:.2f}") for p in sorted(per)),
         "the paper's rule"),
    ]
    out = ["| quantity | aedem, mean +- sd over seeds | how |", "| --- | --- | --- |"]
    out += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    out += ["", f"Cube compression made with {triaxial['made_with']['version']} by `cases/studies/triaxial.sh`; "
            f"`{tension['command']}`; `{brazilian['command']}`; `{core['command']}`."]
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
    def load(path):
        with open(os.path.join(ROOT, path)) as f:
            return json.load(f)
    ensemble = load("cases/results/ji2013_ensemble/ensemble.json")
    bench, phases, bound, scaling, paper_run = (load(f"bench/results/{name}.json") for name in (
        "bench_kernels", "bench_phases", "bench_bound", "bench_scaling", "paper_run"))
    files = {
        "README.md": [("paper-table", paper_table(ensemble)), ("speed-table", speed_table(bench)),
                      ("paper-run-line", paper_run_table(paper_run)),
                      ("peers-line", readme_peers_table(load("bench/results/peers_lammps.json"))),
                      ("mpi-line", readme_mpi_table(load("bench/results/mpi_scaling.json"), load("bench/results/comm_model.json"))),
                      ("location-table", ae_location_table(load("cases/results/ji2013_ae_science/ensemble.json"),
                                                           load("cases/results/ji2013_waves/ensemble.json")))],
        "docs/calibration.md": [("readings-table", markdown_table("cases/results/ji2013_readings/summary.md")),
                                ("calibration-trail", calibration_trail()),
                                ("ensemble-table", markdown_table("cases/results/ji2013_ensemble/ensemble.md")),
                                ("dashpot-fix-table", markdown_table("cases/results/ji2013_dashpot_fix/summary.md")),
                                ("damping-table", markdown_table("cases/results/ji2013_local_damping/summary.md")),
                                ("rolling-table", markdown_table("cases/results/ji2013_rolling/summary.md")),
                                ("post-peak-table", markdown_table("cases/results/ji2013_post_peak/summary.md"))],
        "docs/performance.md": [("rolling-cost-table", rolling_cost_table(load("bench/results/bench_rolling.json"))),
                                ("profile-table", profile_table(load("bench/results/profile_paper_run.json"))),
                                ("phase-table", phase_table(phases)), ("floor-table", floor_table(phases, bound)),
                                ("scaling-table", scaling_table(scaling)), ("paper-run-table", paper_run_table(paper_run)),
                                ("wait-table", wait_table()), ("peers-table", peers_table(load("bench/results/peers_lammps.json"))),
                                ("peers-yade-table", peers_yade_table(load("bench/results/peers_yade.json"))),
                                ("recorder-table", recorder_table(load("bench/results/recorder_costs.json"))),
                                ("comm-model-table", comm_model_table(load("bench/results/comm_model.json"))),
                                ("mpi-table", mpi_table(load("bench/results/mpi_scaling.json")))],
        "docs/rock_tests.md": [("rock-table", rock_table(load("cases/results/ji2013_triaxial/triaxial.json"),
                                                       load("cases/results/ji2013_tension/ensemble.json"),
                                                       load("cases/results/ji2013_brazilian/ensemble.json"),
                                                       load("cases/results/ji2013_core/ensemble.json"))),
                               ("triaxial-table", markdown_table("cases/results/ji2013_triaxial/triaxial.md")),
                               ("class-ii-table", markdown_table("cases/results/ji2013_class_ii/summary.md")),
                               ("load-control-table", markdown_table("cases/results/ji2013_load_control/summary.md")),
                               ("class-ii-ensemble-table",
                                class_ii_table(load("cases/results/ji2013_ensemble/ensemble.json"),
                                               load("cases/results/ji2013_class_ii_ensemble/ensemble.json")))],
        "docs/ae.md": [("ae-science-table", ae_science_table(load("cases/results/ji2013_ae_science/ensemble.json"))),
                       ("magnitude-readings-table",
                        magnitude_readings_table(load("cases/results/ji2013_ae_science/ensemble.json"))),
                       ("ae-location-table", ae_location_table(load("cases/results/ji2013_ae_science/ensemble.json"),
                                                            load("cases/results/ji2013_waves/ensemble.json")))],
        "docs/accuracy.md": [("precision-ensemble-table",
                              precision_table(load("cases/results/ji2013_precision_ensemble/double/ensemble.json"),
                                              load("cases/results/ji2013_precision_ensemble/mixed/ensemble.json")))],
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
        print("README.md, docs/calibration.md, docs/performance.md, docs/rock_tests.md, docs/ae.md and docs/accuracy.md "
              "tables match the committed results")
    return 0


if __name__ == "__main__":
    sys.exit(main())
