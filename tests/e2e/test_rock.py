#!/usr/bin/python3
"""Rock tests beyond uniaxial compression: the confining servo, the hydrostatic stage against the elastic constants.

Usage: test_rock.py AEDEM_BINARY TEST_NAME   (run from the source folder)
"""
import os
import re
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_runs import SMALL, check, compare_results, main, run  # noqa: E402

QUIET = ("--threads", "1", "--set", "output.figures=false")
UNBREAKABLE = ("--set", "bonds.tensile_strength_mean=1e12", "--set", "bonds.shear_strength_mean=1e12")
# 700 spheres of the paper's size: enough for three interior gauges of a few tens of particles each
MEDIUM = ("--set", "specimen.count=700", "--set", "specimen.box=[0.06, 0.06, 0.06]",
          "--set", "bonds.contact_rest=bonded_distance")


def scalar(f, path):
    return float(f[path][0])


def test_servo(binary, tmp):
    """The side walls hold 10 MPa through the axial stage up to the peak: within 1 % in 95 % of the samples and
    within 5 % at the bursts of breaks; the confined specimen is stronger than the unconfined one."""
    p = 10e6
    code, out, err = run(binary, "run", SMALL, "--out", tmp, *QUIET, "--set", f"confinement.pressure={p}",
                         "--set", "loading.final_strain=0.01")
    check(code == 0, err)
    code, _, err = run(binary, "run", SMALL, "--out", tmp + "_uniaxial", *QUIET, "--set", "loading.final_strain=0.01")
    check(code == 0, err)
    with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
        o = f["observables"]
        stage = o["stage/value"][()]
        check(stage[0] == 0 and stage[-1] == 1, "the test starts hydrostatic and ends loading")
        check(f["parameters/test_kind"][()].decode() == "confined_compression", "test_kind of a confined test")
        start = int(np.argmax(stage > 0.5))
        sx, sy = o["confining_stress_x/value"][()], o["confining_stress_y/value"][()]
        axial = 0.5 * (o["stress_top/value"][()] + o["stress_bottom/value"][()])
        # independent of the analysis: the peak of sigma1 - sigma3 from the raw series
        deviator = axial - 0.5 * (sx + sy)
        peak = start + int(np.argmax(deviator[start:]))
        dev = np.abs(np.concatenate([sx[start:peak + 1], sy[start:peak + 1]]) / p - 1)
        check(np.percentile(dev, 95) < 0.01, f"95th percentile deviation {np.percentile(dev, 95):.4f}")
        check(dev.max() < 0.05, f"largest deviation {dev.max():.4f}")
        c = f["analysis/confinement"]
        check(abs(scalar(f, "analysis/confinement/pressure") - p) < 1e-6, "pressure stored")
        check(abs(c["peak_deviator_stress"][0] - deviator[peak]) < 1e-6 * p, "peak deviator")
        check(abs(c["wall_deviation_max"][0] - dev.max()) < 1e-12, "largest deviation stored")
        printed = re.search(r"^confinement +([0-9.]+) MPa: hydrostatic stage to t = ([0-9.e-]+) s; side walls within "
                            r"([0-9.]+) % of it \(95 % of the samples\), ([0-9.]+) % at most", out, re.M)
        check(printed is not None, f"no confinement line:\n{out}")
        check(abs(float(printed.group(4)) - 100 * dev.max()) < 0.006, "printed largest deviation")
        check(abs(float(printed.group(2)) - o["stage/time"][start]) <= 1e-3 * o["stage/time"][start], "printed stage end")
        peak_line = re.search(r"^peak +sigma1 ([0-9.]+) MPa", out, re.M)
        check(peak_line and abs(float(peak_line.group(1)) - axial[peak] / 1e6) < 0.06, "printed sigma1")
        sigma1 = axial[peak]
    with h5py.File(os.path.join(tmp + "_uniaxial", "results.h5"), "r") as f:
        ucs = (0.5 * (f["observables/stress_top/value"][()] + f["observables/stress_bottom/value"][()])).max()
    check(sigma1 > ucs + p, f"sigma1 {sigma1 / 1e6:.1f} MPa at 10 MPa confinement against UCS {ucs / 1e6:.1f} MPa")
    print(f"servo: 10 MPa held within {100 * np.percentile(dev, 95):.2f} % (95 %), {100 * dev.max():.2f} % at most; "
          f"hydrostatic stage {start} samples; sigma1 {sigma1 / 1e6:.1f} MPa, "
          f"UCS {ucs / 1e6:.1f} MPa")


