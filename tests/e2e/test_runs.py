#!/usr/bin/python3
"""End-to-end checks of the aedem binary and its results.h5.

Usage: test_runs.py AEDEM_BINARY TEST_NAME   (run from the source folder)
"""
import json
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
    """The run's data that are not finite. The AE statistics are left out: a value they cannot compute (a b value
    without events, the onset of a run without breaks) is NaN by design (docs/ae.md)."""
    bad = []
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if name.startswith(("analysis/", "events/ae/")):
                return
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


def test_plausibility(binary, tmp):
    """Valid values a user rarely means: a modulus and a strength given in GPa and MPa as Pa, a platen at 30 m/s,
    a strength sd above a third of its mean, a key of another loading mode than the case's each warn naming the key
    (and the likely unit); a box far too large for
    its spheres is refused; the warnings are stored in /parameters/warnings, and --quiet-warnings keeps them off
    stderr only; the case as shipped warns of nothing."""
    wrong = [("material.youngs_modulus=30", "material.youngs_modulus", "meant 30 GPa"),
             ("bonds.tensile_strength_mean=100", "bonds.tensile_strength_mean", "meant 100 MPa"),
             ("platens.top_velocity=30", "platens.top_velocity", "wave crossings"),
             ("bonds.shear_strength_sd=90e6", "bonds.shear_strength_sd", "drawn again"),
             ("loading.unload_velocity=0.1", "loading.unload_velocity", "not used by \"monotonic\"")]
    for setting, key, says in wrong:
        code, out, err = run(binary, "validate", SMALL, "--set", setting)
        check(code == 0, f"{setting}: a warning, not a refusal: {err}")
        line = next((l for l in err.splitlines() if "warning" in l and key in l), "")
        check(says in line and setting in line, f"{setting}: no warning naming {key} and '{says}': {err}")
        print(line)
    code, out, err = run(binary, "validate", SMALL, "--set", "specimen.box=[4, 4, 4]")
    check(code == 1 and "specimen.box" in err and "solid fraction" in err, f"a 4 m box: {code} {err}")
    print(err.strip())
    code, out, err = run(binary, "validate", SMALL)
    check(code == 0 and "warning" not in err, f"the small pack warns: {err}")
    code, out, err = run(binary, "validate", "cases/ji2013_uniaxial.toml")
    check(code == 0 and "warning" not in err, f"the paper case warns: {err}")
    for quiet in (False, True):
        code, out, err = run(binary, "run", SMALL, "--out", tmp, "--overwrite", "--set", "loading.final_strain=0.0002",
                             "--set", "output.figures=false", "--set", "material.youngs_modulus=30",
                             *(["--quiet-warnings"] if quiet else []))
        check(code == 0, err)
        check(("material.youngs_modulus" in err) != quiet, f"quiet {quiet}: {err}")
        with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
            stored = f["parameters/warnings"][()].decode()
            modulus = f["analysis/specimen/elastic_modulus"][0]
        check("material.youngs_modulus" in stored and "meant 30 GPa" in stored, f"stored: {stored!r}")
        # a specimen the platens never loaded has no modulus: NaN and said so, not 0 GPa
        check(np.isnan(modulus) and "not measurable" in out and "0 GPa" not in out, f"E {modulus}:\n{out}")


DOCUMENTED = {
    "parameters/case_text": "text", "parameters/case_file": "text", "parameters/resolved_config": "text",
    "parameters/version": "text", "parameters/argv": "text", "parameters/kernel": "text",
    "parameters/test_kind": "text", "parameters/warnings": "text",
    "parameters/seed": "1", "parameters/threads": "1", "parameters/case_sha256": "text",
    "parameters/derived/particle_count": "1", "parameters/derived/bond_count": "1",
    "parameters/derived/dt": "s", "parameters/derived/dt_critical": "s",
    "particles/specimen/id": "1", "particles/specimen/radius": "m", "particles/specimen/mass": "kg",
    "particles/specimen/initial_position": "m", "particles/specimen/motion": "1",
    "connectivity/bonds": "1", "bonds/id": "1", "bonds/tensile_strength": "Pa", "bonds/shear_strength": "Pa",
    "bonds/disk_radius": "m", "bonds/rest_distance": "m",
}
OBSERVABLES = {"strain": "1", "stress_top": "Pa", "stress_bottom": "Pa", "bonds_broken": "1",
               "bond_strain_energy": "J", "contact_strain_energy": "J", "kinetic_energy": "J",
               "platen_work": "J", "bond_count": "1", "contact_count": "1",
               "viscous_loss": "J", "friction_loss": "J", "damage_loss": "J", "broken_bond_energy": "J", "rolling_loss": "J",
               "twisting_loss": "J",
               "energy_residual": "J", "gauge_axial_strain": "1", "lateral_strain_x": "1", "lateral_strain_y": "1",
               "volumetric_strain": "1"}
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
    # the thread governor's account: the log's line and the same text in the file, shares adding up to 100 %
    used = re.search(r"^threads +(2 threads (\d+) %, 1 thread (\d+) % of the steps; \d+ switch(es)?)$", out, re.M)
    check(used is not None, f"no thread account in the log:\n{out}")
    check(abs(int(used.group(2)) + int(used.group(3)) - 100) <= 1, used.group(1))
    with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
        check(f["parameters/threads_used_0"][()].decode() == used.group(1), "threads_used_0 differs from the log")
        check(f["parameters/test_kind"][()].decode() == "uniaxial_compression", "test_kind of a platen test")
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
        check(f.attrs["analysis"].decode() == "complete", "the AE analysis says it completed")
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
        which = f["events/ae/magnitude"].attrs["energy"]
        which = which.decode() if isinstance(which, bytes) else which
        check(which == "energy_max", f"default magnitude energy: {which}")  # the paper's dE_Kmax
        check(np.allclose(f["events/ae/magnitude"][()], 2 / 3 * (np.log10(f["events/ae/energy_max"][()]) - 4.8)), "eq. 5")
        check(np.all(f["events/ae/energy_max"][()] <= f["events/ae/energy"][()] * (1 + 1e-12)), "largest break <= sum")
        for name in ("magnitude", "count", "cumulative_count", "b_mle", "b_lsq", "mc", "b_mle_shi_bolt_sigma"):
            check(f"analysis/gutenberg_richter/{name}" in f, name)
        for name in ("strain_by_count", "stress_by_count", "strain_by_energy", "stress_by_energy"):
            check(f"analysis/kaiser/{name}" in f, name)
        cum = f["analysis/ae_series/cumulative_count"][()]
        check(cum[-1] == ne and np.all(np.diff(cum) >= 0), "cumulative AE count")
        check(abs(f["analysis/ae_series/cumulative_energy"][-1] - f["events/ae/energy"][()].sum()) < 1e-12, "AE energy")
        check(unit(f["analysis/ae_series/energy_rate"]) == "J/s", "energy rate unit")
        # the specimen's interior gauges: the printed Poisson ratio is the stored one, and the wave speeds used it
        nu = float(f["analysis/specimen/poisson_ratio"][0])
        printed = re.search(r"^gauges +Poisson ratio ([0-9.]+), modulus ([0-9.]+) GPa", out, re.M)
        check(printed is not None and abs(float(printed.group(1)) - nu) < 6e-4, f"Poisson ratio {nu} vs the log:\n{out}")
        check(0.1 < nu < 0.4, f"Poisson ratio {nu} of a bonded sphere pack")
        check(abs(float(printed.group(2)) - f["analysis/specimen/gauge_modulus"][0] / 1e9) < 0.01, "gauge modulus")
        check(f["analysis/specimen/poisson_ratio_for_wave_speeds"][0] == nu, "Vs did not use the measured ratio")
        vol = f["observables/volumetric_strain/value"][()]
        parts = sum(f[f"observables/{c}/value"][()] for c in ("gauge_axial_strain", "lateral_strain_x", "lateral_strain_y"))
        check(np.allclose(vol, parts, rtol=0, atol=1e-15), "volumetric strain is the gauges' sum")
        print(f"layout ok: {len(strain)} samples, {n} breaks, {ne} AE events, stress max {stress.max() / 1e6:.2f} MPa, "
              f"nu {nu:.3f}")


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

    # as laboratories export them: an event id and other columns, energy and magnitude both, no strain or stress;
    # into a folder that does not exist yet, with figures
    lab = os.path.join(tmp, "exported.csv")
    energy = 10 ** (1.5 * m + 4.8) * 1.01  # 1 % off: 0.0029 in magnitude
    with open(lab, "w") as fh:
        fh.write("event_id,time,x,y,z,energy,magnitude,amplitude_dB,channel\n")
        for k in range(n):
            fh.write(f"ev{k},{t[k]},{rng.random()},{rng.random()},{rng.random()},{energy[k]},{m[k]},{50 + k % 7},ch{k % 4}\n")
    out_dir = os.path.join(tmp, "new_analysis")  # created, as run creates its --out
    code, out, err = run(binary, "analyze", lab, "--out", out_dir)
    check(code == 0, err)
    check("event_id, amplitude_dB, channel" in out, f"extra columns listed: {out}")
    check("from the 'magnitude' column" in out and "differ by 0.00" in out, f"which column the magnitudes came from: {out}")
    check("strain 0.0" not in out and "Vs = 0" not in out and "no strain column" in out, f"catalogue terms: {out}")
    check("text cut off" not in err, f"a catalogue figure cut a text off: {err}")
    for name in ("fig8_frequency_magnitude.png", "b_value_series.png", "ae_series.png"):
        check(os.path.getsize(os.path.join(out_dir, "figures", name)) > 10000, f"catalogue figure {name}")
    with h5py.File(os.path.join(out_dir, "analysis.h5"), "r") as f:
        check([c.decode() for c in f["catalogue/event_id"][:3]] == ["ev0", "ev1", "ev2"], "extra column kept")
        check(abs(f["analysis/gutenberg_richter/b_mle"][0] - b) < 1e-9, "the magnitudes, not the energies, are used")
        d = f["catalogue/energy_magnitude_difference"][0]
        check(abs(d - 2 / 3 * np.log10(1.01)) < 1e-6, f"energy cross-check {d}")
        check(np.isnan(f["analysis/kaiser/strain_by_count"][0]) and np.isfinite(f["analysis/kaiser/time_by_count"][0]),
              "no strain column: the onset strain is NaN, its time is known")
        check(f["analysis/kaiser/valid"][0] == 1 and f["analysis/gutenberg_richter/valid"][0] == 1, "validity flags")
    code, out, err = run(binary, "analyze", lab, "--out", out_dir)
    check(code == 1 and "--overwrite" in err, "an existing analysis is not replaced without --overwrite")

    # too few events for a b value: NaN and the reason, never a 0 that reads like a result
    few = os.path.join(tmp, "few.csv")
    with open(few, "w") as fh:
        fh.write("time,x,y,z,magnitude\n")
        for k in range(4):
            fh.write(f"{k},0,0,0,{-3 + 0.1 * k}\n")
    code, out, err = run(binary, "analyze", few, "--out", os.path.join(tmp, "few"))
    check(code == 0, err)
    check("not computable" in out, f"summary of an uncomputable b: {out}")
    with h5py.File(os.path.join(tmp, "few", "analysis.h5"), "r") as f:
        g = f["analysis/gutenberg_richter"]
        rule = g["valid"].attrs["rule"]
        check(g["valid"][0] == 0 and "below the 10" in (rule.decode() if isinstance(rule, bytes) else rule),
              "the fit says it is not valid")
        check(g["events_above_mc"][0] < 2, f"{g['events_above_mc'][0]} events above Mc")
        for name in ("b_mle", "b_mle_shi_bolt_sigma", "b_mle_bootstrap_low", "b_mle_bootstrap_high", "a_mle"):
            check(np.isnan(g[name][0]), f"{name} = {g[name][0]} from one event above Mc")
    print("lab catalogue as exported: extra columns kept, magnitude used and energy cross-checked, NaN where uncomputable")


