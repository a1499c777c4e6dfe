#!/usr/bin/python3
"""The communication model of aedem across ranks: bytes and messages per rank per step, and projected scaling.

Inputs, all committed:
- bench/results/comm_counts.json (`build/bench/comm_counts`): real recursive-bisection decompositions of the lattice
  specimens (7 mm spheres, 10^4 to 10^8) for 1 to 1024 ranks, with the most particles, ghost copies held and sent,
  and exchange partners of any rank;
- bench/results/bench_scaling.json: the measured single-node step (2 threads, the fast kernel) of the same lattice
  specimens from 27 to 10^6 spheres, the compute time of a rank (interpolated in log-log between the sizes, linear in
  the count beyond the largest).

The model of one step of the worst rank (no overlap of communication with computation, a conservative choice):
  compute  = step time of (owned + ghosts held) particles on one node (ghosts at the full per-particle cost: they are
             packed, gathered and their pairs computed; a bound from above);
  exchange = 2 messages per partner (positions and velocities out, forces back) x latency
             + (ghosts sent x 80 B + ghosts held x 48 B) / bandwidth
             (id and position, velocity, spin in double out; force and torque in double back);
  reduce   = the collectives of a step of `mpirun aedem run`, each ceil(log2 P) rounds at the latency (recursive
             doubling): three all-reductions in the distributed kernel (the largest displacement, the step's sums,
             the largest step over radius) and two broadcasts of rank 0's stop and checkpoint decisions; the
             merge of a step's break records and rank 0's gathers of particles for its recorders are left out
             (a few steps in ten gather: not modelled).
Strong scaling: efficiency = t(N, 1) / (P t(N, P)). Weak scaling at n spheres per rank: the decomposition measured
with the nearest count per rank, its ghosts scaled by (n / count)^(2/3) (they fill a surface).

Usage: tools/comm_model.py [--counts bench/results/comm_counts.json]. Writes bench/results/comm_model.json.
"""
import bisect
import json
import math
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
COLLECTIVES_PER_STEP = 5  # mpi/distributed_kernel.cpp: 3 all-reductions; app/rank_follower.hpp RankObserver: 2 broadcasts
GHOST_OUT_BYTES = 8 + 9 * 8  # id, position, velocity, spin
GHOST_BACK_BYTES = 6 * 8     # force, torque
INTERCONNECTS = {
    "InfiniBand HDR (1.5 us, 12 GB/s)": (1.5e-6, 12e9),
    "10 Gb Ethernet (20 us, 1.1 GB/s)": (20e-6, 1.1e9),
}


def node_step(scaling):
    """Seconds per step of one 2-thread node for a count of spheres, from the measured lattice steps."""
    pts = sorted((b["particles"], b["real_time"] * 1e-6) for b in scaling["benchmarks"]
                 if b.get("aggregate_name") == "median" and b["run_name"].startswith("lattice_step_fast/")
                 and b["run_name"].split("/")[2] == "2")
    xs = [math.log(p) for p, _ in pts]

    def t(n):
        if n <= pts[0][0]:
            return pts[0][1]
        if n >= pts[-1][0]:
            return pts[-1][1] * n / pts[-1][0]
        k = bisect.bisect_right(xs, math.log(n))
        (n0, t0), (n1, t1) = pts[k - 1], pts[k]
        w = (math.log(n) - math.log(n0)) / (math.log(n1) - math.log(n0))
        return math.exp(math.log(t0) + w * (math.log(t1) - math.log(t0)))
    return t, pts


def step(case, node, latency, bandwidth, ghost_scale=1.0, owned=None):
    owned = case["owned_max"] if owned is None else owned
    held, sent = case["ghosts_held_max"] * ghost_scale, case["ghosts_sent_max"] * ghost_scale
    p = case["ranks"]
    compute = node(owned + held)
    messages = 2 * case["neighbours_max"]
    bytes_out = sent * GHOST_OUT_BYTES + held * GHOST_BACK_BYTES
    exchange = messages * latency + bytes_out / bandwidth if p > 1 else 0.0
    reduce = COLLECTIVES_PER_STEP * math.ceil(math.log2(p)) * latency if p > 1 else 0.0
    return {"compute_s": compute, "exchange_s": exchange, "reduce_s": reduce, "total_s": compute + exchange + reduce,
            "messages": messages, "bytes": bytes_out}


def main():
    args = sys.argv[1:]
    counts_path = os.path.join(ROOT, "bench/results/comm_counts.json")
    if "--counts" in args:
        counts_path = args[args.index("--counts") + 1]
    with open(counts_path) as f:
        counts = json.load(f)
    with open(os.path.join(ROOT, "bench/results/bench_scaling.json")) as f:
        scaling = json.load(f)
    node, pts = node_step(scaling)
    cases = counts["cases"]
    sizes = sorted({c["spheres"] for c in cases})
    out = {"inputs": {"counts": os.path.relpath(counts_path, ROOT), "halo_m": counts["halo"],
                      "node_steps_measured": [{"spheres": p, "s_per_step": t} for p, t in pts],
                      "node_steps_date": scaling["context"]["date"],
                      "bytes_per_ghost_out": GHOST_OUT_BYTES, "bytes_per_ghost_back": GHOST_BACK_BYTES,
                      "interconnects": {k: {"latency_s": v[0], "bandwidth_B_per_s": v[1]} for k, v in INTERCONNECTS.items()}},
           "strong": [], "weak": []}
    for name, (lat, bw) in INTERCONNECTS.items():
        for n in sizes:
            one = next(c for c in cases if c["spheres"] == n and c["ranks"] == 1)
            t1 = step(one, node, lat, bw)["total_s"]
            for c in sorted((c for c in cases if c["spheres"] == n), key=lambda c: c["ranks"]):
                s = step(c, node, lat, bw)
                out["strong"].append({"interconnect": name, "spheres": n, "ranks": c["ranks"], **s,
                                      "ghosts_held_max": c["ghosts_held_max"], "owned_max": c["owned_max"],
                                      "efficiency": t1 / (c["ranks"] * s["total_s"])})
        for per_rank in (10**5, 10**6):
            base = None
            for p in sorted({c["ranks"] for c in cases}):
                near = min((c for c in cases if c["ranks"] == p),
                           key=lambda c: abs(math.log(c["spheres"] / p) - math.log(per_rank)))
                scale = (per_rank / (near["spheres"] / p)) ** (2.0 / 3.0)
                s = step(near, node, lat, bw, ghost_scale=scale, owned=per_rank)
                if p == 1:
                    base = s["total_s"]
                out["weak"].append({"interconnect": name, "spheres_per_rank": per_rank, "ranks": p,
                                    "spheres": per_rank * p, "from_decomposition_of": near["spheres"], **s,
                                    "efficiency": base / s["total_s"]})
    with open(os.path.join(ROOT, "bench/results/comm_model.json"), "w") as f:
        json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
