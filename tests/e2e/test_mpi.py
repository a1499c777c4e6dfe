#!/usr/bin/python3
"""`mpirun -np N aedem run` against the one-rank run (2 cores: 2 and 4 ranks are oversubscribed).

Usage: test_mpi.py AEDEM_BINARY MPIEXEC TEST_NAME   (run from the source folder)
"""
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_runs import SMALL, RESTART_ARGS, check, compare_results, last_sample, wait_for_checkpoint  # noqa: E402

MPIEXEC = "mpirun"
QUIET = ("--set", "output.figures=false", "--set", "sensors.count=6", "--set", "ae.kinetic_magnitude=true",
         "--set", "output.interval_steps=100", "--fixed-threads")


def launch(ranks, binary, *args):
    """The command line of aedem on `ranks` ranks (one: no mpirun at all)."""
    if ranks == 1:
        return [binary, *args]
    return [MPIEXEC, "-np", str(ranks), "--oversubscribe", binary, *args]


def run(ranks, binary, *args, timeout=900):
    p = subprocess.run(launch(ranks, binary, *args), capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def breaks_of(out):
    return int(re.search(r"(\d+) breaks\n", out).group(1))


def series(path):
    """Every float dataset of the run outside /parameters and /analysis; contacts keyed by their pair."""
    got = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and obj.dtype.kind == "f" and not name.startswith(("parameters", "analysis")) \
                    and not name.startswith("contacts/"):
                got[name] = obj[()]
        f.visititems(visit)
        if "contacts/pairs" in f:  # a snapshot's contacts, in whatever order the ranks' lists gave them
            pairs = np.sort(f["contacts/pairs"][()], axis=1)
            order = np.lexsort((pairs[:, 1], pairs[:, 0]))
            got["contacts/pairs"] = pairs[order].astype(float)
            for name in ("normal_force", "tangential_force"):
                got["contacts/" + name] = f["contacts/" + name][()][order]
    return got


def difference(a, b):
    """Largest difference of each series relative to its largest magnitude."""
    out = {}
    for name, x in a.items():
        y = b.get(name)
        if y is None or y.shape != x.shape:
            out[name] = np.inf
            continue
        scale = np.nanmax(np.abs(x)) if x.size and np.isfinite(x).any() else 0.0
        d = np.nanmax(np.abs(x - y)) if x.size else 0.0
        out[name] = d / scale if scale > 0 else d
    return out


def rank_processes(p):
    """The ranks mpirun (the process p) started: its children."""
    out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(p.pid)], capture_output=True, text=True).stdout
    return [int(pid) for pid in out.split()]


def sampled_step(path):
    """The last sampled step of a results.h5 being written (0 while it cannot be read yet)."""
    try:
        return last_sample(path)
    except Exception:
        return 0


def common_breaks(a, b):
    """How many breaks the two runs' logs share from the start (same step, same bond), and the relative difference
    of the kinetic magnitudes of those breaks, in log order."""
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        sa, sb = fa["events/breaks/step"][()], fb["events/breaks/step"][()]
        ba, bb = fa["events/breaks/bond"][()], fb["events/breaks/bond"][()]
        n = 0
        while n < min(len(sa), len(sb)) and sa[n] == sb[n] and ba[n] == bb[n]:
            n += 1
        ka = dict(zip(fa["events/breaks_kinetic/break"][()], fa["events/breaks_kinetic/energy"][()]))
        kb = dict(zip(fb["events/breaks_kinetic/break"][()], fb["events/breaks_kinetic/energy"][()]))
    rows = [r for r in range(n) if r in ka and r in kb]
    return n, np.array([abs(ka[r] - kb[r]) / max(abs(ka[r]), 1e-30) for r in rows])