def text_attr(obj, name):
    v = obj.attrs[name]
    return v.decode() if isinstance(v, bytes) else str(v)


def test_lab_exports(binary, tmp):
    """Catalogues as acquisition systems export them, each with a known b: a Mistras-style header in us, mm, dB and
    aJ (energies whose eq. 5 magnitudes have b = 1.1), clustered by --lc in metres; an amplitude-only Vallen-style
    export (M = A_dB / 20, b = 0.9); relative magnitudes from -1 (b = 1.3) in an upper-case B.CSV, whose energies
    are written as 10^(1.5 M), never joules; a header without a time and a unit that is not a length refused
    naming what was found and what is accepted."""
    os.makedirs(tmp)
    rng = np.random.default_rng(17)
    n = 4000

    def magnitudes(b, m0):  # exponential above m0, on the analysis's 0.1 bins
        return np.round((m0 - 0.05 - np.log10(1 - rng.random(n)) / b) * 10) / 10

    def b_of(folder):
        with h5py.File(os.path.join(folder, "analysis.h5"), "r") as f:
            g = f["analysis/gutenberg_richter"]
            return g["b_mle"][0], g["b_mle_shi_bolt_sigma"][0], len(f["events/ae/id"])

    t = np.sort(rng.random(n)) * 100.0  # s
    # Mistras AEwin-like: every 10th hit recorded again 1 mm away at the same time with half the energy
    m = magnitudes(1.1, -9.0)
    e_aj = 10 ** (1.5 * m + 4.8) * 1e18
    mistras = os.path.join(tmp, "mistras.csv")
    with open(mistras, "w") as fh:
        fh.write("Time(us),X(mm),Y(mm),Z(mm),Amp(dB),Energy(aJ),Counts,Channel\n")
        for k in range(n):
            x, y, z = rng.random(3) * 50
            fh.write(f"{t[k] * 1e6:.3f},{x:.3f},{y:.3f},{z:.3f},{60 + k % 20},{e_aj[k]:.6e},{k % 50},{k % 8}\n")
            if k % 10 == 0:
                fh.write(f"{t[k] * 1e6:.3f},{x + 1:.3f},{y:.3f},{z:.3f},55,{e_aj[k] / 2:.6e},3,{(k + 1) % 8}\n")
    out_dir = os.path.join(tmp, "mistras")
    code, out, err = run(binary, "analyze", mistras, "--out", out_dir, "--lc", "0.002", "--tc", "1e-6")
    check(code == 0, err)
    b, sigma, events = b_of(out_dir)
    check(events == n, f"{events} events: the 1 mm neighbours are one event only if mm became metres")
    check(abs(b - 1.1) < 3 * sigma + 0.03, f"Mistras-style: b = {b} +- {sigma}, expected 1.1")
    check("'Energy(aJ)' column (eq. 5 of the energy in J)" in out and "Amp(dB), Counts, Channel" in out, out)
    with h5py.File(os.path.join(out_dir, "analysis.h5"), "r") as f:
        check(f["analysis/kaiser/time_by_count"][0] < 100.0, "times in us read as seconds")
        check(text_attr(f["events/ae/energy"], "unit") == "J", "energies in J")
    print(f"Mistras-style export: b = {b:.3f} +- {sigma:.3f} (true 1.1), {events} events from {n + n // 10} hits")

    # Vallen-like, amplitude only
    m = magnitudes(0.9, 2.5)
    vallen = os.path.join(tmp, "vallen.txt")
    with open(vallen, "w") as fh:
        fh.write("DSET,Time [s],A [dB],X [mm],Y [mm],Z [mm],Chan\n")
        for k in range(n):
            fh.write(f"{k + 1},{t[k]:.6f},{20 * m[k]:.1f},{rng.random() * 50:.2f},{rng.random() * 50:.2f},"
                     f"{rng.random() * 100:.2f},{k % 6}\n")
    out_dir = os.path.join(tmp, "vallen")
    code, out, err = run(binary, "analyze", vallen, "--out", out_dir)
    check(code == 0, err)
    b, sigma, events = b_of(out_dir)
    check(abs(b - 0.9) < 3 * sigma + 0.03, f"amplitudes: b = {b} +- {sigma}, expected 0.9")
    check("'A [dB]' column (M = A / 20" in out and "relative, not joules" in out, out)
    print(f"amplitude-only export: b = {b:.3f} +- {sigma:.3f} (true 0.9)")

    # relative magnitudes, an upper-case extension
    m = magnitudes(1.3, -1.0)
    upper = os.path.join(tmp, "B.CSV")
    with open(upper, "w") as fh:
        fh.write("t,x,y,z,Mag\n")
        for k in range(n):
            fh.write(f"{t[k]},{rng.random()},{rng.random()},{rng.random()},{m[k]}\n")
    out_dir = os.path.join(tmp, "relative")
    code, out, err = run(binary, "analyze", upper, "--out", out_dir)
    check(code == 0, err)
    b, sigma, events = b_of(out_dir)
    check(abs(b - 1.3) < 3 * sigma + 0.03, f"relative magnitudes: b = {b} +- {sigma}, expected 1.3")
    with h5py.File(os.path.join(out_dir, "analysis.h5"), "r") as f:
        energy, mags = f["events/ae/energy"][()], f["events/ae/magnitude"][()]
        check(text_attr(f["events/ae/energy"], "unit") == "1" and
              "not joules" in text_attr(f["events/ae/energy"], "relative"), "relative magnitudes give relative energies")
        check(np.allclose(energy, 10 ** (1.5 * mags), rtol=1e-9) and energy.max() < 10 ** (1.5 * 3.5),
              f"energies {energy.max():.3g} are 10^(1.5 M), not 10^(1.5 M + 4.8) J")
        check(text_attr(f["analysis/ae_series/cumulative_energy"], "unit") == "1", "the cumulative energy is relative")

    # refusals that say what was found and what is accepted
    for header, says in (("Tijd,X,Y,Z,Energy", ["missing column 'time'", "found 'Tijd'", "arrival"]),
                         ("time,X(ft),y,z,energy", ["'ft' is not a unit of the x", "mm"]),
                         ("time,x,y,z,counts", ["no column for the magnitudes", "found 'time'", "amplitude"])):
        bad = os.path.join(tmp, "bad.csv")
        with open(bad, "w") as fh:
            fh.write(header + "\n1,0,0,0,1\n")
        code, out, err = run(binary, "analyze", bad, "--out", os.path.join(tmp, "bad"), "--overwrite")
        check(code == 1 and all(w in err for w in says) and "bad.csv:1" in err, f"{header}: {code} {err}")
        print(err.strip().splitlines()[0][:150])


