#!/usr/bin/python3
"""Faults a user meets: two writers on one folder, signals, resume from elsewhere, edited inputs.

Usage: test_faults.py AEDEM_BINARY TEST_NAME   (run from the source folder)
"""
import os
import shutil
import signal
import subprocess
import sys
import time

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_runs import SMALL, check, main, run  # noqa: E402

# long enough to be caught running (tens of seconds on a busy machine), ended by SIGTERM in every test
LONG = ("--threads", "1", "--set", "loading.final_strain=0.2", "--set", "output.figures=false")


def start(binary, *args, **kwargs):
    return subprocess.Popen([binary, *args], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, **kwargs)


def wait_for_samples(path, n=2, timeout=120):
    """Until results.h5 holds n samples (the run is in its loop)."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        try:
            with h5py.File(path, "r") as f:
                if len(f["observables/strain/value"]) >= n:
                    return
        except (OSError, KeyError):
            pass
        time.sleep(0.1)
    raise AssertionError(f"{path}: no {n} samples within {timeout} s")


def wait_for_holder(folder, p, timeout=60):
    """Until process p holds the folder's writer lock (its stop handlers are installed from then on)."""
    deadline = time.time() + timeout
    while time.time() < deadline and p.poll() is None:
        try:
            with open(os.path.join(folder, ".aedem.lock")) as f:
                if f"PID {p.pid} " in f.read():
                    return
        except OSError:
            pass
        time.sleep(0.05)
    raise AssertionError(f"{folder}: process {p.pid} never took the lock")


def stop(p, sig=signal.SIGTERM):
    p.send_signal(sig)
    _, err = p.communicate(timeout=120)
    return p.returncode, err


def status(path):
    with h5py.File(path, "r") as f:
        return f.attrs["status"].decode()


def test_one_writer(binary, tmp):
    """A second writer on a folder in use is refused at once, naming the holder; the first run is unharmed."""
    results = os.path.join(tmp, "results.h5")
    first = start(binary, "run", SMALL, "--out", tmp, *LONG)
    wait_for_samples(results)
    refusals = {
        "run --overwrite": ("run", SMALL, "--out", tmp, "--overwrite", "--threads", "1"),
        "resume": ("resume", tmp),
        "analyze": ("analyze", results),
        "plot": ("plot", tmp),
    }
    for what, args in refusals.items():
        t0 = time.time()
        code, out, err = run(binary, *args, timeout=60)
        check(code == 1, f"{what} while the run writes: exit {code}\n{err}")
        check(f"PID {first.pid}" in err and "in use by" in err, f"{what}: the holder is not named: {err}")
        check(time.time() - t0 < 30, f"{what}: not refused at once")
    code, err = stop(first)
    check(code == 4, f"the first run, stopped: exit {code}\n{err}")
    check(status(results).startswith("interrupted at step"), status(results))
    check(os.path.exists(os.path.join(tmp, "checkpoint.h5")), "no checkpoint after SIGTERM")
    # two resumes at once: the second is refused while the first continues
    resume = start(binary, "resume", tmp)
    wait_for_holder(tmp, resume)
    code, out, err = run(binary, "resume", tmp, timeout=60)
    check(code == 1 and f"PID {resume.pid}" in err, f"second resume: exit {code}\n{err}")
    code, err = stop(resume)
    check(code == 4, f"the first resume, stopped: exit {code}\n{err}")
    print(f"second writer refused with the holder's PID: {', '.join(refusals)}, a second resume; "
          "the first run and resume stopped cleanly (exit 4)")


def test_simultaneous_runs(binary, tmp):
    """Two runs started at the same moment on a new folder: one runs, the other is refused (no check-then-create race)."""
    runs = [start(binary, "run", SMALL, "--out", tmp, *LONG) for _ in range(2)]
    deadline = time.time() + 120
    while time.time() < deadline and all(p.poll() is None for p in runs):
        time.sleep(0.05)
    loser = next((p for p in runs if p.poll() is not None), None)
    check(loser is not None, "neither run was refused")
    winner = runs[1] if loser is runs[0] else runs[0]
    _, err = loser.communicate()
    check(loser.returncode == 1 and "in use by" in err, f"the second run: exit {loser.returncode}\n{err}")
    check(winner.poll() is None, "the first run ended too")
    code, err = stop(winner)
    check(code == 4, f"the running one, stopped: exit {code}\n{err}")
    with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
        check(len(f["observables/strain/value"]) >= 1, "results.h5 unreadable")
    print("two runs started together on one folder: one ran, the other was refused at once (exit 1)")


