"""AE statistics on a script's own arrays, by the engine's own rules (docs/ae.md)."""
import os
import tempfile
import types

import numpy as np

from . import _core
from .results import Results


def gutenberg_richter(magnitudes, bin_width=0.1, bootstrap=1000, seed=1):
    """The Gutenberg-Richter fit of `magnitudes` as `aedem analyze` makes it: Mc (maximum curvature, goodness
    of fit), b by maximum likelihood (Aki-Utsu, Shi-Bolt sigma, bootstrap interval) and least squares. Values
    that cannot be computed (too few events above Mc) are NaN and `valid` is False, never 0."""
    m = np.asarray(magnitudes, dtype=float).ravel()
    if not np.all(np.isfinite(m)):
        raise ValueError("magnitudes must be finite")
    return types.SimpleNamespace(**_core.gutenberg_richter(m.tolist(), float(bin_width), int(bootstrap), int(seed)))


_COLUMNS = ("time", "x", "y", "z", "energy", "magnitude", "strain", "stress")


def analyze(catalogue, out=None, lc=0.0, tc=0.0, onset_fraction=0.01, overwrite=False):
    """A laboratory catalogue's AE analysis, as `aedem analyze CATALOGUE.csv --out OUT` (without figures).

    `catalogue`: a CSV path, or columns: a dict of arrays or a numpy structured array with time, x, y, z and
    energy or magnitude (or both), optionally strain and stress; other columns are kept. The columns are
    written to OUT/catalogue.csv (every digit kept) and read by the command line's own reader. `out`: the
    analysis folder (default: a new temporary one). Returns the analysis as aedem.Results (analysis.h5)."""
    out = os.fspath(out) if out is not None else tempfile.mkdtemp(prefix="aedem_catalogue_")
    if isinstance(catalogue, (str, os.PathLike)):
        csv = os.fspath(catalogue)
    else:
        os.makedirs(out, exist_ok=True)
        csv = os.path.join(out, "catalogue.csv")
        _write_csv(catalogue, csv)
    _core.analyze_catalogue(csv, out, float(lc), float(tc), float(onset_fraction), bool(overwrite))
    return Results(os.path.join(out, "analysis.h5"))


def _write_csv(catalogue, path):
    if isinstance(catalogue, np.ndarray) and catalogue.dtype.names:
        columns = {n: catalogue[n] for n in catalogue.dtype.names}
    elif isinstance(catalogue, dict):
        columns = {str(k): np.asarray(v) for k, v in catalogue.items()}
    else:
        raise TypeError("a catalogue is a CSV path, a dict of columns or a numpy structured array")
    lengths = {len(np.atleast_1d(v)) for v in columns.values()}
    if len(lengths) != 1:
        raise ValueError(f"the catalogue's columns differ in length: "
                         f"{ {k: len(np.atleast_1d(v)) for k, v in columns.items()} }")
    names = list(columns)
    rows = zip(*(np.atleast_1d(columns[n]).tolist() for n in names))
    with open(path, "w") as fh:
        fh.write(",".join(names) + "\n")
        for row in rows:
            fh.write(",".join(repr(v) if isinstance(v, float) else str(v) for v in row) + "\n")
