#!/usr/bin/python3
"""Stiff and extreme cases (cases/stability/): each must run with a bounded energy error or stop cleanly, and
never write a NaN.

Usage: test_stability.py AEDEM_BINARY TEST_NAME   (run from the source folder)
"""
import os
import re
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_runs import all_finite, check, main, run  # noqa: E402

S = "cases/stability/"


def run_case(binary, case, out, *args, threads="2"):
    code, stdout, stderr = run(binary, "run", S + case, "--out", out, "--threads", threads, *args)
    return code, stdout, stderr


def modulus(path):
    with h5py.File(path, "r") as f:
        return float(f["analysis/specimen/elastic_modulus"][0])


def energies(path):
    with h5py.File(path, "r") as f:
        v = lambda n: f[f"observables/{n}/value"][()]  # noqa: E731
        return v("kinetic_energy") + v("bond_strain_energy") + v("contact_strain_energy"), f["observables/strain/step"][()]


def test_stiff(binary, tmp):
    """E0 x 100 with the estimator's dt: stable, and the modulus scales by 100 (linear elasticity)."""
    code, out, err = run_case(binary, "stiff_x1.toml", tmp + "_x1")
    check(code == 0, err)
    code, out, err = run_case(binary, "stiff_x100.toml", tmp + "_x100")
    check(code == 0, err)
    for d in ("_x1", "_x100"):
        bad = all_finite(f"{tmp}{d}/results.h5")
        check(not bad, f"non-finite values in {d}: {bad}")
    e1, e100 = modulus(tmp + "_x1/results.h5"), modulus(tmp + "_x100/results.h5")
    check(abs(e100 / e1 / 100.0 - 1.0) < 0.03, f"modulus ratio {e100 / e1:.2f}, expected 100")
    print(f"stiff x100: E = {e100 / 1e9:.1f} GPa against {e1 / 1e9:.2f} GPa at x1 (ratio {e100 / e1:.1f})")


def test_polydisperse(binary, tmp):
    """Diameters 1-10 mm in one bonded specimen: cells and time step cope."""
    code, out, err = run_case(binary, "polydisperse_1to10.toml", tmp)
    check(code == 0, err)
    path = f"{tmp}/results.h5"
    check(not all_finite(path), "non-finite values")
    with h5py.File(path, "r") as f:
        r = f["particles/specimen/radius"][()]
        stress = f["observables/stress_top/value"][()]
    check(r.max() / r.min() > 7.0, f"size ratio only {r.max() / r.min():.1f}")
    check(stress.max() > 1e6, "the pack carried no load")
    dt = re.search(r"dt / critical = ([0-9.]+)", out).group(1)
    print(f"polydisperse: diameters {2e3 * r.min():.2f}-{2e3 * r.max():.2f} mm (ratio {r.max() / r.min():.1f}), "
          f"dt/critical {dt}, stable, peak stress {stress.max() / 1e6:.1f} MPa")


def test_tiny_particles(binary, tmp):
    """0.1 mm spheres (1e-9 kg): stable, and the modulus equals that of the same pack at 7 mm (scale-free model)."""
    code, out, err = run_case(binary, "tiny_particles.toml", tmp + "_tiny")
    check(code == 0, err)
    code, out, err = run_case(binary, "stiff_x1.toml", tmp + "_ref")
    check(code == 0, err)
    check(not all_finite(tmp + "_tiny/results.h5"), "non-finite values")
    et, er = modulus(tmp + "_tiny/results.h5"), modulus(tmp + "_ref/results.h5")
    check(abs(et / er - 1.0) < 0.05, f"tiny pack modulus {et / 1e9:.2f} GPa vs {er / 1e9:.2f} GPa")
    with h5py.File(tmp + "_tiny/results.h5", "r") as f:
        m = f["particles/specimen/mass"][()]
    print(f"tiny particles: masses {m.min():.2e}-{m.max():.2e} kg, E = {et / 1e9:.2f} GPa vs {er / 1e9:.2f} GPa at 7 mm")


def test_impact(binary, tmp):
    """A platen hitting the bonded pack at 100 m/s: the run ends cleanly (completed or stopped), no NaN."""
    code, out, err = run_case(binary, "impact_100ms.toml", tmp)
    check(code in (0, 3), f"exit {code}: {err}")
    path = f"{tmp}/results.h5"
    check(not all_finite(path), "non-finite values")
    with h5py.File(path, "r") as f:
        status = f.attrs["status"].decode()
        breaks = len(f["events/breaks/time"])
        nb = len(f["connectivity/bonds"])
    check(breaks > 0, "an impact at 100 m/s breaks bonds")
    print(f"impact 100 m/s: exit {code}, status '{status[:60]}', {breaks} of {nb} bonds broken")


