#!/usr/bin/python3
"""End-to-end checks of the aedem binary and its results.h5.

Usage: test_runs.py AEDEM_BINARY TEST_NAME   (run from the source folder)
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

SMALL = "cases/scenes/small_pack.toml"


def run(binary, *args, timeout=600):
    p = subprocess.run([binary, *args], capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def check(cond, message):
    if not cond:
        raise AssertionError(message)


def stable_limit(binary, case):
    code, out, err = run(binary, "validate", case)
    check(code == 0, f"validate failed: {err}")
    return float(re.search(r"limit ([0-9.e+-]+) s", out).group(1))


def all_finite(path):
    bad = []
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and obj.dtype.kind == "f" and not np.all(np.isfinite(obj[()])):
                bad.append(name)
        f.visititems(visit)
    return bad


def test_instability(binary, tmp):
    limit = stable_limit(binary, SMALL)
    dt = 1.5 * limit
    code, out, err = run(binary, "run", SMALL, "--out", tmp, "--force", "--set", f"integration.dt={dt:.6e}")
    check(code == 3, f"forced run at 1.5x the limit: exit {code}, expected 3\n{err}")
    check("numerical instability" in err, f"no instability message: {err}")
    path = os.path.join(tmp, "results.h5")
    bad = all_finite(path)
    check(not bad, f"non-finite values written: {bad}")
    with h5py.File(path, "r") as f:
        check(f.attrs["status"].decode().startswith("stopped: numerical instability"), "status not recorded")
    print(f"forced dt {dt:.4g} s (1.5 x limit {limit:.4g} s): exit 3, {err.strip().splitlines()[-1][:160]}")


def test_refusal(binary, tmp):
    limit = stable_limit(binary, SMALL)
    code, out, err = run(binary, "run", SMALL, "--out", tmp, "--set", f"integration.dt={1.5 * limit:.6e}")
    check(code == 1, f"unforced run above the limit: exit {code}")
    check("integration.dt" in err and "above the stable limit" in err and "--force" in err, err)
    check(not os.path.exists(os.path.join(tmp, "results.h5")), "results written although refused")
    print(err.strip())


DOCUMENTED = {
    "parameters/case_text": "text", "parameters/case_file": "text", "parameters/resolved_config": "text",
    "parameters/version": "text", "parameters/argv": "text", "parameters/kernel": "text",
    "parameters/seed": "1", "parameters/threads": "1",
    "parameters/derived/particle_count": "1", "parameters/derived/bond_count": "1",
    "parameters/derived/dt": "s", "parameters/derived/dt_critical": "s",
    "particles/specimen/id": "1", "particles/specimen/radius": "m", "particles/specimen/mass": "kg",
    "particles/specimen/initial_position": "m", "particles/specimen/motion": "1",
    "connectivity/bonds": "1", "bonds/id": "1", "bonds/tensile_strength": "Pa", "bonds/shear_strength": "Pa",
    "bonds/disk_radius": "m", "bonds/rest_distance": "m",
}
OBSERVABLES = {"strain": "1", "stress_top": "Pa", "stress_bottom": "Pa", "bonds_broken": "1",
               "bond_strain_energy": "J", "contact_strain_energy": "J", "kinetic_energy": "J",
               "platen_work": "J", "bond_count": "1", "contact_count": "1"}
BREAKS = {"step": "1", "time": "s", "bond": "1", "i": "1", "j": "1", "x": "m", "y": "m", "z": "m",
          "mode": "1", "sigma": "Pa", "tau": "Pa", "energy": "J"}


AE_EVENTS = {"id": "1", "start_time": "s", "end_time": "s", "start_strain": "1", "break_count": "1",
             "particle_count": "1", "x": "m", "y": "m", "z": "m", "energy": "J", "energy_max": "J",
             "tensile": "1", "shear": "1", "magnitude": "1", "break_event": "1"}


def unit(ds):
    u = ds.attrs["unit"]
    return u.decode() if isinstance(u, bytes) else u


def test_layout(binary, tmp):
    code, out, err = run(binary, "run", SMALL, "--out", tmp, "--threads", "2", "--set", "loading.final_strain=0.004",
                         "--set", "bonds.tensile_strength_mean=20e6")
    check(code == 0, f"run failed: {err}")
    with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
        for path, u in DOCUMENTED.items():
            check(path in f, f"missing {path}")
            check(unit(f[path]) == u, f"{path}: unit {unit(f[path])}, expected {u}")
        for name, u in OBSERVABLES.items():
            for col, cu in (("step", "1"), ("time", "s"), ("value", u)):
                ds = f[f"observables/{name}/{col}"]
                check(unit(ds) == cu, f"observables/{name}/{col}: unit {unit(ds)}")
            check(len(f[f"observables/{name}/value"]) == len(f["observables/strain/value"]), name)
        for name, u in BREAKS.items():
            check(unit(f[f"events/breaks/{name}"]) == u, f"events/breaks/{name}")
        n = len(f["events/breaks/time"])
        check(n > 0, "a weakened specimen compressed to 0.004 should break bonds")
        check(all(len(f[f"events/breaks/{c}"]) == n for c in BREAKS), "break columns differ in length")
        check(f["parameters/threads"][0] == 2, "threads not stored")
        check(f["parameters/seed"][0] == 7, "seed not stored")
        resolved = f["parameters/resolved_config"][()].decode()
        check("tensile_strength_mean = 20000000" in resolved, "override missing from the resolved config")
        check("--set bonds.tensile_strength_mean=20e6" in f["parameters/argv"][()].decode(), "argv")
        check(f["h5md"].attrs["version"].decode() == "1.1", "h5md version")
        strain = f["observables/strain/value"][()]
        stress = f["observables/stress_top/value"][()]
        check(np.all(np.diff(strain) > 0), "strain must grow monotonically")
        check(abs(strain[-1] - 0.004) < 1e-6, f"final strain {strain[-1]}")
        check(stress.max() > 1e6, "no stress measured")
        # the break log's bonds are real bonds and their ends match the connectivity
        ends = f["connectivity/bonds"][()]
        b = f["events/breaks/bond"][()]
        check(np.array_equal(ends[b, 0], f["events/breaks/i"][()]) and np.array_equal(ends[b, 1], f["events/breaks/j"][()]),
              "break records do not match /connectivity/bonds")
        check(len(np.unique(b)) == n, "a bond broke twice")
        # AE post-processing written back into the file
        for name, u in AE_EVENTS.items():
            check(unit(f[f"events/ae/{name}"]) == u, f"events/ae/{name}")
        ne = len(f["events/ae/id"])
        check(0 < ne <= n, f"{ne} events from {n} breaks")
        check(f["events/ae/break_count"][()].sum() == n, "every break belongs to one event")
        check(len(f["events/ae/break_event"]) == n, "break_event")
        check(np.allclose(f["events/ae/magnitude"][()], 2 / 3 * (np.log10(f["events/ae/energy"][()]) - 4.8)), "eq. 5")
        for name in ("magnitude", "count", "cumulative_count", "b_mle", "b_lsq", "mc", "b_mle_shi_bolt_sigma"):
            check(f"analysis/gutenberg_richter/{name}" in f, name)
        for name in ("strain_by_count", "stress_by_count", "strain_by_energy", "stress_by_energy"):
            check(f"analysis/kaiser/{name}" in f, name)
        cum = f["analysis/ae_series/cumulative_count"][()]
        check(cum[-1] == ne and np.all(np.diff(cum) >= 0), "cumulative AE count")
        check(abs(f["analysis/ae_series/cumulative_energy"][-1] - f["events/ae/energy"][()].sum()) < 1e-12, "AE energy")
        check(unit(f["analysis/ae_series/energy_rate"]) == "J/s", "energy rate unit")
        print(f"layout ok: {len(strain)} samples, {n} breaks, {ne} AE events, stress max {stress.max() / 1e6:.2f} MPa")


def test_two_spheres(binary, tmp):
    code, out, err = run(binary, "run", "cases/scenes/two_bonded_spheres.toml", "--out", tmp)
    check(code == 0, err)
    with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
        check(len(f["events/breaks/time"]) == 1, "expected exactly one break")
        sigma_c = f["bonds/tensile_strength"][0]
        sigma = f["events/breaks/sigma"][0]
        check(f["events/breaks/mode"][0] == 0, "expected a tensile break")
        check(2.0 * sigma_c < sigma < 2.0 * sigma_c * 1.001, f"break at {sigma:.4g} Pa, sigma_c {sigma_c:.4g} Pa")
        print(f"two spheres: tensile break at sigma = {sigma / sigma_c:.6f} sigma_c")


def test_sphere_rests_on_platen(binary, tmp):
    code, out, err = run(binary, "run", "cases/scenes/sphere_drop.toml", "--out", tmp, "--set", "loading.end_time=0.4")
    check(code == 0, err)
    with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
        m = f["particles/specimen/mass"][0]
        area = f["parameters/derived/loaded_area"][0]
        stress = f["observables/stress_bottom/value"][()]
        ke = f["observables/kinetic_energy/value"][()]
        weight = m * 9.81 / area
        check(abs(stress[-1] - weight) < 0.01 * weight, f"resting stress {stress[-1]:.6g} Pa, weight/area {weight:.6g} Pa")
        check(ke[-1] < 1e-6 * ke[0], f"still moving: {ke[-1]} J")
        print(f"sphere at rest: platen stress {stress[-1]:.6g} Pa = weight/area {weight:.6g} Pa")


def test_killed_run_is_readable(binary, tmp):
    p = subprocess.Popen([binary, "run", "cases/ji2013_uniaxial.toml", "--out", tmp, "--set", "output.interval_steps=50"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    path = os.path.join(tmp, "results.h5")
    deadline = time.time() + 120
    # wait until a few samples are in, then kill without warning
    while time.time() < deadline:
        time.sleep(1.0)
        try:
            with h5py.File(path, "r") as f:
                if len(f["observables/strain/value"]) >= 5:
                    break
        except (OSError, KeyError):
            pass
    p.send_signal(signal.SIGKILL)
    p.wait()
    with h5py.File(path, "r") as f:
        n = len(f["observables/strain/value"])
        check(n >= 5, f"only {n} samples readable after kill -9")
        check(len(f["observables/stress_top/value"]) >= n - 1, "series lengths")
        check(f["parameters/case_text"][()].decode().startswith("# Ji & Di"), "case text")
        print(f"killed run: {n} samples readable by h5py while running and after kill -9")


def test_lab_catalogue(binary, tmp):
    """aedem analyze on a CSV catalogue with a known b value (exponential magnitudes, b = 1.2)."""
    os.makedirs(tmp)
    rng = np.random.default_rng(5)
    n = 3000
    m = np.round((-4.05 - np.log10(1 - rng.random(n)) / 1.2) * 10) / 10
    t = np.sort(rng.random(n)) * 100.0
    csv = os.path.join(tmp, "lab.csv")
    with open(csv, "w") as fh:
        fh.write("time,x,y,z,magnitude,strain,stress\n")
        for k in range(n):
            fh.write(f"{t[k]},{rng.random()},{rng.random()},{rng.random()},{m[k]},{t[k] * 1e-4},{t[k] * 1e6}\n")
    code, out, err = run(binary, "analyze", csv, "--out", tmp)
    check(code == 0, err)
    with h5py.File(os.path.join(tmp, "analysis.h5"), "r") as f:
        b = f["analysis/gutenberg_richter/b_mle"][0]
        s = f["analysis/gutenberg_richter/b_mle_shi_bolt_sigma"][0]
        check(len(f["events/ae/id"]) == n, "a catalogue is not clustered by default")
        check(abs(b - 1.2) < 3 * s + 0.03, f"b = {b} +- {s}, expected 1.2")
    code, out, err = run(binary, "analyze", os.path.join(tmp, "missing.csv"))
    check(code == 1 and "missing.csv" in err, "missing catalogue")
    print(f"lab catalogue: b = {b:.3f} +- {s:.3f} (true 1.2)")


def series_of(path):
    out = {}
    with h5py.File(path, "r") as f:
        for group in ("observables", "events/breaks", "events/ae"):
            def visit(name, obj, group=group):
                if isinstance(obj, h5py.Dataset):
                    out[f"{group}/{name}"] = obj[()]
            f[group].visititems(visit)
    return out


def test_determinism(binary, tmp):
    """Same case, seed and thread count: bitwise-identical series (breaks included)."""
    args = ["--set", "bonds.tensile_strength_mean=20e6", "--set", "loading.final_strain=0.004"]
    runs = {}
    for name, threads in (("a", 2), ("b", 2), ("c", 1)):
        code, out, err = run(binary, "run", SMALL, "--out", f"{tmp}_{name}", "--threads", str(threads), *args)
        check(code == 0, err)
        runs[name] = series_of(f"{tmp}_{name}/results.h5")
    a, b, c = runs["a"], runs["b"], runs["c"]
    check(a.keys() == b.keys(), "different datasets")
    for k in a:
        check(np.array_equal(a[k], b[k]), f"{k} differs between two identical 2-thread runs")
    n = len(a["events/breaks/time"])
    check(n > 0, "no breaks to compare")
    # 1 thread sums forces in another order: round-off, which the breakage cascade may amplify
    diff = max(float(np.max(np.abs(a[k] - c[k]))) / max(float(np.max(np.abs(a[k]))), 1e-300)
               for k in a if k.startswith("observables") and len(a[k]) == len(c[k]))
    print(f"determinism: 2 x 2 threads bitwise identical ({len(a)} datasets, {n} breaks); "
          f"1 vs 2 threads: largest relative difference {diff:.2e}, breaks {len(c['events/breaks/time'])} vs {n}")


def test_kaiser_cyclic(binary, tmp):
    """Two load-unload cycles on the small pack: the platen reverses, the Felicity ratios are written."""
    code, out, err = run(binary, "run", "cases/scenes/kaiser_cyclic_small.toml", "--out", tmp)
    check(code == 0, err)
    with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
        strain = f["observables/strain/value"][()]
        stress = 0.5 * (f["observables/stress_top/value"][()] + f["observables/stress_bottom/value"][()])
        loading = f["observables/loading/value"][()]
        cycle = f["observables/cycle/value"][()]
        check(set(np.unique(cycle)) == {0.0, 1.0, 2.0}, f"cycles {np.unique(cycle)}")
        down = loading < 0
        check(down.any() and np.all(np.diff(strain)[down[1:] & down[:-1]] < 0), "strain must fall while unloading")
        check(abs(strain.max() - 0.0012) < 1e-5, f"end strain {strain.max()}")
        fr = f["analysis/felicity/ratio"][()]
        prev = f["analysis/felicity/previous_max_stress"][()]
        check(len(fr) == 2, f"{len(fr)} reloads")
        check(np.all(prev > 0) and prev[1] >= prev[0], "previous maxima")
        check(f["analysis/felicity/events_on_leg"][1] > 0, "AE on the second reload")
        print(f"cyclic: Felicity ratios {fr}, previous maxima {prev / 1e6} MPa")


TESTS = {name[5:]: fn for name, fn in globals().items() if name.startswith("test_")}


def main():
    binary, name = os.path.abspath(sys.argv[1]), sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        TESTS[name](binary, os.path.join(tmp, "out"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