def test_signals(binary, tmp):
    """SIGHUP and SIGTERM stop with a checkpoint (exit 4); a closed stdout pipe does too; all resume to the end."""
    for sig in (signal.SIGHUP, signal.SIGTERM):
        out_dir = f"{tmp}_{sig.name}"
        p = start(binary, "run", SMALL, "--out", out_dir, *LONG)
        wait_for_samples(os.path.join(out_dir, "results.h5"))
        code, err = stop(p, sig)
        check(code == 4, f"{sig.name}: exit {code}\n{err}")
        check(status(os.path.join(out_dir, "results.h5")).startswith("interrupted"), f"{sig.name}: status")
        check(os.path.exists(os.path.join(out_dir, "checkpoint.h5")), f"{sig.name}: no checkpoint")
    # `aedem run CASE | grep -m1 'critical dt'`: the reader leaves after its line. Here it leaves after the last
    # line before the loop, so no write of the run meets the closed pipe until the end: the run must notice anyway.
    out_dir = f"{tmp}_pipe"
    p = subprocess.Popen([binary, "run", SMALL, "--out", out_dir, *LONG], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    for line in p.stdout:
        if line.startswith("kernel"):
            break
    p.stdout.close()
    err = p.stderr.read()
    p.wait(timeout=120)
    check(p.returncode == 4, f"closed stdout: exit {p.returncode}, expected 4 (stopped with a checkpoint)\n{err}")
    check("interrupted at step" in err and "aedem resume" in err, f"closed stdout: {err}")
    check(status(os.path.join(out_dir, "results.h5")).startswith("interrupted"), "closed stdout: status")
    # resumed to the end at a short final strain: the case's checkpoint continues
    shortened = f"{tmp}_short"
    p = start(binary, "run", SMALL, "--out", shortened, "--threads", "1", "--set", "loading.final_strain=0.004",
              "--set", "output.figures=false", "--set", "output.interval_steps=200")
    wait_for_samples(os.path.join(shortened, "results.h5"))
    code, err = stop(p, signal.SIGHUP)
    check(code == 4, f"SIGHUP: exit {code}\n{err}")
    code, out, err = run(binary, "resume", shortened)
    check(code == 0, f"resume after SIGHUP: exit {code}\n{err}")
    check(status(os.path.join(shortened, "results.h5")) == "completed", "resumed run not completed")
    print("SIGHUP, SIGTERM and a closed stdout: exit 4 with status 'interrupted' and a checkpoint; resumed to the end")


def test_stop_during_figures(binary, tmp):
    """SIGTERM while the figures are drawn stops them: exit 4, results complete, `aedem plot` redoes them."""
    p = subprocess.Popen([binary, "run", SMALL, "--out", tmp, "--threads", "1", "--set", "loading.final_strain=0.004",
                          "--set", "bonds.tensile_strength_mean=20e6"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    for line in p.stdout:
        if line.startswith("AE onset"):  # the analysis has printed; the figures come next
            break
    time.sleep(0.5)
    p.send_signal(signal.SIGTERM)
    rest, err = p.communicate(timeout=120)
    check(p.returncode == 4, f"SIGTERM in the figures: exit {p.returncode}\n{err}")
    check("aedem plot" in err, f"no redo hint: {err}")
    check(status(os.path.join(tmp, "results.h5")) == "completed", "the run's status")
    code, out, err = run(binary, "plot", tmp)
    check(code == 0 and "fig5" in out, f"aedem plot after the stop: exit {code}\n{err}")
    print("SIGTERM during the figures: exit 4, results.h5 complete, aedem plot drew them afterwards")


def test_newline_override(binary, tmp):
    """An override holding a newline is one override after a resume (it used to become two)."""
    p = start(binary, "run", SMALL, "--out", tmp, "--threads", "1", "--set", "loading.final_strain=0.003",
              "--set", "case.description=n\nloading.final_strain=0.001", "--set", "output.figures=false",
              "--set", "output.interval_steps=200")
    wait_for_samples(os.path.join(tmp, "results.h5"))
    code, err = stop(p)
    check(code == 4, f"stop: exit {code}\n{err}")
    with h5py.File(os.path.join(tmp, "checkpoint.h5"), "r") as f:
        overrides = [x.decode() for x in f["identity/overrides"][()]]
    check(len(overrides) == 4 and overrides[1] == "case.description=n\nloading.final_strain=0.001", str(overrides))
    code, out, err = run(binary, "resume", tmp)
    check(code == 0, f"resume: exit {code}\n{err}")
    with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
        final = f["observables/strain/value"][-1]
    check(abs(final - 0.003) < 1e-6, f"resumed run ended at strain {final}, the case asked 0.003")
    print(f"override with a newline kept whole in the checkpoint; resumed run ended at strain {final:.6f} (asked 0.003)")


def test_resume_anywhere(binary, tmp):
    """Started with a relative case path, resumed from another folder; an edited CSV is named when resuming."""
    work = os.path.join(tmp, "work")
    os.makedirs(work)
    for name in ("bonded_chain.toml", "bonded_chain.csv"):
        shutil.copy(os.path.join("cases/scenes", name), work)
    out_dir = os.path.join(tmp, "out")
    args = ("run", "bonded_chain.toml", "--out", out_dir, "--threads", "1", "--set", "loading.end_time=0.4",
            "--set", "output.interval_steps=20000")
    p = start(binary, *args, cwd=work)
    wait_for_samples(os.path.join(out_dir, "results.h5"))
    code, err = stop(p)
    check(code == 4, f"stop: exit {code}\n{err}")
    with open(os.path.join(work, "bonded_chain.csv"), "a") as f:
        f.write("0.2,0.05,0.05,0.0035,free,0,0,0\n")
    code, out, err = run(binary, "resume", out_dir, timeout=60)
    check(code == 1 and "bonded_chain.csv" in err and "changed since the run started" in err,
          f"edited CSV: exit {code}\n{err}")
    shutil.copy("cases/scenes/bonded_chain.csv", work)
    p = subprocess.Popen([binary, "resume", os.path.abspath(out_dir)], cwd="/", stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)
    wait_for_holder(out_dir, p)
    time.sleep(1.0)
    code, err = stop(p)
    check(code in (0, 4), f"resume from /: exit {code}\n{err}")
    check("cannot open" not in err, err)
    print(f"resume from / of a run started with a relative case path: exit {code}; an edited CSV was named and refused")


def mount_tmpfs(path, size):
    os.makedirs(path, exist_ok=True)
    return subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", path],
                          capture_output=True).returncode == 0


def test_disk_full(binary, tmp):
    """A small disk: the run stops before it fills (exit 5, checkpoint kept) and resumes to the same end once space
    is freed; a disk filled by someone else mid-run: exit 5 with the path and cause, no crash, results readable."""
    disk = f"{tmp}_disk"
    if os.geteuid() != 0 or not mount_tmpfs(disk, "1m"):
        print("SKIPPED: mounting a small tmpfs needs root (run the suite as root to test a full disk)")
        return
    try:
        args = ("--threads", "1", "--set", "output.figures=false", "--set", "loading.final_strain=0.012",
                "--set", "output.snapshot_strains=[" + ", ".join(f"{0.0005 * k:.4f}" for k in range(1, 24)) + "]",
                "--set", "output.snapshot_bonds=true", "--set", "output.snapshot_contacts=true",
                "--set", "output.checkpoint_interval_steps=5000")
        code, out, err = run(binary, "run", SMALL, "--out", f"{disk}/refused", *args)
        check(code == 5 and "MB free on its disk" in err, f"1 MB disk: exit {code}\n{err}")
        check(not os.path.exists(f"{disk}/refused/results.h5"), "results.h5 written although refused")
        subprocess.run(["umount", disk], check=True)
        check(mount_tmpfs(disk, "6m"), "remount")
        code, out, err = run(binary, "run", SMALL, "--out", f"{disk}/o", *args)
        check(code == 5 and "disk is nearly full" in err and "aedem resume" in err, f"6 MB disk: exit {code}\n{err}")
        check(status(f"{disk}/o/results.h5").startswith("stopped at step"), status(f"{disk}/o/results.h5"))
        check(os.path.exists(f"{disk}/o/checkpoint.h5"), "no checkpoint at the stop")
        subprocess.run(["mount", "-o", "remount,size=64m", disk], check=True)
        code, out, err = run(binary, "resume", f"{disk}/o")
        check(code == 0, f"resume after freeing space: exit {code}\n{err}")
        code, out, err = run(binary, "run", SMALL, "--out", f"{tmp}_straight", *args)
        check(code == 0, f"the same run on a roomy disk: exit {code}\n{err}")
        from test_runs import compare_results
        bad = compare_results(f"{tmp}_straight/results.h5", f"{disk}/o/results.h5")
        check(not bad, f"stopped for space and resumed: differs from the straight run in {bad}")
        # someone else fills the disk while the run writes
        p = start(binary, "run", SMALL, "--out", f"{disk}/filled", "--threads", "1", "--set", "output.figures=false",
                  "--set", "loading.final_strain=0.2")
        wait_for_samples(f"{disk}/filled/results.h5")
        # all that is free now; the run writes meanwhile, so a size measured a moment ago may no longer fit
        for _ in range(20):
            free = os.statvfs(disk).f_bavail * os.statvfs(disk).f_frsize
            if subprocess.run(["fallocate", "-l", str(free), f"{disk}/filler"], capture_output=True).returncode == 0:
                break
        else:
            check(False, "could not fill the disk")
        _, err = p.communicate(timeout=120)
        check(p.returncode == 5, f"disk filled mid-run: exit {p.returncode} (a crash is 139)\n{err}")
        check(f"{disk}/filled" in err and ("No space" in err or "nearly full" in err), f"no path or cause: {err}")
        with h5py.File(f"{disk}/filled/results.h5", "r") as f:
            n = len(f["observables/strain/value"])
        os.remove(f"{disk}/filler")
        # space freed: the resume continues from the last checkpoint (stopped again here, it is a long run)
        p = start(binary, "resume", f"{disk}/filled")
        wait_for_holder(f"{disk}/filled", p)
        time.sleep(1.0)
        code, err = stop(p)
        check(code == 4 and status(f"{disk}/filled/results.h5").startswith("interrupted"),
              f"resume after the disk was freed: exit {code}\n{err}")
        print(f"1 MB disk: refused at once (exit 5); 6 MB disk: stopped before full with a checkpoint (exit 5), resumed "
              f"after freeing space, identical to the straight run; disk filled mid-run: exit 5, {n} samples readable, "
              "resumed once space was freed")
    finally:
        subprocess.run(["umount", disk], capture_output=True)


def test_damaged_results(binary, tmp):
    """analyze on a damaged results.h5: exit 1 naming the dataset (an empty specimen array, break columns of
    different lengths, 4 KB of garbage over a data chunk), never a crash, an output error or wrong numbers."""
    code, out, err = run(binary, "run", SMALL, "--out", tmp, "--threads", "1", "--set", "loading.final_strain=0.004",
                         "--set", "bonds.tensile_strength_mean=20e6", "--set", "output.figures=false")
    check(code == 0, err)
    good = os.path.join(tmp, "results.h5")
    with h5py.File(good, "r") as f:
        breaks = len(f["events/breaks/time"])
        check(f["events/breaks/energy"].fletcher32 and f["particles/specimen/mass"].fletcher32,
              "datasets without checksums")
    check(breaks > 10, f"only {breaks} breaks")

    def damaged(name, damage):
        folder = f"{tmp}_{name}"
        os.makedirs(folder)
        path = os.path.join(folder, "results.h5")
        shutil.copy(good, path)
        damage(path)
        return run(binary, "analyze", path)

    def empty_mass(path):
        with h5py.File(path, "r+") as f:
            del f["particles/specimen/mass"]
            f.create_dataset("particles/specimen/mass", shape=(0,), dtype="f8")

    def short_column(path):
        with h5py.File(path, "r+") as f:
            f["events/breaks/x"].resize((breaks - 3,))

    def garbage(path):
        with h5py.File(path, "r") as f:
            offset = f["events/breaks/energy"].id.get_chunk_info(0).byte_offset
        with open(path, "r+b") as g:
            g.seek(offset)
            g.write(os.urandom(4096))

    outcomes = {}
    for name, damage, names in (("empty_mass", empty_mass, "/particles/specimen/mass"),
                                ("short_column", short_column, "/events/breaks/x"),
                                ("garbage", garbage, "/events/breaks/")):
        code, out, err = damaged(name, damage)
        check(code == 1, f"{name}: exit {code}, expected 1 (bad input)\n{err}")
        check(names in err and "damaged" in err, f"{name}: the dataset is not named: {err}")
        outcomes[name] = err.strip().splitlines()[-1][:120]
    print("damaged results.h5 refused with exit 1: " + "; ".join(f"{k}: {v}" for k, v in outcomes.items()))


def test_surprises(binary, tmp):
    """A BOM before a CSV header is read; an empty case says its values are the paper's defaults; more threads
    than cores warn; a catalogue's --out is created and its analysis.h5 not replaced without --overwrite."""
    os.makedirs(tmp)
    csv = os.path.join(tmp, "spheres.csv")
    with open(csv, "wb") as f:
        f.write(b"\xef\xbb\xbfx,y,z,radius\n0.01,0.02,0.02,0.002\n0.014,0.02,0.02,0.002\n")
    case = os.path.join(tmp, "bom.toml")
    with open(case, "w") as f:
        f.write('[specimen]\nsource = "csv"\ncsv = "spheres.csv"\nbox = [0.04, 0.04, 0.04]\n[bonds]\nsource = "none"\n'
                '[loading]\nend_time = 1e-6\n')
    code, out, err = run(binary, "validate", case)
    check(code == 0 and "particles       2" in out, f"BOM: exit {code}\n{err}")
    empty = os.path.join(tmp, "empty.toml")
    open(empty, "w").close()
    code, out, err = run(binary, "validate", empty)
    check(code == 0 and "sets no key" in out and "paper's case" in out, f"empty case: exit {code}\n{out}{err}")
    cores = os.cpu_count()
    code, out, err = run(binary, "run", case, "--out", os.path.join(tmp, "o"), "--threads", str(cores + 1),
                         "--set", "output.figures=false")
    check(code == 0 and f"{cores + 1} threads on {cores} cores" in err, f"threads: exit {code}\n{err}")
    cat = os.path.join(tmp, "catalogue.csv")
    with open(cat, "w") as f:
        f.write("time,x,y,z,magnitude\n" + "".join(f"{k},0,0,0,{1 + 0.1 * (k % 7)}\n" for k in range(30)))
    out_dir = os.path.join(tmp, "new_folder")
    code, out, err = run(binary, "analyze", cat, "--out", out_dir)
    check(code == 0 and os.path.exists(os.path.join(out_dir, "analysis.h5")), f"catalogue: exit {code}\n{err}")
    summary = " ".join(line for line in out.splitlines() if not line.startswith("figure"))  # paths may be long
    check("goodness-of-fit" in out and len(max(summary.split(), key=len)) < 60, f"a number printed at full width: {out}")
    code, out, err = run(binary, "analyze", cat, "--out", out_dir)
    check(code == 1 and "--overwrite" in err, f"second analysis into the same folder: exit {code}\n{err}")
    code, out, err = run(binary, "analyze", cat, "--out", out_dir, "--overwrite")
    check(code == 0, f"--overwrite: exit {code}\n{err}")
    code, out, err = run(binary, "analyze", os.path.join(tmp, "o", "results.h5"), "--tc", "nan")
    check(code == 1 and "finite" in err, f"--tc nan: exit {code}\n{err}")
    bad_study = os.path.join(tmp, "bad_study.toml")
    with open(bad_study, "w") as f:
        f.write("case = = 1\n")
    garbage = os.path.join(tmp, "garbage")
    os.makedirs(garbage)
    with open(os.path.join(garbage, "results.h5"), "wb") as f:
        f.write(os.urandom(5000))
    for what, args in (("study of a missing file", ("study", os.path.join(tmp, "none.toml"))),
                       ("study with a TOML error", ("study", bad_study)), ("plot of garbage", ("plot", garbage))):
        code, out, err = run(binary, *args)
        check(code == 1 and "Traceback" not in err and err.strip(), f"{what}: exit {code}\n{err}")
    print("BOM read; empty case: note that the defaults are the paper's; --threads above the cores warned; "
          "catalogue --out created, not replaced without --overwrite; --tc nan refused; study and plot errors in "
          "one line, no traceback")


FIGURE_FILES = ("fig4_event_growth.png", "fig5_stress_strain_ae.png", "fig6_force_chains.png", "fig7_ae_energy.png",
                "fig8_frequency_magnitude.png", "fig9_sensors.png", "b_value_series.png", "energy_budget.png")


def test_report_to_a_full_device(binary, tmp):
    """stdout on a full device: the run completes, says on stderr that its report was lost (exit 5, an output
    error), and results.h5 holds the analysis; a misspelt key is answered with the key it most likely means."""
    with open("/dev/full", "w") as full:
        p = subprocess.run([binary, "run", SMALL, "--out", tmp, "--threads", "1", "--set", "loading.final_strain=0.002",
                            "--set", "output.figures=false"], stdout=full, stderr=subprocess.PIPE, text=True,
                           timeout=600)
    check(p.returncode == 5 and "the report could not be written to stdout" in p.stderr, f"{p.returncode} {p.stderr}")
    with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
        check(f.attrs["status"].decode() == "completed" and f.attrs["analysis"].decode() == "complete", "results")
    for wrong, meant in (("material.frction", "material.friction"), ("bonds.friction", "material.friction"),
                         ("platen.top_velocity", "platens.top_velocity")):
        code, out, err = run(binary, "validate", SMALL, "--set", f"{wrong}=0.3")
        check(code == 1 and f"did you mean '{meant}'" in err, f"{wrong}: {err}")
    code, out, err = run(binary, "validate", SMALL, "--set", "zzz.qqq=1")
    check(code == 1 and "did you mean" not in err, f"nothing near zzz.qqq: {err}")
    print(f"stdout on /dev/full: exit 5, {p.stderr.strip().splitlines()[-1][:120]}; misspelt keys answered")


def test_figures_without_data(binary, tmp):
    """Runs that reach no snapshot strain, or break no bond, still get every figure, each saying what it lacks."""
    cases = {"two bonded spheres as shipped": ("cases/scenes/two_bonded_spheres.toml",),
             "small pack to strain 0.0008": (SMALL, "--set", "loading.final_strain=0.0008"),
             "a run of no step": (SMALL, "--set", "loading.end_time=1e-20")}
    for k, (what, args) in enumerate(cases.items()):
        out_dir = f"{tmp}_{k}"
        code, out, err = run(binary, "run", *args, "--out", out_dir, "--threads", "1")
        check(code == 0, f"{what}: exit {code}\n{err}")
        check("could not be drawn" not in err and "Traceback" not in err and "text cut off" not in err,
              f"{what}: {err}")
        missing = [n for n in FIGURE_FILES if not os.path.exists(os.path.join(out_dir, "figures", n))]
        check(not missing, f"{what}: figures missing: {missing}")
    print(f"every one of the {len(FIGURE_FILES)} figures written for: {', '.join(cases)}")


if __name__ == "__main__":
    sys.exit(main({name[5:]: fn for name, fn in globals().items() if name.startswith("test_")}))