def test_bulk_modulus(binary, tmp):
    """A hydrostatic stage of an unbreakable specimen gives K = p / e_vol within 5 % of E / (3 (1 - 2 nu)), E and nu
    measured by the same interior gauges in uniaxial compression of the same specimen."""
    p = 10e6
    code, out, err = run(binary, "run", SMALL, "--out", tmp, *QUIET, *UNBREAKABLE, *MEDIUM,
                         "--set", f"confinement.pressure={p}", "--set", "loading.final_strain=1e-6",
                         "--set", "confinement.hold_steps=10000", "--set", "output.interval_steps=100")
    check(code == 0, err)
    code, _, err = run(binary, "run", SMALL, "--out", tmp + "_uniaxial", *QUIET, *UNBREAKABLE, *MEDIUM)
    check(code == 0, err)
    with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
        o = f["observables"]
        check(o["stage/value"][-1] == 0, "the run ends with the hydrostatic stage")
        vol = o["volumetric_strain/value"][()]
        k_hydro = p / np.mean(vol[-10:])
        mean_wall = np.mean([o[f"confining_stress_{a}/value"][-10:] for a in "xy"])
        check(abs(mean_wall / p - 1) < 0.01, f"walls at {mean_wall / 1e6:.3f} MPa")
    with h5py.File(os.path.join(tmp + "_uniaxial", "results.h5"), "r") as f:
        e = scalar(f, "analysis/specimen/gauge_modulus")
        nu = scalar(f, "analysis/specimen/poisson_ratio")
    k_elastic = e / (3 * (1 - 2 * nu))
    check(abs(k_hydro / k_elastic - 1) < 0.05, f"K {k_hydro / 1e9:.3f} GPa hydrostatic, {k_elastic / 1e9:.3f} GPa from E, nu")
    print(f"bulk modulus: {k_hydro / 1e9:.3f} GPa hydrostatic, {k_elastic / 1e9:.3f} GPa = E / (3 (1 - 2 nu)) with "
          f"E {e / 1e9:.3f} GPa, nu {nu:.3f}")


