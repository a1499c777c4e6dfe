"""aedem.Simulation: a run stepped from Python, through the command line's own run loop."""
import math
import os
import sys

import numpy as np

from . import _core
from ._locations import TOOLS
from .case import Case

PARTICLE_UNITS = {
    "id": "1", "motion": "1 (0 free, 1 fixed, 2 driven)", "x": "m", "y": "m", "z": "m",
    "vx": "m/s", "vy": "m/s", "vz": "m/s", "wx": "rad/s", "wy": "rad/s", "wz": "rad/s",
    "fx": "N", "fy": "N", "fz": "N", "tx": "N m", "ty": "N m", "tz": "N m",
    "radius": "m", "mass": "kg", "inv_mass": "1/kg", "inv_inertia": "1/(kg m^2)",
}
BOND_UNITS = {
    "id": "1", "i": "1 (particle index)", "j": "1 (particle index)", "rest_distance": "m", "disk_radius": "m",
    "kn": "N/m", "ks": "N/m", "k_twist": "N m/rad", "k_bend": "N m/rad", "tensile_strength": "Pa",
    "shear_strength": "Pa", "fn": "N (effective, compression positive)", "fsx": "N", "fsy": "N", "fsz": "N",
    "mn": "N m", "msx": "N m", "msy": "N m", "msz": "N m", "kappa": "1 (damage history)",
}
BREAK_UNITS = {
    "step": "1", "time": "s", "bond": "1 (bond id)", "i": "1 (particle id)", "j": "1 (particle id)", "x": "m",
    "y": "m", "z": "m", "mode": "1 (0 tensile, 1 shear)", "sigma": "Pa", "tau": "Pa", "energy": "J",
    "force": "N", "branch": "m",
}


class InstabilityError(RuntimeError):
    """The integration left its stability region (the message names the step, the cause and dt); results.h5
    holds everything up to the last sample."""


class _Store:
    """Zero-copy, read-only numpy views of one of the scene's stores, one array per field (structure of
    arrays, in the engine's current order: use `id` to follow a particle). A view is valid until the next
    step, which may reorder the store or, for bonds, shrink it: copy what you keep."""

    def __init__(self, names, get, units):
        self._names, self._get, self.units = names, get, units

    def __getattr__(self, name):
        if name.startswith("_") or name not in self._names:
            raise AttributeError(f"no field '{name}' (fields: {', '.join(self._names)})")
        return self._get(name)

    def __getitem__(self, name):
        return self.__getattr__(name)

    def keys(self):
        return list(self._names)

    def __len__(self):
        return len(self._get(self._names[0]))