def test_energy_balance(binary, tmp):
    """A weakened pack compressed through its failure: the budget closes."""
    code, out, err = run(binary, "run", SMALL, "--out", tmp, "--threads", "2", "--set", "loading.final_strain=0.01",
                         "--set", "bonds.tensile_strength_mean=20e6", "--set", "output.figures=false",
                         "--set", "sensors.count=12", "--set", "ae.kinetic_magnitude=true",
                         "--set", "ae.dynamic_moments=true", "--set", "ae.softening_onsets=true")
    check(code == 0, f"run failed: {err}")
    with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
        # Hazzard & Young kinetic magnitudes of the same run: every break watched once
        rows = f["events/breaks_kinetic/break"][()]
        nb = len(f["events/breaks/time"])
        check(np.array_equal(np.sort(rows), np.arange(nb)), "each break watched exactly once")
        ek = f["events/ae/kinetic_energy"][()]
        check(np.all(ek >= 0) and np.mean(ek > 0) > 0.5, f"kinetic energies: {np.mean(ek > 0)} positive")
        mk = f["events/ae/magnitude_kinetic"][()]
        check(np.allclose(mk[ek > 0], 2 / 3 * (np.log10(ek[ek > 0]) - 4.8)), "eq. 5 on the kinetic energy")
        check("definition" in f["events/ae/magnitude_kinetic"].attrs, "the magnitude says its definition")
        print(f"kinetic magnitudes: {np.sum(ek > 0)} of {len(ek)} events, median kinetic / strain energy "
              f"{np.median(ek[ek > 0] / f['events/ae/energy'][()][ek > 0]):.3g}, b (MLE) "
              f"{f['analysis/gutenberg_richter_kinetic/b_mle'][0]:.3f}")
        # the virtual sensors of the same run (paper Fig. 9)
        ke = f["sensors/kinetic_energy/value"][()]
        check(ke.shape[1] == 12 and len(f["sensors/particle"]) == 12, f"sensor record shape {ke.shape}")
        check(np.all(np.diff(f["sensors/kinetic_energy/step"][()]) == 10), "a sensor sample every 10 steps")
        check(np.all(ke >= 0) and ke.max() > 0, "kinetic energies")
        ne = len(f["events/ae/id"])
        ev = f["sensors/picks/event"][()]
        check(len(ev) > 0 and np.all((ev >= -1) & (ev < ne)), "picks and their events")
        hits = f["events/ae/sensor_hits"][()]
        check(len(hits) == ne and hits.max() <= 12, "sensor hits per event")
        rate = f["analysis/sensors/detection_rate"][()]
        check(np.all(np.diff(rate) >= 0) and 0 < rate[-1] <= 1, f"detection rate {rate}")
        check(abs(rate[-1] - np.mean(hits > 0)) < 1e-12, "all-sensor rate = events with a hit")
        print(f"sensors: {len(ev)} picks, {np.sum(ev >= 0)} matched; detection rate {rate}")
        vn = f["sensors/normal_velocity/value"][()]
        check(vn.shape == ke.shape and np.all(np.isfinite(vn)) and np.abs(vn).max() > 0, "normal velocity record")
        normal = f["sensors/normal"][()]
        check(np.allclose(np.abs(normal).sum(axis=1), 1.0) and np.allclose(normal[:, 2], 0.0), "face normals")
        faces = np.diff(f["sensors/face_start"][()])
        check(len(faces) == 12 and faces.min() >= 1, f"transducer faces {faces}")
        before = f["analysis/sensors/detection_rate_kinetic_energy"][()]
        check(len(before) == len(rate), "detection rate with the kinetic-energy picker")
        print(f"detection rate, all 12 sensors: {rate[-1]:.3f} (acceleration picks), {before[-1]:.3f} (kinetic energy)")
        # moment tensors from the break log, recomputed here: -sym(F (x) d) summed per event
        br = f["events/breaks/"]
        force = np.c_[br["force_x"][()], br["force_y"][()], br["force_z"][()]]
        branch = np.c_[br["branch_x"][()], br["branch_y"][()], br["branch_z"][()]]
        check(np.all(np.isfinite(force)) and np.all(np.linalg.norm(branch, axis=1) > 0), "released forces and branches")
        of_break = f["events/ae/break_event"][()]
        m = np.zeros((ne, 3, 3))
        for k in range(nb):
            d = -np.outer(force[k], branch[k])
            m[of_break[k]] += 0.5 * (d + d.T)
        mt = f["events/ae/moment_tensor_static"][()]
        check(mt.shape == (ne, 6), f"moment tensor shape {mt.shape}")
        mine = np.c_[m[:, 0, 0], m[:, 1, 1], m[:, 2, 2], m[:, 0, 1], m[:, 0, 2], m[:, 1, 2]]
        check(np.allclose(mt, mine, rtol=1e-9, atol=1e-12 * np.abs(mine).max()), "static tensors = the break log's dipoles")
        ev_eig = np.sort(np.linalg.eigvalsh(m), axis=1)[:, ::-1]
        check(np.allclose(f["events/ae/eigenvalues_static"][()], ev_eig, atol=1e-9 * np.abs(ev_eig).max()), "eigenvalues")
        # the dynamic tensors: every break in one source once; an event's tensor the sum of its sources'
        src = f["events/sources/"]
        first, count, rows = src["first_break"][()], src["break_count"][()], src["breaks"][()]
        check(np.array_equal(np.sort(rows), np.arange(nb)) and count.sum() == nb, "each break in exactly one source")
        check(np.array_equal(first, rows[np.r_[0, np.cumsum(count)[:-1]]]), "a source's first break leads its rows")
        dyn = np.full((ne, 6), np.nan)
        for k, t in enumerate(src["moment_tensor"][()]):
            e_k = of_break[first[k]]
            dyn[e_k] = t if np.isnan(dyn[e_k, 0]) else dyn[e_k] + t
        got = f["events/ae/moment_tensor"][()]
        check(np.array_equal(np.isnan(got[:, 0]), np.isnan(dyn[:, 0])) and
              np.allclose(got[~np.isnan(dyn[:, 0])], dyn[~np.isnan(dyn[:, 0])], rtol=1e-12, atol=0),
              "dynamic tensors = the sums of the events' sources")
        check(b"dynamic" in bytes(f["events/ae/moment_tensor"].attrs["rule"]), "the main tensor says it is the dynamic one")
        full = np.zeros((ne, 3, 3))
        for a_, (i_, j_) in enumerate(((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))):
            full[:, i_, j_] = full[:, j_, i_] = np.nan_to_num(got[:, a_])
        dyn_eig = np.sort(np.linalg.eigvalsh(full), axis=1)[:, ::-1]
        fine = ~np.isnan(got[:, 0])
        check(np.allclose(f["events/ae/eigenvalues"][()][fine], dyn_eig[fine], atol=1e-9 * np.abs(dyn_eig).max()),
              "dynamic eigenvalues")
        iso, clvd, dc = f["events/ae/iso"][()], f["events/ae/clvd"][()], f["events/ae/dc"][()]
        check(np.allclose((np.abs(iso) + np.abs(clvd) + dc)[fine], 100.0), "ISO + CLVD + DC = 100 %")
        m0, mw = f["events/ae/m0"][()], f["events/ae/mw"][()]
        check(np.allclose(mw, 2 / 3 * (np.log10(m0) - 9.1), equal_nan=True), "Hanks-Kanamori")
        kinds = np.bincount(f["events/ae/source_type"][()], minlength=4)
        static = np.bincount(f["events/ae/source_type_static"][()], minlength=4)
        print(f"moment tensors: Mw {np.nanmin(mw):.2f} to {np.nanmax(mw):.2f} from {len(first)} sources; tensile / "
              f"shear / mixed / closing {kinds} (static {static})")
        # the magnitude readings side by side: each the fit of its own group, the summed-energy one recomputed
        r = f["analysis/magnitude_readings/"]
        names = [n.decode() for n in r["reading"][()]]
        check(names == ["largest_break", "event_sum", "kinetic", "moment"], f"readings {names}")
        for k, group in ((0, "gutenberg_richter"), (2, "gutenberg_richter_kinetic"), (3, "gutenberg_richter_mw")):
            g_ = f[f"analysis/{group}/"]
            same = np.array_equal([r["b_mle"][k], r["b_lsq"][k]], [g_["b_mle"][0], g_["b_lsq"][0]], equal_nan=True)
            check(same, f"{names[k]}: its own fit ({r['b_mle'][k]}, {r['b_lsq'][k]} against {g_['b_mle'][0]}, "
                        f"{g_['b_lsq'][0]})")
        summed = 2.0 / 3.0 * (np.log10(f["events/ae/energy"][()]) - 4.8)
        mc = r["mc"][1]
        top = summed[summed >= mc - 0.05 - 1e-9]
        check(abs(r["b_mle"][1] - np.log10(np.e) / (top.mean() - (mc - 0.05))) < 1e-9, "event-sum b by Aki-Utsu")
        print("b by reading (LSQ / MLE): " + ", ".join(f"{n} {r['b_lsq'][k]:.2f} / {r['b_mle'][k]:.2f}"
                                                      for k, n in enumerate(names)))
        # calibration shots: the location's speed is theirs, fitted to their kept picks
        shots = f["analysis/active_source/"]
        d, t, kept = shots["distance"][()], shots["arrival_time"][()], shots["kept"][()].astype(bool)
        slope, t0 = np.polyfit(d[kept], t[kept], 1)
        check(abs(1 / slope - shots["p_wave_speed"][0]) < 1e-6 * shots["p_wave_speed"][0], "shot speed = the line's")
        check(f["analysis/location/p_wave_speed"][0] == shots["p_wave_speed"][0], "location at the shots' speed")
        check(len(set(shots["source"][()])) == min(4, 12), "four shots")
        # softening onsets: once per bond, in time order, never after the bond's break
        so = f["events/softening/"]
        bond, when = so["bond"][()], so["time"][()]
        check(len(np.unique(bond)) == len(bond) and np.all(np.diff(when) >= 0), "one onset per bond, in time order")
        broken = dict(zip(f["events/breaks/bond"][()], f["events/breaks/time"][()]))
        both = [b for b in bond if b in broken]
        check(len(both) > 0 and all(when[bond == b][0] <= broken[b] for b in both), "an onset precedes its break")
        print(f"softening onsets: {len(bond)} bonds ({len(both)} broken since), {len(broken)} breaks")
        for group, catalogue in (("analysis/location/", ne), ("analysis/location_softening/", len(bond))):
            loc = f[group]
            check(set(loc["source"][()]) <= set(range(catalogue)) and np.all(loc["sensors_used"][()] >= 6),
                  f"{group}: sources located from 6 picks or more")
            check(np.all(loc["sensors_used"][()] <= loc["sensors_picked"][()]), f"{group}: used <= picked")
            check(np.all(loc["error"][()] >= 0), "location errors")
            inside = loc["inside"][()].astype(bool)
            check(len(inside) == len(loc["source"]) and loc["located_inside"][0] == inside.sum(),
                  f"{group}: located inside the specimen")
            check(loc["picked"][0] <= loc["isolated"][0] and inside.sum() <= loc["picked"][0], f"{group}: counts")
            if inside.any():
                check(abs(loc["error_median"][0] - np.median(loc["error"][()][inside])) < 1e-12,
                      "median error over the inside ones")
        csv = np.genfromtxt(os.path.join(tmp, "ae_events.csv"), delimiter=",", names=True)
        check(len(csv) == ne and np.allclose(csv["energy_J"], f["events/ae/energy"][()], rtol=1e-8), "ae_events.csv")
        o = {k: f[f"observables/{k}/value"][()] for k in f["observables"]}
        work = o["platen_work"][-1]
        for name in ("viscous_loss", "friction_loss", "damage_loss", "broken_bond_energy"):
            check(np.all(np.diff(o[name]) >= 0), f"{name} must not decrease")
            check(o[name][-1] > 1e-3 * work, f"{name} should be active in this run: {o[name][-1]}")
        breaks = f["events/breaks/energy"][()].sum()
        check(abs(o["broken_bond_energy"][-1] - breaks) <= 1e-9 * breaks, "broken-bond energy = the break log's energies")
        held = o["kinetic_energy"] + o["bond_strain_energy"] + o["contact_strain_energy"]
        lost = o["viscous_loss"] + o["friction_loss"] + o["damage_loss"] + o["broken_bond_energy"]
        # the residual is what it says (the initial energy, unknown here, from the first sample)
        initial = held[0] + lost[0] - o["platen_work"][0] + o["energy_residual"][0]
        check(np.allclose(o["energy_residual"], initial + o["platen_work"] - held - lost, atol=1e-12 * work),
              "energy_residual != input - held - lost")
        worst = np.abs(o["energy_residual"]).max() / work
        print(f"energy balance: platen work {work:.4g} J, residual at end {o['energy_residual'][-1]:.3g} J "
              f"({100 * o['energy_residual'][-1] / work:.3f} %), worst {100 * worst:.3f} %; losses: viscous "
              f"{o['viscous_loss'][-1]:.3g}, friction {o['friction_loss'][-1]:.3g}, damage {o['damage_loss'][-1]:.3g}, "
              f"broken bonds {o['broken_bond_energy'][-1]:.3g} J")
        check(abs(o["energy_residual"][-1]) < 0.01 * work, "residual above 1 % of the platen work")
    # local damping takes its share into the viscous sink, and the budget still closes
    code, out, err = run(binary, "run", SMALL, "--out", tmp, "--overwrite", "--threads", "2", "--set",
                         "loading.final_strain=0.01", "--set", "bonds.tensile_strength_mean=20e6", "--set",
                         "output.figures=false", "--set", "integration.local_damping=0.5")
    check(code == 0, f"run failed: {err}")
    with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
        damped_viscous = f["observables/viscous_loss/value"][-1]
        damped_work = f["observables/platen_work/value"][-1]
        damped_residual = f["observables/energy_residual/value"][-1]
    print(f"local damping 0.5: viscous loss {damped_viscous:.3g} J (without {o['viscous_loss'][-1]:.3g} J), "
          f"residual {100 * damped_residual / damped_work:.3f} % of the platen work")
    check(damped_viscous > 1.2 * o["viscous_loss"][-1], "local damping should add to the viscous loss")
    check(abs(damped_residual) < 0.01 * damped_work, "residual with local damping above 1 % of the platen work")
    # without the budget the columns are not written, and the run is otherwise the same
    code, out, err = run(binary, "run", SMALL, "--out", tmp, "--overwrite", "--threads", "2", "--set",
                         "loading.final_strain=0.002", "--set", "output.energy_budget=false", "--set", "output.figures=false")
    check(code == 0, f"run failed: {err}")
    with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
        check("observables/energy_residual" not in f and "observables/kinetic_energy" in f, "budget columns written unasked")