def test_critical_dt(binary, tmp):
    """dt at 0.9 x and 1.1 x the critical step (the estimate, checked against bisection in the unit tests): 0.9 runs,
    1.1 is refused without --force and stopped with exit 3 and its cause with it."""
    case = "cases/scenes/small_pack.toml"
    args = ("--set", "loading.final_strain=0.001", "--set", "integration.dt_safety=1", "--set", "output.figures=false",
            "--set", "bonds.tensile_strength_mean=1e12", "--set", "bonds.shear_strength_mean=1e12")
    code, out, err = run(binary, "run", case, "--out", tmp + "_09", "--set", "integration.dt_ratio=0.9", *args)
    check(code == 0, f"0.9 x critical: exit {code} {err}")
    check(not all_finite(tmp + "_09/results.h5"), "non-finite values at 0.9 x")
    code, out, err = run(binary, "run", case, "--out", tmp + "_11", "--set", "integration.dt_ratio=1.1", *args)
    check(code == 1 and "above the stable limit" in err, f"1.1 x without --force: exit {code} {err}")
    code, out, err = run(binary, "run", case, "--out", tmp + "_11f", "--set", "integration.dt_ratio=1.1", "--force", *args)
    check(code == 3, f"1.1 x forced: exit {code}, expected 3\n{err}")
    check("numerical instability" in err and "dt forced with --force" in err, err)
    check(not all_finite(tmp + "_11f/results.h5"), "non-finite values written by the unstable run")
    cause = err.strip().splitlines()[-1]
    print(f"critical dt: 0.9 x runs; 1.1 x refused (exit 1), forced: exit 3, '{cause[:150]}'")


def test_undamped_cluster(binary, tmp):
    """10^7 undamped steps of an elastic bonded cluster: the energy drift is reported and bounded. The drift is a
    property of the trajectory, which is chaotic: four realisations (dt 7.4e-8 and 7.6e-8 s, two builds) drifted by
    +0.5 % to +2.7 % of E0 with bands of 0.9 % to 3.3 %, so the bounds are 5 % and 6 %: they catch a blow-up or a
    systematic gain of energy, not one realisation's round-off."""
    code, out, err = run_case(binary, "elastic_cluster_undamped.toml", tmp, threads="1")
    check(code == 0, err)
    e, step = energies(f"{tmp}/results.h5")
    check(step[-1] >= 9_999_999, f"only {step[-1]} steps")
    drift = (e[-1] - e[0]) / e[0]
    band = (e.max() - e.min()) / e[0]
    check(abs(drift) < 0.05 and band < 0.06, f"energy drift {drift:.2e}, band {band:.2e}")
    print(f"undamped cluster: {step[-1] + 1} steps, energy drift {drift:+.2e} of E0, band {band:.2e} "
          f"({len(e)} samples)")


def test_zero_strength(binary, tmp):
    """Bonds of 1 Pa: all break in the first step; the run continues as a granular pack, the AE analysis copes."""
    code, out, err = run_case(binary, "zero_strength.toml", tmp)
    check(code == 0, err)
    path = f"{tmp}/results.h5"
    check(not all_finite(path), "non-finite values")
    with h5py.File(path, "r") as f:
        steps = f["events/breaks/step"][()]
        nb = len(f["connectivity/bonds"])
        ev = len(f["events/ae/id"])
        t_last = float(f["events/breaks/time"][()].max())
    # The specimen starts stress-free, so a bond breaks when the first disturbance from the platen reaches it: all
    # must be gone within twice the time a shear wave (about 2000 m/s here) needs to cross the 4 cm pack.
    # (a bonded pair with no other bond or contact is never loaded and may survive)
    check(len(steps) >= 0.99 * nb, f"{len(steps)} of {nb} bonds broke")
    check(t_last < 2 * 0.04 / 2000.0, f"the last bond broke at {t_last:.3g} s")
    print(f"zero strength: {len(steps)} of {nb} bonds broke between steps {steps.min()} and {steps.max()} (t <= {t_last:.2e} s, "
          f"as the first disturbance crosses the pack), {ev} AE events, run completed")


def test_large_overlaps(binary, tmp):
    """30 % initial overlaps: a clear outcome (completed with bounded energy, or a stop naming the cause), no NaN."""
    code, out, err = run_case(binary, "large_overlaps.toml", tmp)
    check(code in (0, 3), f"exit {code}: {err}")
    path = f"{tmp}/results.h5"
    check(not all_finite(path), "non-finite values")
    e, step = energies(path)
    check(e[-1] <= e[0] * 1.0001, f"energy grew from {e[0]:.3g} to {e[-1]:.3g} J")
    print(f"large overlaps: exit {code}; stored + kinetic energy {e[0]:.3g} J at the start, {e[-1]:.3g} J at the end "
          "(the dashpots dissipate, nothing is created)")


def test_leaving_domain(binary, tmp):
    """Particles flying away at 10 m/s: they keep their velocity, nothing is lost, the run completes."""
    code, out, err = run_case(binary, "leaving_domain.toml", tmp)
    check(code == 0, err)
    path = f"{tmp}/results.h5"
    check(not all_finite(path), "non-finite values")
    with h5py.File(path, "r") as f:
        ke = f["observables/kinetic_energy/value"][()]
    check(abs(ke[-1] / ke[0] - 1.0) < 1e-9, f"kinetic energy {ke[0]} -> {ke[-1]}")
    print(f"leaving the domain: kinetic energy {ke[0]:.4g} J kept to {abs(ke[-1] / ke[0] - 1):.1e}, run completed")


if __name__ == "__main__":
    sys.exit(main({name[5:]: fn for name, fn in globals().items() if name.startswith("test_")}))