def test_direct_tension(binary, tmp):
    """Direct tension of the small pack: the grips' forces balance before the peak, the strength is the mean grip
    stress's largest value, the breaks are tensile, the specimen narrows, and it is weaker than in compression."""
    tension = ("--set", "loading.mode=direct_tension", "--set", "platens.enabled=false",
               "--set", "loading.final_strain=0.004")
    code, out, err = run(binary, "run", SMALL, "--out", tmp, *QUIET, *tension)
    check(code == 0, err)
    grips = re.search(r"^grips +(\d+) fixed at the bottom, (\d+) pulled up", out, re.M)
    check(grips and int(grips.group(1)) > 10 and int(grips.group(2)) > 10, f"grips:\n{out}")
    with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
        o = f["observables"]
        top, bottom = o["stress_top/value"][()], o["stress_bottom/value"][()]
        stress, strain = 0.5 * (top + bottom), o["strain/value"][()]
        k = int(np.argmax(stress))
        check(abs(scalar(f, "analysis/tension/tensile_strength") - stress[k]) < 1e-6 * stress[k], "tensile strength")
        check(abs(scalar(f, "analysis/tension/peak_strain") - strain[k]) < 1e-12, "peak strain")
        loaded = (np.arange(len(stress)) < k) & (stress > 0.5 * stress[k])
        check(loaded.sum() >= 3 and np.all(np.abs(top[loaded] / bottom[loaded] - 1) < 0.05),
              f"grip forces differ by {np.abs(top[loaded] / bottom[loaded] - 1).max():.3f} before the peak")
        check(f["parameters/derived/grip_velocity"][0] == 0.03 and np.all(np.diff(strain) > 0), "elongation grows")
        check(f["parameters/test_kind"][()].decode() == "direct_tension", "test_kind of direct tension")
        mode = f["events/breaks/mode"][()]
        check(len(mode) > 10 and np.mean(mode == 0) > 0.7, f"{np.mean(mode == 0):.2f} of {len(mode)} breaks tensile")
        lateral = 0.5 * (o["lateral_strain_x/value"][k] + o["lateral_strain_y/value"][k])
        check(o["gauge_axial_strain/value"][k] < 0 < lateral, "the specimen lengthens and narrows")
        nu, strength = scalar(f, "analysis/specimen/poisson_ratio"), stress[k]
        check(scalar(f, "analysis/tension/specimen_failed") == 1 and scalar(f, "analysis/specimen/peak_reached") == 1,
              "a tension past its peak is flagged as failed")
    printed = re.search(r"^tension +tensile strength ([0-9.]+) MPa at elongation ([0-9.]+) .*; failed: the stress "
                        r"fell ([0-9]+) % after it", out, re.M)
    check(printed and abs(float(printed.group(1)) - strength / 1e6) < 0.006, f"printed strength:\n{out}")
    drop = 1 - stress[k:].min() / stress[k]
    check(abs(float(printed.group(3)) - 100 * drop) <= 0.5, f"printed drop {printed.group(3)} % against {drop:.3f}")
    code, out, err = run(binary, "run", SMALL, "--out", tmp + "_compression", *QUIET, "--set", "loading.final_strain=0.01")
    check(code == 0, err)
    with h5py.File(os.path.join(tmp + "_compression", "results.h5"), "r") as f:
        axial = 0.5 * (f["observables/stress_top/value"][()] + f["observables/stress_bottom/value"][()])
        ucs = axial.max()
        check(scalar(f, "analysis/specimen/peak_stress") == ucs and scalar(f, "analysis/specimen/peak_reached") == 1,
              "the uniaxial peak is the largest stress, reached")
    check(re.search(r"^peak +[0-9.]+ MPa at strain [0-9.]+ \(failed", out, re.M), f"no peak line:\n{out}")
    check(ucs > 2 * strength, f"UCS {ucs / 1e6:.1f} MPa against tensile {strength / 1e6:.1f} MPa")
    # stopped before the peak: the largest stress is the last one, and says so
    code, out, err = run(binary, "run", SMALL, "--out", tmp + "_early", *QUIET, *tension[:-2],
                         "--set", "loading.final_strain=0.0008")
    check(code == 0, err)
    with h5py.File(os.path.join(tmp + "_early", "results.h5"), "r") as f:
        early = 0.5 * (f["observables/stress_top/value"][()] + f["observables/stress_bottom/value"][()])
        check(scalar(f, "analysis/tension/specimen_failed") == 0 and scalar(f, "analysis/specimen/peak_reached") == 0
              and scalar(f, "analysis/kaiser/specimen_failed") == 0, "a tension stopped before its peak: failed = 0")
        check(scalar(f, "analysis/tension/tensile_strength") == early.max(), "the lower bound is the largest sample")
    line = next((l for l in out.splitlines() if l.startswith("tension")), "")
    check("NOT REACHED" in line and "lower bound" in line, f"stopped before the peak:\n{out}")
    print(line)
    print(f"direct tension: {strength / 1e6:.2f} MPa at elongation {strain[k]:.5f} ({np.mean(mode == 0):.2f} of "
          f"{len(mode)} breaks tensile), nu {nu:.3f}; UCS {ucs / 1e6:.1f} MPa, ratio {ucs / strength:.2f}")


def test_brazilian(binary, tmp):
    """A small flattened disc between the platens: packed inside its cylinder, several spheres on each flat, and the
    Brazilian tensile strength is 2 F / (pi D t) of the peak platen force."""
    d, t = 0.06, 0.03
    h = round(d * np.cos(np.radians(10)), 6)
    code, out, err = run(binary, "run", SMALL, "--out", tmp, *QUIET, "--set", "specimen.shape=disc",
                         "--set", f"specimen.box=[{d}, {t}, {h:.6f}]", "--set", "specimen.solid_fraction=0.59",
                         "--set", "loading.final_strain=0.02")
    check(code == 0, err)
    on = re.search(r"^on platens +(\d+) bottom, (\d+) top", out, re.M)
    check(on and min(int(on.group(1)), int(on.group(2))) >= 3, f"the flats carry too few spheres:\n{out}")
    with h5py.File(os.path.join(tmp, "results.h5"), "r") as f:
        x = f["particles/specimen/initial_position"][()]
        r = f["particles/specimen/radius"][()]
        rho = np.hypot(x[:, 0] - d / 2, x[:, 2] - h / 2)
        check(np.all(rho + r <= d / 2 * (1 + 1e-9)) and np.all(x[:, 1] - r >= -1e-12) and np.all(x[:, 1] + r <= t + 1e-12),
              "a sphere outside the disc")
        check(np.all(x[:, 2] - r >= -1e-12) and np.all(x[:, 2] + r <= h + 1e-12), "a sphere beyond a flat")
        o = f["observables"]
        force = 0.5 * (o["stress_top/value"][()] + o["stress_bottom/value"][()]) * f["parameters/derived/loaded_area"][0]
        check(abs(f["parameters/derived/loaded_area"][0] - d * t) < 1e-15, "the disc's loaded area is D t")
        check(f["parameters/test_kind"][()].decode() == "brazilian", "test_kind of a disc")
        expected = 2 * force.max() / (np.pi * d * t)
        got = scalar(f, "analysis/brazilian/tensile_strength")
        check(abs(got / expected - 1) < 1e-9, f"Brazilian strength {got} against 2 F / (pi D t) = {expected}")
    printed = re.search(r"^Brazilian +tensile strength ([0-9.]+) MPa", out, re.M)
    check(printed and abs(float(printed.group(1)) - got / 1e6) < 0.006, f"printed Brazilian strength:\n{out}")
    print(f"Brazilian disc: {len(r)} spheres, {on.group(1)} and {on.group(2)} on the flats, sigma_t {got / 1e6:.2f} MPa")