def test_paper_specimen_balance(binary, tmp):
    """The paper specimen (its case file as it is: sensors, kinetic magnitudes, rolling resistance) through its failure
    to strain 0.0175, loaded ten times faster (a tenth of the steps): energy-balance residual under 1 % of the
    platen work, AE number and energy curves, b both ways."""
    code, out, err = run(binary, "run", "cases/ji2013_uniaxial.toml", "--out", tmp, "--set", "loading.final_strain=0.0175",
                         "--set", "platens.top_velocity=0.3",
                         "--set", "output.figures=false", "--set", "output.snapshot_strains=[]", timeout=1200)
    check(code == 0, f"run failed: {err}")
    with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
        work = f["observables/platen_work/value"][-1]
        residual = f["observables/energy_residual/value"][-1]
        breaks = len(f["events/breaks/time"])
        check(breaks > 1000, f"the specimen should have failed by strain 0.0175: {breaks} breaks")
        count = f["analysis/ae_series/cumulative_count"][()]
        energy = f["analysis/ae_series/cumulative_energy"][()]
        check(count[-1] == len(f["events/ae/id"]) and np.all(np.diff(count) >= 0) and np.all(np.diff(energy) >= 0),
              "AE number and energy curves")
        g = "analysis/gutenberg_richter/"
        b_lsq, b_mle, sigma = f[g + "b_lsq"][0], f[g + "b_mle"][0], f[g + "b_mle_shi_bolt_sigma"][0]
        check(0.5 < b_lsq < 5 and 0.5 < b_mle < 5 and 0 < sigma < 1, f"b: {b_lsq} {b_mle} +- {sigma}")
        # both b values again from the events' magnitudes, by the stated rules
        m = f["events/ae/magnitude"][()]
        mc, dm = f[g + "mc"][0], f[g + "bin_width"][0]
        top = m[m >= mc - dm / 2 - 1e-9]
        b_aki = np.log10(np.e) / (top.mean() - (mc - dm / 2))
        check(abs(b_mle - b_aki) <= 1e-9 * b_aki, f"b MLE {b_mle} != Aki-Utsu {b_aki} over M >= {mc}")
        bins = f[g + "magnitude"][()]
        lo, hi = f[g + "b_lsq_from"][0], f[g + "b_lsq_to"][0]
        fit = bins[(bins >= lo - 1e-9) & (bins <= hi + 1e-9)]
        n_above = np.array([np.sum(m >= c - dm / 2 - 1e-9) for c in fit])
        b_fit = -np.polyfit(fit, np.log10(n_above), 1)[0]
        check(abs(b_lsq - b_fit) <= 1e-6 * b_fit, f"b LSQ {b_lsq} != least squares {b_fit} over M {lo} to {hi}")
        print(f"paper specimen to 0.0175: {breaks} breaks, {count[-1]:.0f} events, b LSQ {b_lsq:.2f} MLE {b_mle:.2f} "
              f"+- {sigma:.2f}; platen work {work:.1f} J, residual {residual:.3f} J ({100 * residual / work:.3f} %)")
        check(abs(residual) < 0.01 * work, "energy-balance residual above 1 % of the platen work")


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
    # 1 thread sums forces in another order: round-off, which the breakage cascade may amplify once bonds
    # break; up to the first break the two stay within round-off (stated bound 1e-9 of each series' scale)
    first_break = min(a["events/breaks/time"].min(), c["events/breaks/time"].min())
    diff = 0.0
    for k in a:
        if not (k.startswith("observables") and k.endswith("/value")):
            continue
        t = a[k.replace("/value", "/time")]
        m = min(len(a[k]), len(c[k]))
        before = t[:m] < first_break
        scale = max(float(np.max(np.abs(a[k][:m][before]))) if before.any() else 0.0, 1e-300)
        if before.any() and scale > 1e-300:
            diff = max(diff, float(np.max(np.abs(a[k][:m][before] - c[k][:m][before]))) / scale)
    check(diff < 1e-9, f"1 vs 2 threads differ by {diff:.2e} of a series before the first break")
    print(f"determinism: 2 x 2 threads bitwise identical ({len(a)} datasets, {n} breaks); "
          f"1 vs 2 threads before the first break: largest relative difference {diff:.2e} (< 1e-9); "
          f"breaks {len(c['events/breaks/time'])} vs {n} over the whole run")


