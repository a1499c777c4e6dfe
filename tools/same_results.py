#!/usr/bin/python3
"""Whether two results.h5 files hold the same results, dataset by dataset and bit for bit.

Usage: same_results.py A/results.h5 B/results.h5 [--ignore NAME ...]

Compares every dataset's values and every attribute. The run's own metadata (argv, version, wall times, thread
counts, the generator's seconds) differs between any two runs and is left out; --ignore leaves out more names
(a dataset or group's last path component). Prints each difference and exits 1 if there is one.
"""
import sys

import h5py
import numpy as np

RUN_METADATA = {"argv", "version", "generator_seconds", "wall_seconds", "wall_seconds_0", "threads_used",
                "threads_used_0", "host", "started", "finished", "timings"}


def items(f, ignore):
    out = {}

    def visit(name, obj):
        if any(part in ignore for part in name.split("/")):
            return
        out[name] = obj
    f.visititems(visit)
    return out


def same_values(a, b):
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    x, y = a[()], b[()]
    if isinstance(x, np.ndarray) and x.dtype.kind == "f":
        return x.tobytes() == y.tobytes()
    return np.array_equal(x, y) if isinstance(x, np.ndarray) else x == y


def main(argv):
    paths = [a for a in argv if not a.startswith("--")]
    ignore = set(RUN_METADATA)
    if "--ignore" in argv:
        ignore.update(argv[argv.index("--ignore") + 1:])
        paths = argv[:argv.index("--ignore")]
    if len(paths) != 2:
        sys.exit(__doc__)
    with h5py.File(paths[0], "r") as fa, h5py.File(paths[1], "r") as fb:
        a, b = items(fa, ignore), items(fb, ignore)
        differ = [f"only in {paths[0]}: {n}" for n in sorted(set(a) - set(b))]
        differ += [f"only in {paths[1]}: {n}" for n in sorted(set(b) - set(a))]
        compared = 0
        for n in sorted(set(a) & set(b)):
            if isinstance(a[n], h5py.Dataset):
                compared += 1
                if not same_values(a[n], b[n]):
                    differ.append(f"differs: {n}")
            for k in set(a[n].attrs) | set(b[n].attrs):
                if k in ignore:
                    continue
                va, vb = a[n].attrs.get(k), b[n].attrs.get(k)
                if not (np.array_equal(va, vb) if isinstance(va, np.ndarray) else va == vb):
                    differ.append(f"attribute differs: {n}@{k}")
    for d in differ:
        print(d)
    print(f"{compared} datasets compared, {len(differ)} differences")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
