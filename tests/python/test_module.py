"""aedem for Python: cases and their errors, runs equal to the command line's, callbacks, views,
Ctrl-C, the AE statistics on a script's arrays."""
import os
import signal
import threading

import h5py
import numpy as np
import pytest

import aedem
from conftest import SMALL, SOURCE, run_cli

# the small pack through its first breaks, without figures (seconds)
SETS = {"loading.final_strain": 0.006, "output.figures": False}


def small_case(**more):
    case = aedem.Case.load(SMALL)
    for key, value in {**SETS, **more}.items():
        case.set(key, value)
    return case


def cli_sets(**more):
    out = []
    for key, value in {**SETS, **more}.items():
        out += ["--set", f"{key}={aedem.case.toml_value(value)}"]
    return out


def run_data(folder):
    """Every observable series and break column of a results.h5, as arrays."""
    data = {}
    with h5py.File(os.path.join(folder, "results.h5"), "r") as f:
        for group in ("observables", "events/breaks"):
            def visit(name, obj, group=group):
                if isinstance(obj, h5py.Dataset):
                    data[f"{group}/{name}"] = obj[()]
            f[group].visititems(visit)
    return data


def assert_bitwise_equal(a, b):
    assert sorted(a) == sorted(b), set(a) ^ set(b)
    differ = [k for k in a if a[k].shape != b[k].shape or not np.array_equal(a[k], b[k], equal_nan=True)]
    assert not differ, f"{len(differ)} series differ: {differ[:6]}"


# --- cases --------------------------------------------------------------------------------------------------