def test_recorders_leave_physics(binary, tmp):
    """The AE recorders only watch: a run with the energy budget, 20 sensors, the kinetic magnitude and the dynamic
    moment tensors on steps the same particles, bonds and breaks, bit for bit, as one with all of them off (same
    case, seed, threads).
    Built with fused multiply-adds formed only where the source writes them: otherwise the compiler's choice
    differs between the two builds of the step and round-off alone tells the runs apart."""
    args = ["--set", "bonds.tensile_strength_mean=20e6", "--set", "loading.final_strain=0.004",
            "--set", "output.figures=false", "--threads", "1", "--fixed-threads"]
    on = ["--set", "output.energy_budget=true", "--set", "sensors.count=20", "--set", "ae.kinetic_magnitude=true",
          "--set", "ae.dynamic_moments=true"]
    off = ["--set", "output.energy_budget=false", "--set", "sensors.count=0", "--set", "ae.kinetic_magnitude=false",
           "--set", "ae.dynamic_moments=false"]
    runs = {}
    for name, extra in (("on", on), ("off", off)):
        code, out, err = run(binary, "run", SMALL, "--out", f"{tmp}_{name}", *args, *extra)
        check(code == 0, err)
        runs[name] = series_of(f"{tmp}_{name}/results.h5")
    a, b = runs["on"], runs["off"]
    common = sorted(set(a) & set(b))
    physics = [k for k in common if k.startswith("observables/") or k.startswith("events/breaks/")]
    check(len(physics) > 10, f"only {len(physics)} series to compare")
    check("observables/energy_residual/value" in a and "observables/energy_residual/value" not in b,
          "the budget's series should exist only with the budget on")
    n = len(a["events/breaks/time"])
    check(n > 50, f"{n} breaks: too few for the cascade to amplify a difference")
    differ = [k for k in physics if a[k].shape != b[k].shape or not np.array_equal(a[k], b[k])]
    check(not differ, f"recorders changed {len(differ)} series: {differ[:6]}")
    print(f"recorders leave physics: {len(physics)} series bitwise equal with the recorders on and off, {n} breaks")


def test_deterministic_mode(binary, tmp):
    """integration.deterministic: 1 and 2 threads bitwise identical, breaks and AE catalogue included."""
    args = ["--set", "bonds.tensile_strength_mean=20e6", "--set", "loading.final_strain=0.004",
            "--set", "integration.deterministic=true", "--set", "output.figures=false"]
    runs = {}
    for threads in (1, 2):
        code, out, err = run(binary, "run", SMALL, "--out", f"{tmp}_{threads}", "--threads", str(threads), *args)
        check(code == 0, err)
        runs[threads] = series_of(f"{tmp}_{threads}/results.h5")
    a, b = runs[1], runs[2]
    check(a.keys() == b.keys(), "different datasets")
    differ = [k for k in a if not np.array_equal(a[k], b[k])]
    check(not differ, f"deterministic mode: 1 and 2 threads differ in {differ}")
    n = len(a["events/breaks/time"])
    check(n > 0, "no breaks to compare")
    print(f"deterministic mode: 1 and 2 threads bitwise identical ({len(a)} datasets, {n} breaks)")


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
        check(f["parameters/test_kind"][()].decode() == "cyclic_compression", "test_kind of a cyclic test")
        down = loading < 0
        check(down.any() and np.all(np.diff(strain)[down[1:] & down[:-1]] < 0), "strain must fall while unloading")
        check(abs(strain.max() - 0.0012) < 1e-5, f"end strain {strain.max()}")
        fr = f["analysis/felicity/ratio"][()]
        prev = f["analysis/felicity/previous_max_stress"][()]
        on_leg = f["analysis/felicity/events_on_leg"][()]
        check(len(fr) == 2, f"{len(fr)} reloads")
        check(np.all(prev > 0) and prev[1] >= prev[0], "previous maxima")
        check(on_leg[1] > 0, "AE on the second reload")
        # the ratios again, from the stated rule: the stress at the 3rd event that starts on each reload
        # leg over the largest stress sampled before the leg
        t = f["observables/strain/time"][()]
        starts = np.sort(f["events/ae/start_time"][()])
        expected = []
        legs = [k for k in range(len(t)) if cycle[k] >= 1 and loading[k] > 0 and (k == 0 or cycle[k - 1] != cycle[k]
                                                                              or loading[k - 1] < 0)]
        for k in legs:
            end = k
            while end + 1 < len(t) and cycle[end + 1] == cycle[k] and loading[end + 1] > 0:
                end += 1
            t_end = t[end + 1] if end + 1 < len(t) else t[end]
            leg = starts[(starts >= t[k]) & (starts <= t_end)]
            expected.append(np.interp(leg[2], t, stress) / stress[:k].max() if len(leg) >= 3 else 0.0)
        check(np.allclose(fr, expected, rtol=1e-9, atol=0), f"Felicity ratios {fr}, by the rule {expected}")
        check(np.all((fr > 0.3) & (fr < 1.5)), f"Felicity ratios {fr} outside 0.3-1.5")
        print(f"cyclic: Felicity ratios {fr} (= the rule recomputed), previous maxima {prev / 1e6} MPa, "
              f"events on the reload legs {on_leg}")


SNAPSHOT_SERIES = {"particles/specimen/position": ("m", 3), "particles/specimen/velocity": ("m/s", 3),
                   "particles/specimen/angular_velocity": ("rad/s", 3), "particles/specimen/damage": ("1", 1),
                   "particles/specimen/broken_bonds": ("1", 1), "bonds/normal_force": ("N", 1),
                   "bonds/shear_force": ("N", 1), "bonds/damage": ("1", 1), "bonds/broken": ("1", 1)}
SNAP_ARGS = ("--set", "loading.final_strain=0.005", "--set", "output.snapshot_strains=[0.001, 0.003, 0.0045]",
             "--set", "bonds.tensile_strength_mean=40e6", "--set", "bonds.shear_strength_mean=40e6")


def xdmf_references(xdmf):
    """(file, dataset, dims) of every HDF DataItem in an XDMF file."""
    import xml.etree.ElementTree as ET
    out = []
    for item in ET.parse(xdmf).getroot().iter("DataItem"):
        if item.get("Format") == "HDF":
            name, dataset = item.text.strip().split(":", 1)
            out.append((name, dataset, tuple(int(d) for d in item.get("Dimensions").split())))
    return out


def test_snapshots(binary, tmp):
    """Snapshots at the listed strains: particle, bond and contact series with units, and an XDMF sidecar whose
    every HDF reference resolves to a dataset of the stated shape."""
    code, out, err = run(binary, "run", SMALL, "--out", tmp, *SNAP_ARGS)
    check(code == 0, err)
    path = os.path.join(tmp, "results.h5")
    with h5py.File(path, "r") as f:
        n, nb = len(f["particles/specimen/id"]), len(f["connectivity/bonds"])
        strains = f["particles/specimen/strain/value"][()]
        check(len(strains) == 3, f"{len(strains)} snapshots")
        for want, got in zip([0.001, 0.003, 0.0045], strains):
            check(want <= got < want + 1e-5, f"snapshot at strain {got} for {want}")
        for group, (u, cols) in SNAPSHOT_SERIES.items():
            v = f[group + "/value"]
            width = n if group.startswith("particles") else nb
            check(v.shape == ((3, width, 3) if cols == 3 else (3, width)), f"{group}: shape {v.shape}")
            check(unit(v) == u and unit(f[group + "/step"]) == "1" and unit(f[group + "/time"]) == "s", group)
        # the snapshot's positions are the particles' (id order): the first one lies near the initial packing
        p0 = f["particles/specimen/initial_position"][()]
        check(np.abs(f["particles/specimen/position/value"][0] - p0).max() < 1e-4, "positions not in id order")
        broken = f["bonds/broken/value"][()]
        n_breaks_by_step = [np.sum(f["events/breaks/step"][()] < s) for s in f["bonds/broken/step"][()]]
        check([int(b.sum()) for b in broken] == n_breaks_by_step, "bond broken flags do not match the break log")
        check(np.all(f["bonds/normal_force/value"][()][broken == 1] == 0), "a broken bond carries force")
        count = f["contacts/count"][()]
        check(len(count) == 3 and count.sum() == len(f["contacts/pairs"]), "contact snapshot counts")
        check(np.all(f["contacts/normal_force"][()] > 0), "contacts are touching pairs")
        check(unit(f["contacts/normal_force"]) == "N" and unit(f["contacts/pairs"]) == "1", "contact units")
        refs = xdmf_references(os.path.join(tmp, "results.xdmf"))
        check(len(refs) > 20, f"{len(refs)} references in the XDMF")
        for name, dataset, dims in refs:
            check(name == "results.h5", name)
            check(f[dataset].shape == dims, f"{dataset}: XDMF says {dims}, file has {f[dataset].shape}")
        print(f"snapshots at strains {strains}; {n} particles, {nb} bonds, contacts per snapshot {count}; "
              f"{len(refs)} XDMF references resolved")