def test_equal_before_breaking(binary, tmp):
    """Before the first break 2 and 4 ranks give every series of the one-rank run to round-off: within 100 x the
    one-rank run's own difference between 1 and 2 threads (which adds forces in another order), and 1e-10."""
    args = ("run", SMALL, "--set", "loading.final_strain=0.002", *QUIET)
    runs = {}
    for name, ranks, threads in (("1x1", 1, "1"), ("1x2", 1, "2"), ("2x1", 2, "1"), ("4x1", 4, "1")):
        code, out, err = run(ranks, binary, *args, "--out", f"{tmp}_{name}", "--threads", threads)
        check(code == 0, f"{name}: exit {code}\n{err}")
        check(breaks_of(out) == 0, f"{name}: the premise is a run without breaks: {out}")
        if ranks > 1:
            check(f"on {ranks} ranks" in out, f"{name}: the kernel line names the ranks: {out}")
        runs[name] = series(f"{tmp}_{name}/results.h5")
    one = runs["1x1"]
    threads = difference(one, runs["1x2"])
    check(len(one) > 20, f"only {len(one)} series")
    for name in ("2x1", "4x1"):
        d = difference(one, runs[name])
        over = {k: (v, threads[k]) for k, v in d.items() if not v <= max(100 * threads[k], 1e-10)}
        check(not over, f"{name}: beyond round-off (difference, 1-vs-2-thread difference): {over}")
        worst = max(d, key=d.get)
        print(f"{name} ranks x threads against 1 x 1, {len(d)} series: worst {d[worst]:.2e} ({worst}; 1 vs 2 threads "
              f"{threads[worst]:.2e} there), stress_top {d['observables/stress_top/value']:.2e}")


def test_through_failure(binary, tmp):
    """Through failure (weak bonds, 0.5 % strain) 2 and 4 ranks agree with the one-rank runs within the seed
    spread: breaks, AE events, their median magnitude and the released strain energy within the range of five
    one-rank seeds widened by their sd (the pack's ~20 events above Mc leave b undetermined: not compared here);
    a run on a given rank count is reproducible bit for bit."""
    weak = ("--set", "loading.final_strain=0.005", "--set", "bonds.tensile_strength_mean=40e6",
            "--set", "bonds.shear_strength_mean=40e6", *QUIET, "--threads", "1")

    def outcome(path, out):
        with h5py.File(path, "r") as f:
            events = len(f["events/ae/id"][()]) if "events/ae/id" in f else 0
            magnitude = float(np.median(f["events/ae/magnitude"][()])) if events else np.nan
            released = float(np.sum(f["events/breaks/energy"][()]))
        return breaks_of(out), events, magnitude, released

    seeds = []
    for seed in (7, 8, 9, 10, 11):
        code, out, err = run(1, binary, "run", SMALL, *weak, "--set", f"case.seed={seed}", "--out", f"{tmp}_s{seed}")
        check(code == 0, err)
        seeds.append(outcome(f"{tmp}_s{seed}/results.h5", out))
    seeds = np.array(seeds, dtype=float)
    lo, hi, sd = seeds.min(axis=0), seeds.max(axis=0), seeds.std(axis=0, ddof=1)
    for ranks in (2, 4):
        code, out, err = run(ranks, binary, "run", SMALL, *weak, "--out", f"{tmp}_r{ranks}")
        check(code == 0, f"{ranks} ranks: {err}")
        got = np.array(outcome(f"{tmp}_r{ranks}/results.h5", out), dtype=float)
        check(np.all(np.isfinite(seeds)) and np.all(got >= lo - sd) and np.all(got <= hi + sd),
              f"{ranks} ranks: breaks, events, median magnitude, released energy {got} outside the seeds' {lo} - {hi} "
              f"(sd {sd})")
        print(f"{ranks} ranks: {int(got[0])} breaks, {int(got[1])} AE events, median magnitude {got[2]:.2f}, "
              f"{got[3] * 1e3:.3f} mJ released; one rank over 5 seeds: breaks {int(lo[0])}-{int(hi[0])} "
              f"(sd {sd[0]:.1f}), events {int(lo[1])}-{int(hi[1])} (sd {sd[1]:.1f}), median magnitude "
              f"{lo[2]:.2f}-{hi[2]:.2f} (sd {sd[2]:.2f}), released {lo[3] * 1e3:.3f}-{hi[3] * 1e3:.3f} mJ")
        # while the break logs agree (the same bonds on the same steps) the kinetic magnitudes are the one-rank
        # run's to round-off: rank 0's mirror had the particles on every step the recorder read them
        prefix, kinetic = common_breaks(f"{tmp}_s7/results.h5", f"{tmp}_r{ranks}/results.h5")
        check(prefix >= 30, f"{ranks} ranks: only {prefix} breaks in common with the one-rank run")
        first = kinetic[:50]
        check(len(first) >= 30 and first.max() < 1e-4, f"{ranks} ranks: kinetic magnitudes off by {first.max():.2e}")
        print(f"{ranks} ranks: the first {prefix} breaks as on one rank; their first {len(first)} kinetic magnitudes "
              f"within {first.max():.1e} (median {np.median(kinetic):.1e})")
    code, out, err = run(2, binary, "run", SMALL, *weak, "--out", f"{tmp}_r2_again")
    check(code == 0, err)
    bad = compare_results(f"{tmp}_r2/results.h5", f"{tmp}_r2_again/results.h5")
    check(not bad, f"two 2-rank runs differ in {bad}")
    print("2 ranks twice: every series identical")


