"""aedem from Python: build a case, run it in parts, look at the scene, read the results.

    import aedem
    case = aedem.Case.load("cases/scenes/small_pack.toml")
    case.set("material.youngs_modulus", 3e10)
    sim = aedem.Simulation(case, out="out/e30", threads=1)
    sim.run(until_strain=0.01, every=500, callback=lambda s: print(s.step, s.strain, len(s.breaks)))
    sim.run()                                   # to the end: analysis and figures as `aedem run`
    res = aedem.open("out/e30")
    stress = res["observables/stress_top/value"]   # a numpy array with .unit == "Pa"

The run is the command line's own (the same results.h5, bit for bit on the
same thread count). docs/python.md documents every call.
"""
import os
import sys

from . import _core
from ._core import CaseError, OutputError
from ._locations import TOOLS as _TOOLS
from .case import Case
from .results import Quantity, Results, open  # noqa: A004 - aedem.open is the results reader
from .statistics import analyze, gutenberg_richter
from .simulation import InstabilityError, Simulation

__version__ = _core.__version__

__all__ = ["Case", "Simulation", "Results", "Quantity", "open", "analyze", "gutenberg_richter", "CaseError",
           "OutputError", "InstabilityError", "__version__"]