def test_paraview_xdmf(binary, tmp):
    """ParaView (pvbatch under xvfb-run) opens results.xdmf, reads point and line counts and a field, renders a PNG."""
    code, out, err = run(binary, "run", SMALL, "--out", tmp, *SNAP_ARGS)
    check(code == 0, err)
    with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
        n, nb = len(f["particles/specimen/id"]), len(f["connectivity/bonds"])
        contacts = int(f["contacts/count"][-1])
        damage_max = float(f["particles/specimen/damage/value"][-1].max())
    png = os.path.join(tmp, "paraview.png")
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "paraview_open.py")
    # The virtual X server now and then offers pvbatch no OpenGL visual and VTK aborts while it creates the
    # render window, before the script reads anything (seen once in many runs); that is the display, not the
    # file, so it is tried again on a fresh server, at most three times. Any other failure fails at once.
    for attempt in range(3):
        p = subprocess.run(["xvfb-run", "-a", "pvbatch", script, os.path.join(tmp, "results.xdmf"), png],
                           capture_output=True, text=True, timeout=300)
        lines = [l for l in p.stdout.splitlines() if l.startswith("aedem-xdmf")]
        display_failed = p.returncode != 0 and not lines and "vtkXOpenGLRenderWindow" in p.stderr
        if not display_failed:
            break
        print(f"pvbatch could not open its render window (attempt {attempt + 1}): {p.stderr[:300]}")
    check(p.returncode == 0 and lines,
          f"pvbatch failed ({p.returncode}): {p.stdout[-2000:]} {p.stderr[:1500]} ... {p.stderr[-1500:]}")
    got = dict(kv.split("=") for kv in lines[-1].split()[1:])
    check(int(got["particles"]) == n, f"ParaView read {got['particles']} particles, the file has {n}")
    check(int(got["bonds"]) == nb, f"ParaView read {got['bonds']} bonds, the file has {nb}")
    check(int(got["contacts"]) == contacts, f"ParaView read {got['contacts']} contacts, the file has {contacts}")
    check(abs(float(got["damage_max"]) - damage_max) < 1e-12, f"damage {got['damage_max']} vs {damage_max}")
    check(int(got["timesteps"]) == 3, f"{got['timesteps']} time steps")
    check(os.path.getsize(png) > 10000, "the rendered PNG is empty")
    print(f"ParaView: {lines[-1]}; PNG {os.path.getsize(png)} bytes")


FIGURES = ["fig4_event_growth.png", "fig5_stress_strain_ae.png", "fig6_force_chains.png", "fig7_ae_energy.png",
           "fig8_frequency_magnitude.png", "b_value_series.png", "energy_budget.png"]


def test_plots(binary, tmp):
    """The run draws the documented figures by default; `aedem plot` redraws them; a missing folder is an error."""
    code, out, err = run(binary, "run", SMALL, "--out", tmp, *SNAP_ARGS, "--set", "loading.final_strain=0.006",
                         "--set", "ae.length_window=0.02")
    check(code == 0, err)
    for name in FIGURES:
        path = os.path.join(tmp, "figures", name)
        check(os.path.exists(path) and os.path.getsize(path) > 5000, f"{name} missing or empty\n{out}\n{err}")
        os.remove(path)
    code, out, err = run(binary, "plot", tmp)
    check(code == 0 and all(os.path.getsize(os.path.join(tmp, "figures", n)) > 5000 for n in FIGURES), err)
    check("text cut off" not in err, f"a figure cut a text off: {err}")
    # every figure passed plot.py's check that the saved image holds each of its texts; the check itself sees a
    # text that is cut (one clipped by its axes) and none in a plain figure
    sys.path.insert(0, os.path.join(os.getcwd(), "tools"))
    import plot
    fig, ax = plot.plt.subplots()
    ax.set_xlim(0, 1)
    ax.set_title("a title")
    check(plot.texts_cut_off(fig) == [], "a plain figure has no text cut off")
    ax.text(0.9, 0.5, "a label that runs off its axes", clip_on=True)
    check(plot.texts_cut_off(fig) == ["a label that runs off its axes"], "a clipped text is seen")
    plot.plt.close(fig)
    code, out, err = run(binary, "plot", tmp + "_missing")
    check(code == 1 and "no such folder" in err, f"plot of a missing folder: exit {code} {err}")
    print(f"{len(FIGURES)} figures drawn by the run and again by aedem plot")


def test_reduced_study(binary, tmp):
    """`aedem study` on the small pack: table, Markdown and plot written; the stress-strain error to the peak falls as
    the time step and the platen speed fall."""
    import csv as csvmod
    code, out, err = run(binary, "study", "cases/studies/small_pack_reduced.toml", "--out", tmp)
    check(code == 0, f"study: exit {code}\n{out[-2000:]}\n{err[-2000:]}")
    for name in ("study.csv", "study.md", "study.png"):
        check(os.path.getsize(os.path.join(tmp, name)) > 200, f"{name} missing")
    with open(os.path.join(tmp, "study.csv")) as f:
        rows = {r["name"]: r for r in csvmod.DictReader(f)}
    e = lambda n: float(rows[n]["err_l2_to_peak"])  # noqa: E731
    check(e("dt 0.2 crit") < e("dt 0.8 crit"), f"dt: {e('dt 0.2 crit')} vs {e('dt 0.8 crit')}")
    check(e("0.3 m/s") < e("1 m/s") < e("3 m/s"), f"speed: {e('0.3 m/s')}, {e('1 m/s')}, {e('3 m/s')}")
    # mixed precision against double: the pre-peak curve and modulus to well under the discretisation errors
    mixed_l2, mixed_modulus = e("mixed"), float(rows["mixed"]["err_modulus"])
    check(mixed_l2 < 0.002 and mixed_modulus < 0.002, f"mixed precision: L2 to peak {mixed_l2}, modulus {mixed_modulus}")
    print(f"mixed precision against double: L2 to peak {mixed_l2:.2e}, modulus {mixed_modulus:.2e} (relative), "
          f"wall {rows['mixed']['wall_s']} s against {rows['double']['wall_s']} s")
    residuals = {n: float(r["err_energy_residual"]) for n, r in rows.items()}
    check(all(0 <= v < 0.05 for v in residuals.values()), f"energy residuals: {residuals}")
    # the balance closes better as the step shrinks (measured 0.10 / 0.40 / 1.93 %)
    check(residuals["dt 0.05 crit"] < residuals["dt 0.2 crit"] < residuals["dt 0.8 crit"], f"residual vs dt: {residuals}")
    print("energy residual per variant (% of the platen work): " +
          ", ".join(f"{n} {100 * v:.3f}" for n, v in residuals.items()))
    # the seed axis: the global reference with seeds 8 and 9 beside its own 7; the modulus spread recomputed here
    moduli = []
    for d in ("time_step_dt_0.05_crit", "seed_8", "seed_9"):
        with h5py.File(os.path.join(tmp, "runs", d, "results.h5"), "r") as f:
            moduli.append(float(f["analysis/specimen/elastic_modulus"][0]))
    moduli = np.array(moduli)
    check(len(set(moduli)) == 3, f"the seeds should give three specimens: {moduli}")
    with open(os.path.join(tmp, "seed_spread.csv")) as f:
        spread = {r["metric"]: float(r["relative_spread"]) for r in csvmod.DictReader(f)}
    want = moduli.std(ddof=1) / moduli.mean()
    check(abs(spread["modulus"] - want) <= 1e-9 * want, f"modulus seed spread {spread['modulus']} != {want}")
    with open(os.path.join(tmp, "study.md")) as f:
        md = f.read()
    check("| seed spread | 3 seeds |" in md, "study.md states the seed spread")
    flagged = rows["3 m/s"]["above_seed_spread"].split()
    check(("l2_to_peak" in flagged) == (e("3 m/s") > spread["l2_to_peak"]), "above_seed_spread marks")
    print(f"seed spread over 3 seeds: modulus {100 * want:.2f} %, L2 to peak {100 * spread['l2_to_peak']:.2f} %; "
          f"3 m/s above it in: {' '.join(flagged) or 'nothing'}")
    print(f"reduced study: L2 to peak {100 * e('dt 0.2 crit'):.2f} % < {100 * e('dt 0.8 crit'):.2f} % (dt 0.2 vs 0.8 x "
          f"critical); {100 * e('0.3 m/s'):.2f} % < {100 * e('1 m/s'):.2f} % < {100 * e('3 m/s'):.2f} % (0.3, 1, 3 m/s "
          "against 0.03 m/s)")