def test_case_file_errors_name_file_line_and_key(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[case]\nseed = 3\n[specimen]\ncuont = 200\n")
    with pytest.raises(aedem.CaseError, match=r"bad\.toml:4:1: key 'specimen\.cuont': unknown key"):
        aedem.Case.load(bad)
    bad.write_text("[specimen]\ncount = -5\n")
    with pytest.raises(aedem.CaseError, match=r"bad\.toml:2:\d+: key 'specimen\.count'"):
        aedem.Case.load(bad)
    bad.write_text("[specimen\n")
    with pytest.raises(aedem.CaseError, match=r"bad\.toml:1:\d+: syntax error"):
        aedem.Case.load(bad)
    with pytest.raises(aedem.CaseError, match="nowhere.toml"):
        aedem.Case.load(tmp_path / "nowhere.toml")


def test_case_dict_and_set_errors_name_the_key():
    with pytest.raises(aedem.CaseError, match=r"<dict>:\d+:\d+: key 'material\.youngs_modlus': unknown key"):
        aedem.Case({"material": {"youngs_modlus": 3e10}})
    case = aedem.Case({"specimen": {"count": 150}, "material.youngs_modulus": 2e10})
    assert case.overrides == []
    with pytest.raises(aedem.CaseError, match=r"material\.youngs_modulus.*out of range"):
        case.set("material.youngs_modulus", -1.0)
    assert case.overrides == [], "a refused value is not kept"
    case.set("material.youngs_modulus", 3.5e10)
    assert "youngs_modulus = 35000000000" in case.resolved_toml.replace(".0", "")
    with pytest.raises(aedem.CaseError, match="no_such.key"):
        case.set("no_such.key", 1)


def test_validate_returns_the_derived_quantities_and_refuses_an_unstable_dt():
    derived = small_case().validate()
    assert derived["particle_count"] == (200.0, "1")
    assert derived["dt"].unit == "s" and 0 < derived["dt"].value < derived["dt_limit"].value
    assert derived["bond_count"].value > 300
    case = small_case()
    case.set("integration.dt", 5 * derived["dt_limit"].value)
    with pytest.raises(aedem.CaseError, match=r"integration\.dt.*above the stable limit"):
        case.validate()


# --- runs ---------------------------------------------------------------------------------------------------

def test_a_python_run_in_parts_equals_the_command_line_run(binary, tmp_path):
    code, out, err = run_cli(binary, "run", SMALL, "--out", str(tmp_path / "cli"), "--threads", "1", *cli_sets())
    assert code == 0, err
    sim = aedem.Simulation(small_case(), out=tmp_path / "py", threads=1)
    calls = []
    assert sim.run(until_strain=0.002, every=997, callback=lambda s: calls.append(s.step_count)) == "paused"
    sim.step(1234)
    assert sim.run(every=3001, callback=lambda s: calls.append(s.step_count)) == "completed"
    sim.close()
    assert len(calls) > 10
    cli, py = run_data(tmp_path / "cli"), run_data(tmp_path / "py")
    assert len(cli["events/breaks/step"]) > 20, "the comparison goes through breaks"
    assert_bitwise_equal(cli, py)
    with h5py.File(tmp_path / "py" / "results.h5", "r") as f:
        assert f.attrs["status"] in (b"completed", "completed") and f.attrs["analysis"] in (b"complete", "complete")


def test_a_cyclic_run_in_parts_equals_the_command_line_run(binary, tmp_path):
    """The cyclic protocol's state (cycle, direction, the leg's peak) is saved at every pause and taken back."""
    cyclic = os.path.join(SOURCE, "cases", "scenes", "kaiser_cyclic_small.toml")
    code, out, err = run_cli(binary, "run", cyclic, "--out", str(tmp_path / "cli"), "--threads", "1",
                             "--set", "output.figures=false")
    assert code == 0, err
    sim = aedem.Simulation(aedem.Case.load(cyclic).set("output.figures", False), out=tmp_path / "py", threads=1)
    calls = []
    assert sim.run(every=2999, callback=lambda s: calls.append(s.step_count)) == "completed"
    sim.close()
    assert len(calls) > 10
    cli, py = run_data(tmp_path / "cli"), run_data(tmp_path / "py")
    assert set(np.unique(cli["observables/cycle/value"])) == {0.0, 1.0, 2.0}, "the comparison goes through reloads"
    assert_bitwise_equal(cli, py)


def test_callbacks_see_the_state_advance(tmp_path):
    sim = aedem.Simulation(small_case(), out=tmp_path / "run", threads=1)
    seen = []

    def look(s):
        p = s.particles
        seen.append((s.step_count, s.time, s.strain, len(s.breaks), float(np.mean(p.z[p.motion == 0])), p.z.copy()))

    sim.run(until_strain=0.005, every=2000, callback=look)
    steps = [x[0] for x in seen]
    assert steps == list(range(2000, 2000 * (len(seen) + 1), 2000))
    assert all(b[1] > a[1] and b[2] > a[2] and b[3] >= a[3] for a, b in zip(seen, seen[1:]))
    assert seen[-1][3] > seen[0][3], "breaks appear as the strain grows"
    assert not np.array_equal(seen[0][5], seen[-1][5]), "the particles moved between calls"
    assert abs(seen[-1][1] - seen[-1][0] * sim.dt) < 1e-12
    # a callback returning False stops there; the run goes on afterwards
    at = sim.step_count
    assert sim.run(every=100, callback=lambda s: s.step_count < at + 300) == "paused" and sim.step_count == at + 300
    sim.close()


def test_views_have_the_shapes_and_units_of_the_stores(tmp_path):
    case = small_case()
    derived = case.validate()
    n, nb = int(derived["particle_count"].value), int(derived["bond_count"].value)
    sim = aedem.Simulation(case, out=tmp_path / "run", threads=1)
    sim.run(steps=10)
    p, b = sim.particles, sim.bonds
    assert set(p.keys()) >= {"id", "x", "y", "z", "vx", "vy", "vz", "wx", "radius", "mass", "motion"}
    for name in p.keys():
        a = p[name]
        assert a.shape == (n,) and not a.flags.writeable and not a.flags.owndata, name
    assert p.units["x"] == "m" and p.units["vz"] == "m/s" and p.units["mass"] == "kg" and p.units["fx"] == "N"
    assert sorted(p.id.tolist()) == list(range(n)), "ids survive the engine's reordering"
    with pytest.raises(ValueError):
        p.x[0] = 1.0  # read-only
    assert p.x.dtype == np.float64 and p.id.dtype == np.uint32
    assert b.fn.shape == (nb,) and b.units["fn"].startswith("N") and b.units["kn"] == "N/m"
    # the radius view is the stored radius: mass = density 4/3 pi r^3
    assert np.allclose(p.mass, 2500.0 * 4.0 / 3.0 * np.pi * p.radius ** 3, rtol=1e-12)
    assert sim.positions().shape == (n, 3) and sim.bond_particle_ids().shape == (nb, 2)
    assert np.all(sim.bond_damage() == 0.0)
    sim.run(until_strain=0.0055)
    br = sim.breaks.copy()  # the view is valid until the next step
    assert len(br) > 0 and len(sim.bonds) == nb - len(br), "broken bonds leave the store"
    assert br.dtype.names[:5] == ("step", "time", "bond", "i", "j") and br["force"].shape == (len(br), 3)
    assert not sim.breaks.flags.writeable
    assert np.all(np.diff(br["step"]) >= 0) and np.all(br["energy"] > 0)
    broken = set(br["bond"].tolist())
    assert not broken & set(sim.bonds.id.tolist()), "a broken bond is no longer in the store"
    sim.run()
    sim.close()
    res = aedem.open(tmp_path / "run")
    assert np.array_equal(res.breaks["bond"][: len(br)], br["bond"])
    assert res["observables/stress_top/value"].unit == "Pa"
    t, v = res.series("kinetic_energy")
    assert t.unit == "s" and v.unit == "J" and len(t) == len(v)
    assert res.status == "completed" and res.seed == 7 and res.version == aedem.__version__


def test_a_case_from_a_dictionary_runs_and_resumes(binary, tmp_path):
    table = {"case": {"seed": 11}, "specimen": {"box": [0.04, 0.04, 0.04], "count": 200},
             "loading": {"final_strain": 0.004}, "output": {"interval_steps": 200, "figures": False}}
    case = aedem.Case(table)
    assert case.name == "case" and case.path == "<dict>", "a dictionary's case is named 'case' (out/case by default)"
    sim = aedem.Simulation(case, out=tmp_path / "dict", threads=1)
    sim.run(until_strain=0.002)
    sim.close()  # not ended: checkpointed, resumable
    assert (tmp_path / "dict" / "checkpoint.h5").exists()
    assert aedem.open(tmp_path / "dict").status.startswith("interrupted at step")
    code, out, err = run_cli(binary, "resume", str(tmp_path / "dict"))
    assert code == 0, err
    # the same case as a file, run straight
    (tmp_path / "case.toml").write_text(aedem.case.to_toml(table))
    code, out, err = run_cli(binary, "run", str(tmp_path / "case.toml"), "--out", str(tmp_path / "file"), "--threads", "1")
    assert code == 0, err
    assert_bitwise_equal(run_data(tmp_path / "file"), run_data(tmp_path / "dict"))


def test_ctrl_c_leaves_a_resumable_run(binary, tmp_path):
    case = small_case(**{"loading.final_strain": 0.02})
    sim = aedem.Simulation(case, out=tmp_path / "run", threads=1)
    handler = signal.getsignal(signal.SIGINT)
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sim.run()
    timer.join()
    assert signal.getsignal(signal.SIGINT) is handler, "Python's own SIGINT handler is back"
    stopped_at = sim.step_count
    assert 0 < stopped_at < sim.steps_to_end, "the signal came while the engine stepped"
    sim.close()
    assert (tmp_path / "run" / "checkpoint.h5").exists()
    assert aedem.open(tmp_path / "run").status == f"interrupted at step {stopped_at}"
    resumed = aedem.Simulation.resume(tmp_path / "run")
    assert resumed.step_count == stopped_at
    assert resumed.run() == "completed"
    resumed.close()
    code, out, err = run_cli(binary, "run", SMALL, "--out", str(tmp_path / "straight"), "--threads", "1",
                             *cli_sets(**{"loading.final_strain": 0.02}))
    assert code == 0, err
    assert_bitwise_equal(run_data(tmp_path / "straight"), run_data(tmp_path / "run"))
    # and after all that, Ctrl-C in plain Python is KeyboardInterrupt as ever
    with pytest.raises(KeyboardInterrupt):
        signal.raise_signal(signal.SIGINT)


def test_bad_arguments_are_refused_before_anything_runs(tmp_path):
    with pytest.raises(ValueError, match="threads"):
        aedem.Simulation(small_case(), out=tmp_path / "t0", threads=0)
    assert not (tmp_path / "t0").exists()
    with pytest.raises(aedem.CaseError, match="parent folder"):
        aedem.Simulation(small_case(), out=tmp_path / "no" / "such", threads=1)
    sim = aedem.Simulation(small_case(), out=tmp_path / "run", threads=1)
    for kwargs in ({"every": 0, "callback": print}, {"steps": -3}, {"until_strain": float("nan")}, {"every": 2.5},
                   {"callback": print}):
        with pytest.raises(ValueError):
            sim.run(**kwargs)
    assert sim.step_count == 0
    sim.close()


def test_a_second_writer_is_refused(tmp_path):
    sim = aedem.Simulation(small_case(), out=tmp_path / "run", threads=1)
    with pytest.raises(aedem.CaseError, match=r"in use by PID \d+ \(python: aedem\.Simulation"):
        aedem.Simulation(small_case(), out=tmp_path / "run", threads=1, overwrite=True)
    sim.close()
    with pytest.raises(aedem.CaseError, match="exists; pass"):
        aedem.Simulation(small_case(), out=tmp_path / "run", threads=1)


# --- statistics on a script's arrays ------------------------------------------------------------------------

def test_gutenberg_richter_and_analyze_on_arrays(binary, tmp_path):
    rng = np.random.default_rng(3)
    n = 2000
    m = np.round((-4.05 - np.log10(1 - rng.random(n)) / 1.3) * 10) / 10  # b = 1.3, binned at 0.1
    g = aedem.gutenberg_richter(m)
    assert g.valid and abs(g.b_mle - 1.3) < 3 * g.b_mle_shi_bolt_sigma + 0.03
    few = aedem.gutenberg_richter([-3.0, -2.9])
    assert not few.valid and np.isnan(few.b_mle)
    t = np.sort(rng.random(n)) * 10.0
    catalogue = {"time": t, "x": rng.random(n), "y": rng.random(n), "z": rng.random(n), "magnitude": m,
                 "channel": np.arange(n) % 4}
    res = aedem.analyze(catalogue, out=tmp_path / "lab")
    gr = res.analysis["gutenberg_richter"]
    assert gr["b_mle"] == pytest.approx(g.b_mle, rel=1e-12, abs=0), "one rule for arrays and catalogues"
    assert "catalogue/channel" in res
    # the command line on the CSV the module wrote gives the same analysis
    code, out, err = run_cli(binary, "analyze", str(tmp_path / "lab" / "catalogue.csv"), "--out", str(tmp_path / "cli"))
    assert code == 0, err
    assert aedem.open(tmp_path / "cli").analysis["gutenberg_richter"]["b_mle"] == gr["b_mle"]
    with pytest.raises(aedem.CaseError, match="overwrite"):
        aedem.analyze(catalogue, out=tmp_path / "lab")
    with pytest.raises(ValueError, match="differ in length"):
        aedem.analyze({"time": [0.0, 1.0], "x": [0.0]}, out=tmp_path / "bad")
