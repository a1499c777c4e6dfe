"""aedem.Case: a case file or a dictionary, checked key by key as the command line checks it."""
import math
import os
from collections import namedtuple

from . import _core

# A derived quantity of a validated case: value and unit.
Derived = namedtuple("Derived", "value unit")

# Keys whose values are file paths: a dictionary's relative paths are made
# absolute when the case is made, so the case means the same from any folder
# (its text is written into the run's folder and read from there on resume).
_PATH_KEYS = ("specimen.csv", "bonds.csv")


def toml_value(value):
    """A Python value as a TOML value (the text `--set key=value` takes)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        text = repr(value)
        return text if any(c in text for c in ".en") else text + ".0"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if hasattr(value, "tolist"):  # numpy scalars and arrays
        return toml_value(value.tolist())
    raise TypeError(f"{value!r} ({type(value).__name__}) has no TOML form")


def _flatten(table, prefix=""):
    """{"material": {"youngs_modulus": 3e10}} and {"material.youngs_modulus": 3e10} alike -> [(key, value)]."""
    items = []
    for key, value in table.items():
        if not isinstance(key, str):
            raise TypeError(f"case keys are strings, got {key!r}")
        full = f"{prefix}{key}"
        if isinstance(value, dict):
            items += _flatten(value, full + ".")
        else:
            items.append((full, value))
    return items


def to_toml(table):
    """A case dictionary as TOML text: one [section] per dotted prefix, in the order given."""
    sections = {}
    for key, value in _flatten(table):
        if key in _PATH_KEYS and isinstance(value, str) and value:
            value = os.path.abspath(value)
        section, _, name = key.rpartition(".")
        sections.setdefault(section, []).append(f"{name} = {toml_value(value)}")
    lines = []
    for section, entries in sections.items():
        if section:
            lines.append(f"[{section}]")
        lines += entries
        lines.append("")
    return "\n".join(lines)


class Case:
    """A case: `Case.load(path)` for a TOML file, `Case(dict)` for a dictionary.

    Every key is typed, range-checked and located as `aedem run` does: a bad
    key raises aedem.CaseError whose message names the file (or "<dict>"),
    line, column and key.
    """

    def __init__(self, table=None, *, _core_case=None):
        if _core_case is not None:
            self._case = _core_case
        else:
            self._case = _core._Case.parse(to_toml(table or {}), "<dict>")

    @classmethod
    def load(cls, path):
        return cls(_core_case=_core._Case.load(os.fspath(path)))

    def set(self, key, value):
        """Overrides one key, as `--set key=value` does (checked now; returns the case)."""
        self._case.set(key, toml_value(value))
        return self

    def validate(self):
        """Builds the scene and returns what it derives, {name: Derived(value, unit)}
        (particle_count, bond_count, dt, dt_critical, dt_limit, ...). Raises
        CaseError, as `aedem validate` fails, when dt is above the stable limit."""
        derived = dict(self._case.validate())
        error = derived.pop("dt_error")
        if error:
            raise _core.CaseError(error)
        return {name: Derived(*value) for name, value in derived.items()}

    @property
    def name(self):
        return self._case.name

    @property
    def path(self):
        """The case file, or "<dict>"."""
        return self._case.path

    @property
    def overrides(self):
        """The keys set, as the command line's `--set` arguments."""
        return list(self._case.overrides)

    @property
    def resolved_toml(self):
        """Every key with its final value (defaults filled in), as TOML."""
        return self._case.resolved_toml

    def __repr__(self):
        sets = f", {len(self.overrides)} keys set" if self.overrides else ""
        return f"aedem.Case({self.path!r}{sets})"