def compare_results(a, b):
    """Names of the datasets outside /parameters and /analysis whose contents differ."""
    bad = []
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        def visit(name, obj):
            if not isinstance(obj, h5py.Dataset) or name.startswith(("parameters", "analysis")):
                return
            if name not in fb or obj.shape != fb[name].shape or not np.array_equal(
                    obj[()], fb[name][()], equal_nan=obj.dtype.kind == "f"):
                bad.append(name)
        fa.visititems(visit)
    return bad


RESTART_ARGS = ("--set", "loading.final_strain=0.005", "--set", "output.snapshot_strains=[0.001, 0.004]",
                "--set", "bonds.tensile_strength_mean=40e6", "--set", "bonds.shear_strength_mean=40e6",
                "--set", "output.checkpoint_interval_steps=4000", "--set", "output.interval_steps=100",
                "--set", "output.figures=false", "--set", "sensors.count=6", "--set", "ae.kinetic_magnitude=true",
                # rolling and twisting resistance: their springs travel through checkpoints and between ranks too
                "--set", "rolling.coefficient=0.1", "--set", "rolling.damping_ratio=0.2",
                "--set", "twisting.coefficient=0.1", "--set", "twisting.damping_ratio=0.2")
# one rank only: the dynamic moment tensors' open sources travel through checkpoints too
SERIAL_RESTART_ARGS = (*RESTART_ARGS, "--set", "ae.dynamic_moments=true")


def last_sample(path):
    with h5py.File(path, "r") as f:
        return int(f["observables/strain/step"][-1]) if len(f["observables/strain/step"]) else 0


def wait_for_checkpoint(p, folder):
    """Until the run `p` writes its step-0 checkpoint: its signal handlers are in place then (a fixed sleep raced
    with slow scene setup on a loaded machine)."""
    deadline = time.time() + 120
    while not os.path.exists(f"{folder}/checkpoint.h5") and p.poll() is None and time.time() < deadline:
        time.sleep(0.02)