class Simulation:
    """One run of a case into its output folder, stepped in parts.

    Simulation(case, out=None, threads=None, fixed_threads=False, overwrite=False, force=False, python=None)
      case      an aedem.Case or a case file's path
      out       the output folder (default out/<case name>); made if its parent exists, as `aedem run --out`
      threads   OpenMP threads at most (default: the cores this process may use); fewer are used while they
                step faster unless fixed_threads
      overwrite replace an existing results.h5; force: run with a dt above the stable limit
      python    the interpreter that draws the figures (default: this one)
    The folder is claimed (locked against a second writer) until close().
    """

    def __init__(self, case, out=None, threads=None, fixed_threads=False, overwrite=False, force=False, python=None,
                 *, _core_sim=None):
        if _core_sim is not None:
            self._sim = _core_sim
            return
        if not isinstance(case, Case):
            case = Case.load(case)
        if threads is None:
            threads = len(os.sched_getaffinity(0))
        if isinstance(threads, bool) or int(threads) != threads or not 1 <= threads <= 4096:
            raise ValueError(f"threads = {threads!r}: a whole number from 1 to 4096")
        argv = f"python: aedem.Simulation({case.path!r}, out={out!r}, threads={threads})"
        self._sim = _core._Simulation(case._case, os.fspath(out) if out else "", int(threads), bool(fixed_threads),
                                      bool(overwrite), bool(force), python or sys.executable, TOOLS, argv)

    @classmethod
    def resume(cls, out, threads=0, fixed_threads=False, python=None):
        """Continues the run whose checkpoint is OUT/checkpoint.h5, as `aedem resume OUT` (threads 0: as started)."""
        return cls(None, _core_sim=_core._Simulation._resume(os.fspath(out), int(threads), bool(fixed_threads),
                                                             python or sys.executable, TOOLS))

    # --- stepping -------------------------------------------------------------------------------------------

    def run(self, until_strain=None, until_time=None, steps=None, every=None, callback=None):
        """Steps until the platen strain reaches `until_strain`, the time `until_time` (s), `steps` more steps
        have run, or the test ends, whichever comes first. With `every` and `callback`, callback(sim) is called
        every `every` steps; it returning False stops the run there. Returns "paused" (the run can go on) or
        "completed" (the run ended: results.h5 is complete, the analysis and figures are done as after
        `aedem run`). Ctrl-C (SIGINT) stops it as it stops `aedem run`: a checkpoint is written, then
        KeyboardInterrupt is raised; `aedem resume OUT` or Simulation.resume(OUT) continues it."""
        if self.ended:
            raise RuntimeError(f"the run has ended ({self.status})")
        if callback is not None and not every:
            raise ValueError("a callback needs every=N (steps between calls)")
        strain = math.inf if until_strain is None else float(until_strain)
        time = math.inf if until_time is None else float(until_time)
        if math.isnan(strain) or math.isnan(time):
            raise ValueError("until_strain and until_time must be numbers, not NaN")
        for name, n in (("steps", steps), ("every", every)):
            if n is not None and (isinstance(n, bool) or int(n) != n or n < (0 if name == "steps" else 1)):
                raise ValueError(f"{name} = {n!r}: a whole number of steps ({'0 or more' if name == 'steps' else '1 or more'})")
        last = None if steps is None else self.step_count + int(steps)
        try:
            while True:
                chunk = -1 if last is None else last - self.step_count
                if every:
                    chunk = int(every) if chunk < 0 else min(chunk, int(every))
                if chunk == 0:
                    return "paused"
                before = self.step_count
                end, signalled = self._sim.advance(chunk, strain, time)
                if end != "paused":
                    return self._ended(end, signalled)
                whole = self.step_count - before == int(every or 0)  # the callback's `every` steps are done
                if whole and callback is not None and callback(self) is False:
                    return "paused"
                if self.strain >= strain or self.time >= time or (last is not None and self.step_count >= last):
                    return "paused"
        except KeyboardInterrupt:
            # Ctrl-C in Python code (a callback): the checkpoint the engine writes at a stop
            if not self._sim.closed and not self._sim.ended:
                self._sim.interrupt()
                self._sim.finish()
            raise

    def step(self, n=1):
        """Runs n steps (fewer at the end of the test); returns as run() does."""
        return self.run(steps=n)

    def _ended(self, end, signalled):
        code, signalled_after = self._sim.finish()
        if end == "interrupted" and signalled:
            raise KeyboardInterrupt(f"aedem: interrupted at step {self.step_count}; checkpoint written in {self.folder}")
        if end == "instability":
            raise InstabilityError(f"{self.folder}: {self.status}")
        if end == "interrupted":
            raise _core.OutputError(f"{self.folder}: {self.status}")
        if signalled_after:
            raise KeyboardInterrupt(f"aedem: stopped during the analysis or figures of {self.folder}")
        if code != 0:
            raise RuntimeError(f"{self.folder}: the run completed but its analysis or figures failed (exit {code})")
        return "completed"

    def close(self):
        """Ends the simulation: a run that has not ended is checkpointed and marked interrupted (resumable); the
        folder's lock is released."""
        if self._sim.closed:
            return
        if not self._sim.ended:
            self._sim.interrupt()
            self._sim.finish()
        self._sim.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    # --- state ----------------------------------------------------------------------------------------------

    @property
    def ended(self):
        return self._sim.closed or self._sim.ended

    @property
    def status(self):
        """results.h5's status: running, completed, stopped: <cause>, interrupted at step N."""
        import h5py
        with h5py.File(os.path.join(self.folder, "results.h5"), "r", locking=False) as f:
            s = f.attrs.get("status", "")
        return s.decode() if isinstance(s, bytes) else str(s)

    folder = property(lambda self: self._sim.folder, doc="the output folder")
    step_count = property(lambda self: self._sim.step, doc="steps done (the engine's step index)")
    time = property(lambda self: self._sim.time, doc="simulated time (s)")
    dt = property(lambda self: self._sim.dt, doc="time step (s)")
    strain = property(lambda self: self._sim.strain, doc="platen strain (compression positive)")
    steps_to_end = property(lambda self: self._sim.steps_to_end, doc="the step a monotonic test ends at")
    kernel = property(lambda self: self._sim.kernel, doc="the kernel stepping the scene")

    @property
    def particles(self):
        """Views of the particle store: id, motion, x, y, z, vx.., wx.., fx.., tx.., radius, mass, ... (.units)."""
        return _Store(self._sim.particle_names(), self._sim.particle_array, PARTICLE_UNITS)

    @property
    def bonds(self):
        """Views of the intact bonds: id, i, j (particle indices), fn, fsx.., mn, msx.., kappa, constants (.units).
        Damage D: bond_damage(); particle ids of the ends: bond_particle_ids()."""
        return _Store(self._sim.bond_names(), self._sim.bond_array, BOND_UNITS)

    def bond_damage(self):
        """The damage law's D of each intact bond (a new array, in the order of `bonds`)."""
        return self._sim.bond_damage()

    def bond_particle_ids(self):
        """(B, 2) particle ids of each intact bond's ends (a new array)."""
        ids = self._sim.particle_array("id")
        return np.stack([ids[self._sim.bond_array("i")], ids[self._sim.bond_array("j")]], axis=1)

    def positions(self):
        """(N, 3) positions (m), a new array in the store's order."""
        p = self.particles
        return np.stack([p.x, p.y, p.z], axis=1)

    @property
    def breaks(self):
        """The break log so far: a read-only numpy structured array over the engine's own records (step, time,
        bond, i, j (particle ids), x, y, z, mode, sigma, tau, energy, force[3], branch[3]); units: BREAK_UNITS.
        Valid until the next step."""
        return self._sim.breaks()

    def platen(self, name="top"):
        """The index of the platen `name` ("top", "bottom" or a wall's own name)."""
        if name == "top" and self._sim.top_platen >= 0:
            return self._sim.top_platen
        if name == "bottom" and self._sim.bottom_platen >= 0:
            return self._sim.bottom_platen
        names = self._sim.platen_names()
        if name not in names:
            raise KeyError(f"no platen '{name}' (platens: {', '.join(names)})")
        return names.index(name)

    def platen_velocity(self, name="top"):
        """The platen's prescribed velocity (m/s), a 3-tuple."""
        return self._sim.platen_velocity(self.platen(name))

    def set_platen_velocity(self, velocity, name="top"):
        """Prescribes the platen's velocity (m/s) from the next step on; kept in checkpoints. A cyclic protocol
        sets the top platen's velocity itself every step."""
        vx, vy, vz = (float(v) for v in velocity)
        self._sim.set_platen_velocity(self.platen(name), vx, vy, vz)

    def platen_force(self, name="top"):
        """The force (N) the platen exerted on the particles in the last step."""
        return self._sim.platen_force(self.platen(name))

    def results(self):
        """The run's results.h5 (readable while the run goes: it is flushed at every sample)."""
        from .results import open as open_results
        return open_results(self.folder)

    def __repr__(self):
        return f"aedem.Simulation({self.folder!r}, step {self.step_count} of {self.steps_to_end}, strain {self.strain:.5f})"