def test_envelope(binary, tmp):
    """The Mohr-Coulomb fit of tools/triaxial.py recovers c and phi from peaks made with them, and its standard
    errors match the spread of repeated noisy fits."""
    sys.path.insert(0, os.path.join(os.getcwd(), "tools"))
    from triaxial import envelope
    c, phi = 20.0, np.radians(35.0)
    k = (1 + np.sin(phi)) / (1 - np.sin(phi))
    sigma_c = 2 * c * np.cos(phi) / (1 - np.sin(phi))  # the closed forms inverted by the fit
    sigma3 = np.array([0, 0, 5, 5, 10, 10, 20, 20], float)
    exact = envelope(sigma3, sigma_c + k * sigma3)
    check(abs(exact["c_MPa"] - c) < 1e-9 and abs(exact["phi_deg"] - 35.0) < 1e-9, f"exact peaks: {exact}")
    rng = np.random.default_rng(1)
    fits = [envelope(sigma3, sigma_c + k * sigma3 + rng.normal(0, 3.0, len(sigma3))) for _ in range(400)]
    for key in ("c", "phi"):
        unit = "MPa" if key == "c" else "deg"
        spread = np.std([f[f"{key}_{unit}"] for f in fits])
        stated = np.median([f[f"{key}_se_{unit}"] for f in fits])
        check(abs(stated / spread - 1) < 0.2, f"{key}: stated standard error {stated:.3f}, spread {spread:.3f}")
    print(f"envelope: c {exact['c_MPa']:.3f} MPa and phi {exact['phi_deg']:.3f} deg recovered; standard errors "
          "within 20 % of the spread of 400 noisy fits")


def checkpoint_step(path):
    try:
        with h5py.File(path, "r") as f:
            return int(f["identity/step"][0])
    except (OSError, KeyError):
        return -1