def test_restart_equal(binary, tmp):
    """Checkpoints do not change a 2-rank run; one stopped (SIGINT to mpirun, which passes it to every rank: rank 0
    checkpoints, its decision broadcast) and resumed on 2 ranks equals the straight 2-rank run bit for bit; a copy of
    the stopped run resumed on one rank finishes (to 1 % strain: past the peak, fragments fly off)."""
    import shutil
    longer = (*RESTART_ARGS, "--set", "loading.final_strain=0.01")  # mpirun passes a signal on a second or two late
    straight, cut = f"{tmp}_straight", f"{tmp}_cut"
    code, out, err = run(2, binary, "run", SMALL, "--out", straight, "--threads", "1", *longer)
    check(code == 0, err)
    # checkpoints between samples (as a stop makes them) leave the run as it was: each rank's part stays as its last
    # split made it, and the checkpoint keeps that layout for the resume
    odd = f"{tmp}_odd_checkpoints"
    code, out, err = run(2, binary, "run", SMALL, "--out", odd, "--threads", "1", *longer,
                         "--set", "output.checkpoint_interval_steps=1733")
    check(code == 0, err)
    bad = compare_results(f"{straight}/results.h5", f"{odd}/results.h5")
    check(not bad, f"checkpoints every 1733 steps instead of 4000 change the 2-rank run in {bad}")
    print("2 ranks: checkpoints every 1733 steps (between samples) or every 4000: every series identical")
    # SIGINT as a terminal's Ctrl-C gives it: a test runner may start its children with it ignored, and mpirun then
    # keeps ignoring it
    p = subprocess.Popen(launch(2, binary, "run", SMALL, "--out", cut, "--threads", "1", *longer),
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    # stopped early, judged by the samples written (a time would race the machine's load)
    deadline = time.time() + 300
    while sampled_step(f"{cut}/results.h5") < 30000 and p.poll() is None and time.time() < deadline:
        time.sleep(0.05)
    if p.poll() is not None:
        check(False, f"the run ended before it could be stopped: {p.communicate()[1]}")
    p.send_signal(signal.SIGINT)
    _, err = p.communicate()
    check("interrupted at step" in err and "aedem resume" in err, f"SIGINT: exit {p.returncode}\n{err}")
    shutil.copytree(cut, f"{cut}_1")
    code, out, err = run(2, binary, "resume", cut)
    check(code == 0, f"resume on 2: {err}")
    at = int(re.search(r"at step (\d+)", out).group(1))
    bad = compare_results(f"{straight}/results.h5", f"{cut}/results.h5")
    check(not bad, f"resumed at step {at} on 2 ranks, differs in {bad}")
    print(f"2 ranks: interrupted and resumed at step {at}; every series identical to the straight run")
    code, out, err = run(1, binary, "resume", f"{cut}_1")
    check(code == 0, f"resume on 1: {err}")
    check("round-off only" in err, f"resuming on one rank must say what it costs: {err}")
    print("the same checkpoint resumed on one rank: finished, with the round-off warning")


def test_kill_resume(binary, tmp):
    """kill -9 of every process of a 2-rank run at 6 random moments, then resume on 2 ranks: all finish, lose at
    most one checkpoint interval, and end bitwise equal to the uninterrupted 2-rank run."""
    ref = f"{tmp}_ref"
    code, out, err = run(2, binary, "run", SMALL, "--out", ref, "--threads", "1", *RESTART_ARGS)
    check(code == 0, err)
    wall = float(re.search(r"wall time\s+([0-9.]+) s", out).group(1))
    rng = np.random.default_rng(5)
    lost = []
    after_end = 0
    for k in range(6):
        out_dir = f"{tmp}_{k}"
        p = subprocess.Popen(launch(2, binary, "run", SMALL, "--out", out_dir, "--threads", "1", *RESTART_ARGS),
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        wait_for_checkpoint(p, out_dir)
        time.sleep(rng.random() * 0.7 * wall)
        # every rank and mpirun, as a lost node would lose them
        for pid in rank_processes(p) + [p.pid]:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        p.wait()
        time.sleep(0.2)
        sampled = last_sample(f"{out_dir}/results.h5")
        with h5py.File(f"{out_dir}/results.h5", "r") as f:
            finished = f.attrs["status"].decode() == "completed" and not os.path.exists(f"{out_dir}/checkpoint.h5")
        if finished:  # on a busy machine the kill can come after the end: nothing to resume
            code, out, err = run(2, binary, "resume", out_dir)
            check(code != 0 and "no checkpoint" in err, f"resume of a finished run: exit {code} {err}")
            bad = compare_results(f"{ref}/results.h5", f"{out_dir}/results.h5")
            check(not bad, f"kill {k} after the end: differs in {bad}")
            after_end += 1
            continue
        code, out, err = run(2, binary, "resume", out_dir)
        check(code == 0, f"kill {k}: resume exit {code}: {err}")
        at = int(re.search(r"at step (\d+)", out).group(1))
        lost.append(max(sampled - at, 0))
        bad = compare_results(f"{ref}/results.h5", f"{out_dir}/results.h5")
        check(not bad, f"kill {k}: differs in {bad}")
        check(lost[-1] <= 4000, f"kill {k}: {lost[-1]} steps lost, more than one checkpoint interval")
    check(len(lost) >= 3, f"only {len(lost)} of 6 kills came before the run ended")
    print(f"kill -9 of a 2-rank run at 6 random moments: {len(lost)} resumed on 2 ranks and {after_end} after the "
          f"end, all bitwise identical to the uninterrupted run; steps recomputed median {int(np.median(lost))} max "
          f"{max(lost)} (checkpoint interval 4000)")


def test_refusals(binary, tmp):
    """Under mpirun: the reference kernel, dynamic moment tensors, softening onsets and commands other than run and
    resume are refused with a message."""
    code, out, err = run(2, binary, "run", SMALL, "--out", tmp, "--set", "integration.kernel=\"reference\"")
    check(code != 0 and "reference kernel runs on one rank" in err, f"reference kernel: {code} {err}")
    code, out, err = run(2, binary, "run", SMALL, "--out", f"{tmp}_moments", "--set", "ae.dynamic_moments=true")
    check(code != 0 and "dynamic moment tensors run on one rank" in err and "ae.dynamic_moments" in err,
          f"dynamic moments: {code} {err}")
    code, out, err = run(2, binary, "run", SMALL, "--out", f"{tmp}_onsets", "--set", "ae.softening_onsets=true")
    check(code != 0 and "softening onsets are recorded on one rank" in err and "ae.softening_onsets" in err,
          f"softening onsets: {code} {err}")
    code, out, err = run(2, binary, "validate", SMALL)
    check(code != 0 and "only `run` and `resume`" in err, f"validate: {code} {err}")
    print("mpirun: the reference kernel, dynamic moment tensors, softening onsets and `validate` refused with a message")


def main():
    global MPIEXEC
    tests = {n[5:]: fn for n, fn in globals().items() if n.startswith("test_")}
    if sys.argv[1:] == ["--list"]:  # the tests' names, one a line (tests/CMakeLists.txt reads them)
        print("\n".join(tests))
        return 0
    binary, MPIEXEC, name = os.path.abspath(sys.argv[1]), sys.argv[2], sys.argv[3]
    with tempfile.TemporaryDirectory() as tmp:
        tests[name](binary, os.path.join(tmp, "out"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
