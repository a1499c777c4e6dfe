#!/usr/bin/python3
"""A run stopped at the AE onset, and a look at the damaged bonds there.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/stop_at_onset.py [--out out/onset] [--case CASE]

The run goes in parts of 200 steps; the callback stops it once 1 % of the bonds have broken (the onset
rule of docs/ae.md, by count of breaks). It then prints the damage of the intact bonds, where the broken
ones were, and leaves the run resumable (`aedem resume OUT` continues it to the end).
"""
import argparse
import os

import numpy as np

import aedem

HERE = os.path.dirname(os.path.abspath(__file__))
SMALL = os.path.join(HERE, "..", "..", "cases", "scenes", "small_pack.toml")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/onset")
    ap.add_argument("--case", default=SMALL)
    ap.add_argument("--fraction", type=float, default=0.01, help="broken fraction of the bonds that stops the run")
    a = ap.parse_args()
    case = aedem.Case.load(a.case)
    case.set("loading.final_strain", 0.01)
    bonds = int(case.validate()["bond_count"].value)
    sim = aedem.Simulation(case, out=a.out, threads=1, overwrite=True)
    wanted = max(1, int(np.ceil(a.fraction * bonds)))
    status = sim.run(every=200, callback=lambda s: len(s.breaks) < wanted)
    breaks = sim.breaks.copy()  # a view of the engine's log: copied before anything steps again
    damage = sim.bond_damage()
    print(f"{status} at step {sim.step_count}, strain {sim.strain:.5f}: {len(breaks)} of {bonds} bonds broken "
          f"({100 * len(breaks) / bonds:.1f} %)")
    if len(breaks):
        print(f"  first break at t = {breaks['time'][0] * 1e3:.4f} ms; tensile {np.mean(breaks['mode'] == 0) * 100:.0f} %; "
              f"released {breaks['energy'].sum():.3g} J")
        print(f"  broken bonds' centres: z from {breaks['z'].min() * 1e3:.1f} to {breaks['z'].max() * 1e3:.1f} mm")
    damaged = damage > 0
    print(f"  intact bonds: {len(damage)}, damaged (D > 0): {damaged.sum()}, largest D {damage.max():.3f}, "
          f"mean D of the damaged {damage[damaged].mean() if damaged.any() else 0:.3f}")
    print(f"  largest loading ratio kappa of an intact bond: {sim.bonds.kappa.max():.3f} (damage starts above 1)")
    ids = sim.bond_particle_ids()[damaged]
    print(f"  particles carrying damaged bonds: {len(np.unique(ids))}")
    sim.close()  # not ended: checkpointed and marked interrupted
    print(f"  results.h5 status: {aedem.open(a.out).status}; continue with: aedem resume {a.out}")


if __name__ == "__main__":
    main()
