"""aedem.open: a run's results.h5 (or a catalogue's analysis.h5) as numpy arrays with units."""
import os

import h5py
import numpy as np


class Quantity(np.ndarray):
    """A numpy array with the `unit` its dataset states (docs/output.md). Arithmetic gives plain behaviour
    (the unit is carried along unchanged, not converted: it names the stored values)."""

    def __new__(cls, values, unit=""):
        q = np.asarray(values).view(cls)
        q.unit = unit
        return q

    def __array_finalize__(self, obj):
        self.unit = getattr(obj, "unit", "")

    def __repr__(self):
        return f"{np.asarray(self)!r} [{self.unit}]"


def _text(value):
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.ndarray) and value.dtype.kind in "SO" and value.size == 1:
        return _text(value.reshape(-1)[0])
    return value


def _unit(dataset):
    u = dataset.attrs.get("unit", "")
    return _text(u) if u is not None else ""


class Results:
    """One results file, opened afresh at each read (so a live run's file can be followed).

    r["observables/stress_top/value"]  -> Quantity (.unit "Pa")
    r.series("stress_top")             -> (time, value) Quantities of an observable
    r.observables                      -> {name: value Quantity} of every observable
    r.breaks / r.events                -> the break log / the AE catalogue as numpy structured arrays
    r.analysis                         -> {"gutenberg_richter": {"b_mle": ..., ...}, ...}
    r.status, r.version, r.seed, r.case_text, r.parameters (derived quantities)
    """

    def __init__(self, path):
        path = os.fspath(path)
        if os.path.isdir(path):
            for name in ("results.h5", "analysis.h5"):
                if os.path.exists(os.path.join(path, name)):
                    path = os.path.join(path, name)
                    break
            else:
                raise FileNotFoundError(f"{path}: holds neither results.h5 nor analysis.h5")
        if not os.path.exists(path):
            raise FileNotFoundError(f"{path}: no such file")
        self.path = path

    def _file(self):
        return h5py.File(self.path, "r", locking=False)

    def __getitem__(self, name):
        with self._file() as f:
            if name not in f:
                raise KeyError(f"{self.path}: no dataset '{name}'")
            d = f[name]
            if isinstance(d, h5py.Group):
                raise KeyError(f"{self.path}: '{name}' is a group (keys: {', '.join(d.keys())})")
            value = d[()]
            if d.dtype.kind in "SO":
                return _text(value)
            return Quantity(value, _unit(d))

    def __contains__(self, name):
        with self._file() as f:
            return name in f

    def keys(self, group="/"):
        """Every dataset under `group`, as paths."""
        out = []
        with self._file() as f:
            f[group].visititems(lambda n, o: out.append(f"{group.strip('/')}/{n}".strip("/"))
                                if isinstance(o, h5py.Dataset) else None)
        return out

    def series(self, name):
        """(time, value) of the observable `name` (see docs/output.md for the names)."""
        return self[f"observables/{name}/time"], self[f"observables/{name}/value"]

    @property
    def observables(self):
        with self._file() as f:
            if "observables" not in f:
                return {}
            return {n: Quantity(g["value"][()], _unit(g["value"])) for n, g in f["observables"].items()
                    if isinstance(g, h5py.Group) and "value" in g}

    def table(self, group):
        """The columns of `group` as one numpy structured array (a column of shape [E][k] becomes a field of k
        values; columns of another length are left out); units: aedem.results.units(table)."""
        with self._file() as f:
            if group not in f:
                return np.zeros(0)
            columns = {n: d for n, d in f[group].items() if isinstance(d, h5py.Dataset) and d.shape}
            if not columns:
                return np.zeros(0)
            # the group's rows: the length most of its columns have (/events/ae also holds the
            # break-to-event map, one row per break)
            lengths = [d.shape[0] for d in columns.values()]
            length = max(set(lengths), key=lambda n: (lengths.count(n), n))
            columns = {n: d for n, d in columns.items() if d.shape[0] == length and d.dtype.kind not in "SO"}
            fields = [(n, d.dtype, d.shape[1:]) for n, d in columns.items()]
            units = {n: _unit(d) for n, d in columns.items()}
            dtype = np.dtype(fields, metadata={"units": units})
            out = np.zeros(length, dtype=dtype)
            for n, d in columns.items():
                out[n] = d[()]
            return out

    @property
    def breaks(self):
        return self.table("events/breaks")

    @property
    def events(self):
        return self.table("events/ae")

    @property
    def analysis(self):
        """/analysis as nested dictionaries; one-value datasets as numbers, the rest as Quantities."""
        def read(g):
            out = {}
            for n, o in g.items():
                if isinstance(o, h5py.Group):
                    out[n] = read(o)
                elif o.dtype.kind in "SO":
                    out[n] = _text(o[()])
                else:
                    v = o[()]
                    out[n] = v.reshape(-1)[0].item() if np.ndim(v) and np.size(v) == 1 else Quantity(v, _unit(o))
            return out
        with self._file() as f:
            return read(f["analysis"]) if "analysis" in f else {}

    def _attr(self, name):
        with self._file() as f:
            return _text(f.attrs.get(name, ""))

    status = property(lambda self: self._attr("status"), doc="running, completed, stopped: <cause>, interrupted at step N")

    def _parameter(self, name):
        with self._file() as f:
            if f"parameters/{name}" not in f:
                return None
            v = f[f"parameters/{name}"][()]
            v = _text(v)
            return v.reshape(-1)[0].item() if isinstance(v, np.ndarray) and v.size == 1 else v

    version = property(lambda self: self._parameter("version"))
    seed = property(lambda self: self._parameter("seed"))
    case_text = property(lambda self: self._parameter("case_text"))

    @property
    def parameters(self):
        """The derived quantities of the run (/parameters/derived), {name: Quantity}."""
        with self._file() as f:
            if "parameters/derived" not in f:
                return {}
            return {n: Quantity(d[()], _unit(d)) for n, d in f["parameters/derived"].items()}

    def __repr__(self):
        return f"aedem.Results({self.path!r}, status {self.status!r})"


def units(table):
    """The units of a structured array from Results.table (breaks, events)."""
    return (table.dtype.metadata or {}).get("units", {})


def open(path):  # noqa: A001 - the module's reader, as h5py.File opens
    """A run's output folder (its results.h5), a catalogue analysis folder (analysis.h5), or either file."""
    return Results(path)
