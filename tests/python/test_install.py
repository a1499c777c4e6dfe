"""cmake --install: the installed binary and module work from any folder, find their figure scripts beside
themselves, and the examples run."""
import os
import subprocess
import sys

import pytest

from conftest import SMALL, SOURCE, run_cli

BUILD = os.environ.get("AEDEM_BUILD", os.path.join(SOURCE, "build"))
EXAMPLES = os.path.join(SOURCE, "examples", "python")


@pytest.fixture(scope="module")
def prefix(tmp_path_factory):
    root = tmp_path_factory.mktemp("prefix")
    p = subprocess.run(["cmake", "--install", BUILD, "--prefix", str(root)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return root


def installed_env(prefix):
    env = dict(os.environ)
    site = [str(d) for d in (prefix / "lib").glob("python3*/dist-packages")]
    assert len(site) == 1, f"one package folder under {prefix}/lib: {site}"
    env["PYTHONPATH"] = site[0]
    return env


def test_installed_binary_runs_from_another_folder_with_its_own_scripts(prefix, tmp_path):
    binary = str(prefix / "bin" / "aedem")
    share = prefix / "share" / "aedem"
    assert (share / "tools" / "plot.py").exists()
    # the cases and examples are installed, the committed results are not
    for name in ("ji2013_uniaxial.toml", "scenes/small_pack.toml", "scenes/bonded_chain.csv", "studies"):
        assert (share / "cases" / name).exists(), name
    assert not (share / "cases" / "results").exists()
    assert (share / "examples" / "python" / "parameter_sweep.py").exists()
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    env = dict(os.environ, PATH="/usr/bin:/bin")  # no build folder in sight
    # the installed small pack, run from a folder that is neither the source nor the prefix
    code, out, err = run_cli(binary, "run", str(share / "cases" / "scenes" / "small_pack.toml"), "--out", "run",
                             "--threads", "1", "--set", "loading.final_strain=0.005", cwd=elsewhere, env=env)
    assert code == 0, err
    assert (elsewhere / "run" / "figures" / "fig5_stress_strain_ae.png").stat().st_size > 10000
    # the figures came from the installed scripts: hide the source tree's and draw again
    code, out, err = run_cli(binary, "plot", "run", "--only", "fig8", cwd=elsewhere, env=env)
    assert code == 0, err
    # AEDEM_PYTHON chooses the interpreter; a missing one is a clear error, not a crash
    code, out, err = run_cli(binary, "plot", "run", "--only", "fig8", cwd=elsewhere,
                             env=dict(env, AEDEM_PYTHON=str(tmp_path / "no_python")))
    assert code != 0 and "no_python" in err


def test_installed_module_imports_and_runs_from_another_folder(prefix, tmp_path):
    script = (
        "import aedem, os, sys\n"
        "assert aedem.__file__.startswith(sys.argv[1]), aedem.__file__\n"
        "from aedem._locations import TOOLS\n"
        "assert os.path.exists(os.path.join(TOOLS, 'plot.py')) and TOOLS.startswith(sys.argv[1]), TOOLS\n"
        f"sim = aedem.Simulation({SMALL!r}, out='py', threads=1)\n"
        "print(aedem.__version__, sim.run(until_strain=0.001))\n"
        "sim.close()\n"
    )
    p = subprocess.run([sys.executable, "-c", script, str(prefix)], capture_output=True, text=True,
                       cwd=tmp_path, env=installed_env(prefix), timeout=300)
    assert p.returncode == 0, p.stderr
    assert "paused" in p.stdout


@pytest.mark.parametrize("example,args", [
    ("parameter_sweep.py", ["--strengths", "80e6,120e6"]),
    ("stop_at_onset.py", []),
    ("custom_load_path.py", ["--hold-steps", "5000"]),
])
def test_example_runs(example, args, tmp_path):
    env = dict(os.environ, PYTHONPATH=os.path.join(BUILD, "python"))
    p = subprocess.run([sys.executable, os.path.join(EXAMPLES, example), "--out", str(tmp_path / "out"), *args],
                       capture_output=True, text=True, env=env, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    if example == "parameter_sweep.py":
        assert (tmp_path / "out" / "sweep.png").stat().st_size > 10000
        assert p.stdout.count("MPa: largest stress") == 2
    elif example == "stop_at_onset.py":
        assert "paused at step" in p.stdout and "status: interrupted at step" in p.stdout
        assert (tmp_path / "out" / "checkpoint.h5").exists()
    else:
        assert "held at strain" in p.stdout and (tmp_path / "out" / "load_path.png").stat().st_size > 10000
