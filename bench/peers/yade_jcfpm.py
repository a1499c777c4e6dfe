# Run by Yade (`yade -n -x -j1 bench/peers/yade_jcfpm.py`), not by python3: the paper specimen's spheres and bonds
# (a JSON file written by yade_paper.py, path in AEDEM_YADE_SPEC) stepped at rest with Yade's JCFpm model, then the
# wall time per step written as JSON to AEDEM_YADE_OUT. The bonds are the specimen's own: the first step detects
# every pair within the largest bonded gap (cohesive from iteration 0), every detected pair that is not one of the
# specimen's bonds is erased, and detection goes back to touching spheres.
import json
import math
import os
import time

from yade import config

spec = json.load(open(os.environ["AEDEM_YADE_SPEC"]))
steps = int(os.environ.get("AEDEM_YADE_STEPS", "2000"))
factor = float(spec["detection_factor"])

O.materials.append(JCFpmMat(type=1, young=spec["young"], poisson=spec["poisson"], density=spec["density"],
                            frictionAngle=math.atan(spec["friction"]), tensileStrength=1e12, cohesion=1e12,
                            label="rock"))
for (x, y, z), r in zip(spec["x"], spec["r"]):
    O.bodies.append(sphere((x, y, z), r, material="rock"))

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=factor, label="bounds")]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=factor, label="geometry")],
                    [Ip2_JCFpmMat_JCFpmMat_JCFpmPhys(cohesiveTresholdIteration=1)],
                    [Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM()]),
    NewtonIntegrator(damping=0.0),
]
O.dt = spec["dt"]
O.step()
bounds.aabbEnlargeFactor = 1.0
geometry.interactionDetectionFactor = 1.0

want = {(min(a, b), max(a, b)) for a, b in spec["bonds"]}
found = [(i.id1, i.id2) for i in O.interactions if i.isReal]
extra = [(a, b) for a, b in found if (min(a, b), max(a, b)) not in want]
for a, b in extra:
    O.interactions.erase(a, b)
cohesive = sum(1 for i in O.interactions if i.isReal and i.phys.isCohesive)

start = time.time()
O.run(steps, True)
wall = time.time() - start
with open(os.environ["AEDEM_YADE_OUT"], "w") as f:
    json.dump({"us_per_step": 1e6 * wall / steps, "steps": steps, "cohesive_bonds": cohesive,
               "specimen_bonds": len(want), "erased_pairs": len(extra),
               "interactions_after": sum(1 for i in O.interactions if i.isReal), "threads": O.numThreads,
               "version": f"Yade {config.version}"}, f)