def interrupted_is_straight(binary, args, straight, cut, straight_out):
    """SMALL run with `args` interrupted (SIGINT) after its first checkpoint at step 5000 and resumed: results.h5
    equal to the straight run's bit for bit. Returns the step it resumed at."""
    wall = float(re.search(r"wall time\s+([0-9.]+) s", straight_out).group(1))
    p = subprocess.Popen([binary, "run", SMALL, "--out", cut, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    deadline = time.time() + 120
    while checkpoint_step(os.path.join(cut, "checkpoint.h5")) < 5000 and p.poll() is None and time.time() < deadline:
        time.sleep(0.005)
    time.sleep(0.3 * wall)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate()
    check(p.returncode == 4, f"SIGINT: exit {p.returncode}\n{err}")
    code, out, err = run(binary, "resume", cut)
    check(code == 0, err)
    at = int(re.search(r"at step (\d+)", out).group(1))
    bad = compare_results(os.path.join(straight, "results.h5"), os.path.join(cut, "results.h5"))
    check(not bad, f"resumed at step {at}: differs in {bad}")
    return at


def test_class_ii(binary, tmp):
    """Class II (loading.protocol = "lateral_servo"): the platens follow the lateral gauges' expansion. Through the
    peak the expansion outruns its target and the platens back off (the stress-strain curve snaps back), the test
    ends when the expansion reaches its limit, and a run interrupted and resumed is the straight run bit for bit."""
    args = ("--threads", "1", "--set", "loading.protocol=lateral_servo", "--set", "loading.final_strain=0.03",
            "--set", "output.figures=false", "--set", "output.checkpoint_interval_steps=5000")
    straight, cut = tmp + "_straight", tmp + "_cut"
    code, out, err = run(binary, "run", SMALL, "--out", straight, *args)
    check(code == 0, err)
    with h5py.File(os.path.join(straight, "results.h5"), "r") as f:
        check(f["parameters/test_kind"][()].decode() == "lateral_servo_compression", "test_kind of a Class II test")
        o = f["observables"]
        strain, speed = o["strain/value"][()], o["loading/value"][()]
        time_ = o["strain/time"][()]
        expansion = -0.5 * (o["lateral_strain_x/value"][()] + o["lateral_strain_y/value"][()])
        rate = 0.25 * 0.03 / float(f["parameters/derived/initial_height"][0])
        peak = int(np.argmax(o["stress_top/value"][()]))
    check(speed.min() <= -0.99 and speed.max() == 1.0, f"the platens' speed ratio spans {speed.min()}..{speed.max()}")
    check(strain.max() - strain[-1] > 1e-4 and strain.max() < 0.03, "no snap-back: the strain never fell")
    # ahead of its target (by the band) wherever the platens back off at full speed: the servo reads the gauges
    backing = speed <= -0.99
    check(np.all(expansion[backing] >= rate * time_[backing] + 2e-4 - 5e-4), "backing off with the gauges behind")
    check(np.all(speed[:peak // 2] == 1.0), "the elastic stage is not at full speed")
    # the last sample (every 200 steps) comes at most an interval before the step that reached the limit
    check(expansion[-1] >= 0.019 and strain[-1] < 0.03, f"ended at expansion {expansion[-1]}, strain {strain[-1]}")
    at = interrupted_is_straight(binary, args, straight, cut, out)
    tool = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "compare_curves.py")
    r = subprocess.run(["/usr/bin/python3", tool, "--out", cut, f"straight (Class II)={straight}/results.h5",
                        f"resumed (Class II)={cut}/results.h5"], capture_output=True, text=True)
    check(r.returncode == 0 and os.path.getsize(os.path.join(cut, "curves.png")) > 10000 and "cut off" not in r.stderr,
          f"compare_curves.py: exit {r.returncode} {r.stderr}")
    print(f"Class II: peak at strain {strain[peak]:.5f}, the strain snapped back from {strain.max():.5f} to "
          f"{strain[-1]:.5f}, speed ratio down to {speed.min():.2f}, expansion {expansion[-1]:.4f} at the end; "
          f"interrupted and resumed at step {at}: identical")


def test_load_control(binary, tmp):
    """Load control (loading.protocol = "stress_rate"): the platens follow the axial stress, which is to grow at a
    constant rate. Up to near the peak the stress stays within the servo's band of its target, the test ends once the
    stress has fallen below half its peak (before the final strain), and a run interrupted and resumed is the straight
    run bit for bit."""
    rate, band = 3e9, 1e6
    args = ("--threads", "1", "--set", "loading.protocol=stress_rate", "--set", f"loading.stress_rate={rate}",
            "--set", f"loading.stress_band={band}", "--set", "loading.final_strain=0.05", "--set",
            "output.figures=false", "--set", "output.checkpoint_interval_steps=5000")
    straight, cut = tmp + "_straight", tmp + "_cut"
    code, out, err = run(binary, "run", SMALL, "--out", straight, *args)
    check(code == 0, err)
    with h5py.File(os.path.join(straight, "results.h5"), "r") as f:
        check(f["parameters/test_kind"][()].decode() == "stress_rate_compression", "test_kind of load control")
        o = f["observables"]
        strain, speed, time_ = o["strain/value"][()], o["loading/value"][()], o["strain/time"][()]
        sample_step = o["strain/step"][()]
        stress = 0.5 * (o["stress_top/value"][()] + o["stress_bottom/value"][()])
    peak = int(np.argmax(stress))
    # the servo's steady lag is its speed ratio times the band: within one band of the target until the stress
    # nears the peak (the platens' speed is capped at platens.top_velocity), but for the moments after a break
    rising = (time_ < 0.8 * time_[peak]) & (stress > 2 * band)
    error = np.abs(rate * time_[rising] - stress[rising])
    check(rising.sum() >= 100 and np.quantile(error, 0.95) <= band and error.max() <= 3 * band,
          f"the stress strays from its target by {np.quantile(error, 0.95) / 1e6:.2f} MPa (95 %), "
          f"{error.max() / 1e6:.2f} MPa (largest) before the peak")
    check(0.0 < np.median(speed[rising]) < 0.9 and np.mean(speed[rising] >= 1.0) < 0.05,
          f"the servo ran at full speed before the peak (median {np.median(speed[rising]):.2f}): not load control")
    # the servo reads the stress every step: the first step whose stress is below half the peak ends the test,
    # so no sample after the peak lies below it, and the last one (every 200 steps) is at most an interval before
    steps = int(re.search(r"over (\d+) steps", out).group(1))
    check(np.all(stress[peak:] >= 0.5 * stress[peak]) and sample_step[-1] >= steps - 200 and strain[-1] < 0.05
          and stress[-1] < 0.8 * stress[peak],
          f"ended at step {steps} (last sample {sample_step[-1]}), {stress[-1] / stress[peak]:.2f} of the peak, strain "
          f"{strain[-1]:.4f}")
    at = interrupted_is_straight(binary, args, straight, cut, out)
    print(f"load control: peak {stress[peak] / 1e6:.1f} MPa at strain {strain[peak]:.5f}, the stress within "
          f"{np.quantile(error, 0.95) / 1e6:.2f} MPa (95 %) of {rate / 1e9:g} GPa/s x t before it (median speed "
          f"ratio {np.median(speed[rising]):.2f}), ended at step {steps} after its fall below half of it; "
          f"interrupted and resumed at step {at}: identical")


def test_resume(binary, tmp):
    """A confined run killed (SIGKILL) during its hydrostatic stage, resumed, killed again in the axial stage and
    resumed ends bitwise equal to the uninterrupted run: the stage and its hold count come back from the checkpoint."""
    # a long hold keeps the hydrostatic stage going for thousands of steps after the first kill's checkpoint,
    # however late a loaded machine delivers the kill. It kills right after a checkpoint while results.h5 is
    # flushed every 100 steps, so a kill often lands inside a flush: the resume has to rebuild the file from its
    # intact rows (io/h5_rebuild.hpp).
    args = ("--threads", "1", "--set", "confinement.pressure=10e6", "--set", "loading.final_strain=0.003",
            "--set", "confinement.hold_steps=8000",
            "--set", "output.checkpoint_interval_steps=600", "--set", "output.interval_steps=100",
            "--set", "output.figures=false")
    straight, cut = tmp + "_straight", tmp + "_cut"
    code, out, err = run(binary, "run", SMALL, "--out", straight, *args)
    check(code == 0, err)
    with h5py.File(os.path.join(straight, "results.h5"), "r") as f:
        stage = f["observables/stage/value"][()]
        end = int(f["observables/stage/step"][int(np.argmax(stage > 0.5))])
    check(end > 6000, f"the hydrostatic stage ends at step {end}: too early for a kill inside it")
    kills = []
    for target in (1200, end + 3000):  # inside the hydrostatic stage (its hold count running), then in the loading
        cmd = [binary, "run", SMALL, "--out", cut, *args] if not kills else [binary, "resume", cut]
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        deadline = time.time() + 300
        while checkpoint_step(os.path.join(cut, "checkpoint.h5")) < target and p.poll() is None and time.time() < deadline:
            time.sleep(0.005)
        p.send_signal(signal.SIGKILL)
        p.wait()
        kills.append(checkpoint_step(os.path.join(cut, "checkpoint.h5")))
        check(kills[-1] >= 0, f"no checkpoint before the kill ({cmd[1]}): {p.stderr.read() if p.stderr else ''}")
    code, out, err = run(binary, "resume", cut)
    check(code == 0, f"resume after kills at checkpoints {kills} (stage ends at {end}): {err}")
    bad = compare_results(os.path.join(straight, "results.h5"), os.path.join(cut, "results.h5"))
    check(not bad, f"killed at checkpoints {kills} (stage ends at {end}): differs in {bad}")
    check(kills[0] < end < kills[1], f"kills at {kills}, the stage ends at step {end}")
    print(f"confined run killed at its checkpoints of steps {kills} (hydrostatic stage to step {end}), resumed twice: "
          "every series identical to the straight run")


if __name__ == "__main__":
    sys.exit(main({name[5:]: fn for name, fn in globals().items() if name.startswith("test_")}))