def test_restart_equal(binary, tmp):
    """SIGINT halfway (finish the step, checkpoint, exit 4) then `aedem resume`: every series equals the straight
    run's bit for bit, on 1 and on 2 threads."""
    for threads in ("1", "2"):
        straight, cut = f"{tmp}_straight_{threads}", f"{tmp}_cut_{threads}"
        code, out, err = run(binary, "run", SMALL, "--out", straight, "--threads", threads, *SERIAL_RESTART_ARGS)
        check(code == 0, err)
        wall = float(re.search(r"wall time\s+([0-9.]+) s", out).group(1))
        p = subprocess.Popen([binary, "run", SMALL, "--out", cut, "--threads", threads, *SERIAL_RESTART_ARGS],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        wait_for_checkpoint(p, cut)
        time.sleep(0.4 * wall)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate()
        check(p.returncode == 4, f"SIGINT: exit {p.returncode}\n{err}")
        check("aedem resume" in err, err)
        code, out, err = run(binary, "resume", cut)
        check(code == 0, err)
        at = int(re.search(r"at step (\d+)", out).group(1))
        bad = compare_results(f"{straight}/results.h5", f"{cut}/results.h5")
        check(not bad, f"{threads} thread(s): resumed at step {at}, differs in {bad}")
        print(f"{threads} thread(s): interrupted and resumed at step {at}; every series identical to the straight run")


def test_resume_refusals(binary, tmp):
    """Resume refuses a case file changed since the run started (sha256), and continues once it is restored."""
    import shutil
    os.makedirs(tmp)
    case = os.path.join(tmp, "case.toml")
    shutil.copy(SMALL, case)
    out_dir = os.path.join(tmp, "out")
    p = subprocess.Popen([binary, "run", case, "--out", out_dir, *RESTART_ARGS, "--threads", "2"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.2)
    p.send_signal(signal.SIGKILL)
    p.wait()
    original = open(case).read()
    with open(case, "a") as f:
        f.write("# edited after the run started\n")
    code, out, err = run(binary, "resume", out_dir)
    check(code == 1 and "changed since the run started" in err, f"changed case: exit {code} {err}")
    with open(case, "w") as f:
        f.write(original)
    code, out, err = run(binary, "resume", out_dir, "--threads", "1")
    check(code == 0, f"restored case: exit {code} {err}")
    check("round-off only" in err, "resuming on another thread count must say what it costs")
    print("resume: refused a changed case file (exit 1), continued after it was restored")


def status_of(binary, folder):
    code, out, err = run(binary, "status", folder, "--json")
    check(code == 0, f"aedem status {folder}: exit {code} {err}")
    return json.loads(out)


def wait_for(what, seconds=60):
    end = time.time() + seconds
    while time.time() < end:
        if what():
            return True
        time.sleep(0.1)
    return False


def test_status(binary, tmp):
    """`aedem status OUT` on a live run (its PID, rate and ETA), an interrupted one and a killed one (each with the
    resume command), a finished one (its events counted), as words and as JSON; `--overwrite` removes what the old
    run left; a `figures` that is a file is refused by name."""
    args = ("--threads", "1", "--set", "loading.final_strain=0.02", "--set", "output.figures=false")
    p = subprocess.Popen([binary, "run", SMALL, "--out", tmp, *args], stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)
    record = os.path.join(tmp, "status.toml")
    check(wait_for(lambda: os.path.exists(record) and status_of(binary, tmp)["step"] > 0), "no live record")
    live = status_of(binary, tmp)
    code, out, err = run(binary, "status", tmp)
    p.send_signal(signal.SIGINT)
    p.wait()
    check(live["state"] == "running" and f"PID {p.pid} " in live["detail"], f"live: {live}")
    check(live["steps_per_second"] > 0 and live["eta_seconds"] > 0 and 0 < live["percent"] < 100, f"live: {live}")
    check(code == 0 and re.search(r"^state +running: PID", out, re.M) and "ETA" in out, f"live:\n{out}")
    print(out.strip())
    stopped = status_of(binary, tmp)
    check(stopped["state"] == "interrupted" and f"aedem resume {tmp}" in stopped["next"], f"interrupted: {stopped}")
    q = subprocess.Popen([binary, "resume", tmp], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    check(wait_for(lambda: status_of(binary, tmp)["pid"] == q.pid and status_of(binary, tmp)["step"] >
                   stopped["step"]), "the resumed run never recorded")
    q.send_signal(signal.SIGKILL)
    q.wait()
    killed = status_of(binary, tmp)
    code, out, err = run(binary, "status", tmp)
    check(killed["state"] == "killed" and "checkpoint is at step" in killed["next"], f"killed: {killed}")
    print(out.strip())
    code, out, err = run(binary, "resume", tmp)
    check(code == 0, err)
    done = status_of(binary, tmp)
    with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
        events, breaks = len(f["events/ae/id"]), len(f["events/breaks/time"])
    check(done["state"] == "completed" and done["percent"] == 100 and done["events"] == events > 0 and
          done["breaks"] == breaks, f"completed: {done} against {events} events, {breaks} breaks")
    code, out, err = run(binary, "status", os.path.join(tmp, "nothing"))
    check(code == 1 and "no such folder" in err, f"status of no folder: {code} {err}")
    # the old run's figures and catalogue go before the new run starts
    os.makedirs(os.path.join(tmp, "figures"), exist_ok=True)
    open(os.path.join(tmp, "figures", "old.png"), "w").close()
    code, out, err = run(binary, "run", SMALL, "--out", tmp, "--overwrite", "--threads", "1",
                         "--set", "loading.final_strain=0.0002", "--set", "output.figures=false")
    check(code == 0 and not os.path.exists(os.path.join(tmp, "figures")), f"old figures kept: {err}")
    open(os.path.join(tmp, "figures"), "w").close()
    code, out, err = run(binary, "plot", tmp)
    check(code != 0 and "figures: exists and is not a folder" in err and "Traceback" not in err, f"plot: {err}")


def test_kill_resume(binary, tmp):
    """kill -9 at 20 random moments, `aedem resume` each: all finish, lose at most one checkpoint interval, and end
    bitwise equal to the uninterrupted run."""
    ref = f"{tmp}_ref"
    code, out, err = run(binary, "run", SMALL, "--out", ref, *SERIAL_RESTART_ARGS)
    check(code == 0, err)
    wall = float(re.search(r"wall time\s+([0-9.]+) s", out).group(1))
    rng = np.random.default_rng(11)
    resumed = identical = after_end = interrupted_analysis = 0
    lost = []
    for k in range(20):
        out_dir = f"{tmp}_{k}"
        p = subprocess.Popen([binary, "run", SMALL, "--out", out_dir, *SERIAL_RESTART_ARGS],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        # from the step-0 checkpoint on (before it there is nothing to resume: the case is run again), some kills
        # land after the end; a fixed allowance for the set-up raced with a loaded machine
        wait_for_checkpoint(p, out_dir)
        time.sleep(rng.random() * (wall + 0.4))
        p.send_signal(signal.SIGKILL)
        p.wait()
        try:
            sampled = last_sample(f"{out_dir}/results.h5")
            with h5py.File(f"{out_dir}/results.h5", "r") as f:
                finished = f.attrs["status"].decode() == "completed" and not os.path.exists(f"{out_dir}/checkpoint.h5")
        except Exception:  # killed while the file was being created
            sampled, finished = 0, False
        if finished:  # the kill came after the end: nothing to resume
            code, out, err = run(binary, "resume", out_dir)
            check(code == 1 and "no checkpoint" in err, f"resume of a finished run: exit {code} {err}")
            after_end += 1
            with h5py.File(f"{out_dir}/results.h5", "r") as f:
                analysed = f.attrs.get("analysis", b"").decode() == "complete"
            if not analysed:  # killed during the AE analysis: the run data are whole, the analysis is redone
                code, out, err = run(binary, "analyze", f"{out_dir}/results.h5")
                check(code == 0, f"kill {k} during the analysis; aedem analyze: exit {code} {err}")
                interrupted_analysis += 1
            bad = compare_results(f"{ref}/results.h5", f"{out_dir}/results.h5")
            check(not bad, f"kill {k} after the end: differs in {bad}")
            identical += 1
            lost.append(0)
            continue
        code, out, err = run(binary, "resume", out_dir)
        if code == 1 and "no checkpoint" in err:
            check(False, f"kill {k}: {err}")
        if code != 0:
            check(False, f"kill {k}: resume exit {code}: {err}")
        resumed += 1
        at = int(re.search(r"at step (\d+)", out).group(1)) if "at step" in out else sampled
        lost.append(max(sampled - at, 0))
        bad = compare_results(f"{ref}/results.h5", f"{out_dir}/results.h5")
        identical += not bad
        check(not bad, f"kill {k}: differs in {bad}")
        check(lost[-1] <= 4000, f"kill {k}: {lost[-1]} steps lost, more than one checkpoint interval")
    print(f"kill -9 at 20 random moments: {resumed} resumed and {after_end} after the run had ended "
          f"({interrupted_analysis} during the AE analysis, redone by aedem analyze); {identical}/20 "
          f"bitwise identical to the uninterrupted run, steps recomputed median {int(np.median(lost))} max {max(lost)} "
          f"(checkpoint interval 4000)")


def test_ensemble(binary, tmp):
    """Three seeds of the small pack: per-seed rows equal each run's own summary, the statistics equal an
    independent computation (mean, sd with n - 1, Student t 4.303 for 2 degrees of freedom), seeds differ, a
    rerun reuses every finished seed, and a changed override runs them again."""
    sys.path.insert(0, os.path.join(os.getcwd(), "tools"))
    from summarize import summarize
    args = ("ensemble", SMALL, "--seeds", "3", "--first-seed", "11", "--out", tmp, "--threads", "1",
            "--set", "loading.final_strain=0.008", "--set", "output.figures=false")
    code, out, err = run(binary, *args)
    check(code == 0, f"ensemble failed: {out} {err}")
    with open(os.path.join(tmp, "ensemble.json")) as f:
        e = json.load(f)
    check(e["seeds"] == [11, 12, 13], f"seeds {e['seeds']}")
    moduli = []
    for seed, row in zip(e["seeds"], e["runs"]):
        path = os.path.join(tmp, "runs", f"seed_{seed}", "results.h5")
        with h5py.File(path, "r") as f:
            check(f["parameters/resolved_config"][()].decode().count(f"seed = {seed}") == 1, "the seed is stored")
        own = summarize(path)
        check(own["modulus_GPa"] == row["modulus_GPa"] and own["breaks"] == row["breaks"], "per-seed row")
        moduli.append(own["modulus_GPa"])
    m = np.array(moduli)
    check(len(set(moduli)) == 3, f"seeds give the same specimen: {moduli}")
    st = e["statistics"]["modulus_GPa"]
    sd = np.sqrt(np.sum((m - m.mean()) ** 2) / 2)
    half = 4.303 * sd / np.sqrt(3)
    for key, want in (("mean", m.mean()), ("sd", sd), ("ci_lo", m.mean() - half), ("ci_hi", m.mean() + half),
                      ("min", m.min()), ("max", m.max())):
        check(abs(st[key] - want) <= 1e-12 * abs(want), f"modulus {key}: {st[key]} != {want}")
    check(st["n"] == 3, "n")
    reached = [row["peak_reached"] for row in e["runs"]]
    check(e["statistics"]["peak_reached"]["mean"] == np.mean(reached) and set(reached) <= {0.0, 1.0},
          f"the share of seeds that failed: {reached}")
    with open(os.path.join(tmp, "ensemble_runs.csv")) as f:
        check(len(f.read().strip().splitlines()) == 4, "one CSV row per seed")
    for name in ("ensemble.md", "ensemble.csv", "stress_strain_envelope.png", "gutenberg_richter_band.png"):
        check(os.path.getsize(os.path.join(tmp, name)) > 0, f"{name} written")
    code, out, err = run(binary, *args)
    check(code == 0 and out.count("reused") == 3, f"rerun should reuse the three seeds: {out}")
    # a case without [reference] values: no reference lines, no reference column, the axis from the data
    labels = [t for texts in e["figure_labels"].values() for t in texts]
    check(e["reference"] == {} and not any("paper" in t or "reference" in t or "2.29" in t for t in labels),
          f"reference lines for a case that declares none: {labels}")
    with open(os.path.join(tmp, "ensemble.md")) as f:
        check("| figure | mean |" in f.read(), "a reference column for a case that declares none")
    code, out, err = run(binary, *args[:-2], "--set", "output.figures=false", "--set", "material.friction=0.4",
                         "--set", "reference.source=lab", "--set", "reference.peak_strain=0.004")
    check(code == 0 and "reused" not in out, f"a changed override must run the seeds again: {out}")
    with open(os.path.join(tmp, "ensemble.json")) as f:
        e = json.load(f)
    check(e["reference"] == {"source": "lab", "values": {"peak_strain": 0.004}} and
          "lab: peak strain 0.004" in e["figure_labels"]["stress_strain_envelope.png"], f"declared: {e['reference']}")
    with open(os.path.join(tmp, "ensemble.md")) as f:
        check("| figure | lab | mean |" in f.read(), "the declared source names the reference column")
    code, out, err = run(binary, "ensemble", SMALL, "--seeds", "0")
    check(code != 0 and "--seeds 0 is out of range" in err, f"--seeds 0: {code} {err}")
    code, out, err = run(binary, "ensemble", SMALL, "--seeds", "2", "--set", "case.seed=3")
    check(code != 0 and "case.seed" in err, f"case.seed as an override: {code} {err}")
    print(f"ensemble of 3 seeds: modulus {m.mean():.3f} +- {sd:.3f} GPa, statistics equal the independent ones, "
          f"reruns reuse, a changed override reruns")


def test_calibrate(binary, tmp):
    """Calibration recovers a known parameter: the small pack's modulus made with ks/kn = 0.3 is the target,
    the search over [0.1, 0.6] must find ks/kn within 2 % of 0.3."""
    sys.path.insert(0, os.path.join(os.getcwd(), "tools"))
    from summarize import summarize
    code, out, err = run(binary, "run", SMALL, "--out", tmp + "_truth", "--threads", "1",
                         "--set", "material.ks_over_kn=0.3", "--set", "output.figures=false")
    check(code == 0, f"run failed: {err}")
    target = summarize(os.path.join(tmp + "_truth", "results.h5"))["modulus_GPa"]
    code, out, err = run(binary, "calibrate", SMALL, "--vary", "material.ks_over_kn=0.1:0.6",
                         "--target", f"modulus_GPa={target:.9g}", "--tolerance", "0.0005", "--threads", "1",
                         "--set", "output.figures=false", "--out", tmp)
    check(code == 0, f"calibrate failed ({code}): {out} {err}")
    with open(os.path.join(tmp, "calibration.json")) as f:
        c = json.load(f)
    found = c["values"]["material.ks_over_kn"]
    check(c["status"] == "converged", c["status"])
    check(abs(found - 0.3) <= 0.02 * 0.3, f"recovered ks/kn {found}, made with 0.3")
    with open(os.path.join(tmp, "trail.csv")) as f:
        trials = len(f.read().strip().splitlines()) - 1
    check(trials == c["trials"] and trials >= 3, f"trail has {trials} trials")
    code, out, err = run(binary, "calibrate", SMALL, "--vary", "material.ks_over_kn=0.1:0.6",
                         "--target", "modulus_GPa=1000", "--max-trials", "4", "--threads", "1",
                         "--set", "output.figures=false", "--out", tmp + "_unreachable")
    check(code == 3 and "out of reach" in out, f"an unreachable target: {code} {out}")
    print(f"calibration: ks/kn {found:.4f} recovered (made with 0.3) in {trials} trials; target {target:.4f} GPa")


def main(tests):
    """Runs tests[argv[2]] with the binary argv[1] in a scratch folder (also used by test_stability.py);
    `--list` prints the tests' names, one a line (tests/CMakeLists.txt reads them)."""
    if sys.argv[1:] == ["--list"]:
        print("\n".join(tests))
        return 0
    binary, name = os.path.abspath(sys.argv[1]), sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        tests[name](binary, os.path.join(tmp, "out"))
    return 0


if __name__ == "__main__":
    sys.exit(main({name[5:]: fn for name, fn in globals().items() if name.startswith("test_")}))
