#!/usr/bin/python3
"""Where a whole run's time goes: a `perf record` of `aedem run` grouped into the engine's parts.

Usage: profile_summary.py PERF_DATA RUN_LOG OUT_JSON

Reads `perf report --stdio --sort comm,dso,symbol` of PERF_DATA (every process the run started: the figures' Python
too) and the run's console output (its wall time line), and writes OUT_JSON: each part's share of the samples,
the symbols behind it, the run's wall time and steps, and the machine. bench/profile_paper_run.sh makes both
inputs; tools/docs_tables.py turns OUT_JSON into docs/performance.md's profile table.
"""
import json
import platform
import re
import subprocess
import sys

# (part, what it is, how a symbol or shared object is recognised), first match wins
PARTS = [
    ("bond loop", "the parallel bonds' law, damage and the bonded pairs' contacts", r"::bond_loop<"),
    ("contact loop", "the unbonded candidates' contact and rolling laws", r"::contact_loop<"),
    ("platen loop", "the spheres against the platens", r"::platen_loop<"),
    ("record gather", "particle records turned into arrays for the law loops (random reads)", r"gather_records"),
    ("integration", "leapfrog, local damping and the force reduction", r"leapfrog|::gather<|ThreadForces"),
    ("step region", "the per-step parallel region's own work (partial sums, the break log)", r"::region<"),
    ("particle packing", "positions and motion packed for the step", r"pack_particles"),
    ("OpenMP waits", "threads waiting at the step's barriers, fork and join (libgomp)", r"^libgomp"),
    ("neighbour lists", "Verlet displacement check, cell search, rebuilds, spring carry, Morton order",
     r"max_displacement|CellGrid|find_pairs|carry_springs|maybe_rebuild|map_bonded|remap_contacts|morton|"
     r"reorder_scene|permute|VerletList"),
    ("set-up", "the specimen generated and relaxed, bonds made", r"OverlapSystem|fire_relax|generate|Generator|"
     r"make_bonds|shrink"),
    ("recorders and output", "sensors, kinetic recorder, HDF5 writes, the AE analysis", r"KineticRecorder|Sensor|"
     r"^libhdf5|H5|ae::|analy"),
]
FIGURES = ("figures (Python)", "the figures drawn after the run (every sample of the python3 process)")


def report(data):
    text = subprocess.run(["perf", "report", "-i", data, "--stdio", "--sort", "comm,dso,symbol", "--percent-limit",
                           "0"], capture_output=True, text=True, check=True).stdout
    rows = []
    for line in text.splitlines():
        # share, process, shared object, [.] or [k], the symbol (perf pads it with columns of its own)
        m = re.match(r"\s*([0-9.]+)%\s+(\S+)\s+(\S+)\s+\[[.k]\]\s+(.*?)(?:\s{2,}.*)?$", line)
        if m:
            rows.append((float(m.group(1)), m.group(2), m.group(3), m.group(4).strip()))
    return rows


def part_of(comm, dso, symbol):
    if comm.startswith("python"):
        return FIGURES[0]
    for name, _, pattern in PARTS:
        if re.search(pattern, symbol) or re.search(pattern, dso):
            return name
    return "other"


def main(argv):
    if len(argv) != 4:
        print(__doc__)
        return 1
    data, log, out = argv[1:]
    rows = report(data)
    total = sum(r[0] for r in rows)
    shares, symbols = {}, {}
    for share, comm, dso, symbol in rows:
        p = part_of(comm, dso, symbol)
        shares[p] = shares.get(p, 0.0) + share / total
        symbols.setdefault(p, []).append((share / total, symbol if not symbol.startswith("0x") else dso))
    with open(log) as f:
        text = f.read()
    wall = re.search(r"wall time\s+([0-9.]+) s \(([0-9.]+) us per step over (\d+) steps\), (\d+) breaks", text)
    model = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")),
                 platform.processor())
    flags = next((line for line in open("/proc/cpuinfo") if line.startswith("flags")), "")
    header = subprocess.run(["perf", "report", "-i", data, "--header-only"], capture_output=True, text=True).stdout
    captured = re.search(r"captured on\s*:\s*(.*)", header)
    result = {
        "captured": captured.group(1).strip() if captured else "",
        "machine": {"cpu": model, "avx512": " avx512f" in flags, "cores": len(
            [line for line in open("/proc/cpuinfo") if line.startswith("processor")])},
        "run": {"wall_seconds": float(wall.group(1)), "us_per_step": float(wall.group(2)),
                "steps": int(wall.group(3)), "breaks": int(wall.group(4))} if wall else {},
        "command": re.search(r"^# (.*)$", text, re.M).group(1) if re.search(r"^# (.*)$", text, re.M) else "",
        "parts": [{"part": name, "meaning": meaning, "share": shares.get(name, 0.0),
                   "top_symbols": list(dict.fromkeys(s for _, s in sorted(symbols.get(name, []), reverse=True)))[:3]}
                  for name, meaning in [(n, m) for n, m, _ in PARTS] + [FIGURES, ("other", "everything else")]],
    }
    with open(out, "w") as f:
        json.dump(result, f, indent=1)
    for p in result["parts"]:
        print(f"{100 * p['share']:6.2f} %  {p['part']}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
