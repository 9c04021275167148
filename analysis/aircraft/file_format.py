"""Reading and validating aircraft TOML files (the format of docs/aircraft-format.md).

:func:`read_aircraft_file` turns a file into plain validated data in internal units (ft,
slug, s, lbf, rad) or raises :class:`smallpert.analysis.errors.SmallpertError` with one line that
names
the file, the condition, the key and what was expected. Physics (conversions, priming) is
left to :mod:`smallpert.analysis.aircraft`.

Examples
--------
>>> import tempfile, pathlib
>>> path = pathlib.Path(tempfile.mkdtemp()) / "a.toml"
>>> _ = path.write_text('name = "A"\\n[geometry]\\nS = -1\\nb = 1\\ncbar = 1\\n')
>>> read_aircraft_file(path, "a.toml")  # doctest: +NORMALIZE_WHITESPACE
Traceback (most recent call last):
...
smallpert.analysis.errors.SmallpertError: a.toml: key 'geometry.S': expected a positive value ...
got -1.0
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from smallpert.analysis.aircraft.mode_names import MODE_NAMES
from smallpert.analysis.aircraft.units import ANGLE_UNITS, SYSTEMS, UnitSystem, plain_number
from smallpert.analysis.errors import SmallpertError, printable
from smallpert.generated import metadata

__all__ = ["TRUST_MARKS", "UDOT_FROM_WDOT", "UDOT_RULES", "AircraftRecord", "ConditionRecord",
           "GivenStateSpace", "PublishedValue", "read_aircraft_file", "removed_with",
           "udot_rule_derives"]

#: Far larger than any aircraft file (the built-in ones are about 10 kB).
MAX_FILE_BYTES = 4_000_000
TOP_KEYS = ("name", "source", "description", "units", "angles", "class", "geometry",
            "conditions")
CONDITION_TABLES = ("dimensional", "dimensionless", "provenance", "published", "state_space")
STATE_SPACE_KEYS = ("states", "inputs", "M", "A", "B")
#: How a condition's body-axis u̇ derivatives are made when its dimensional table does not
#: give them: from the α̇ derivatives (X_u̇ = −tan α0·X_ẇ, likewise Z, M; the default), only
#: the moment's (M_u̇ = −tan α0·M_ẇ, X_u̇ = Z_u̇ = 0: NASA CR-2144's practice for the 747) or 0.
UDOT_RULES = ("from_alphadot", "moment_only", "zero")
#: The u̇ derivative of each force and the ẇ derivative it is derived from.
UDOT_FROM_WDOT: dict[str, str] = {
    name: next(other for other, q in metadata.DIMENSIONAL.items()
               if q.force == quantity.force and q.variable == "wdot")
    for name, quantity in metadata.DIMENSIONAL.items() if quantity.variable == "udot"}
CONDITION_KEYS = ("description", "inertia_axes", "udot_derivatives", "category", "phase",
                  *metadata.CONDITION, *CONDITION_TABLES)
_PUBLISHED_RANGE = metadata.Quantity("value", "1", "", "", "", "published", minimum=-1e8,
                                     maximum=1e8)
PUBLISHED_KEYS = ("mode", "quantity", "value", "trust", "source", "note")
#: The trust marks a published value carries, and what each means (docs/aircraft-format.md;
#: shown as the legend of every comparison).
TRUST_MARKS: dict[str, str] = {
    "A": "two independent sources agree, or the value rebuilds exactly from the others",
    "B": "one careful transcription, consistent when recomputed",
    "C": "one source and not consistent when recomputed: shown, never relied on",
}
POSITIVE = ("density", "mach", "airspeed", "weight", "mass", "g", "Ix", "Iy", "Iz")
DIMENSIONAL_FLAGS = ("lateral_primed", "mass_normalised")
DIMENSIONAL_KEYS = (*metadata.DIMENSIONAL, *DIMENSIONAL_FLAGS)
# The mass or inertia a force's or moment's derivatives are divided by (CR-2144's form).
_DIVISOR_UNIT = {"X": "slug", "Y": "slug", "Z": "slug", "L": "slug*ft**2",
                 "M": "slug*ft**2", "N": "slug*ft**2"}
DIMENSIONLESS_KEYS = tuple(metadata.DIMENSIONLESS)
#: The lists of values the table-wide ``dimensional`` and ``dimensionless`` notes describe.
PROVENANCE_KEYS = ("dimensional_keys", "dimensionless_keys")
_TABLES = {"dimensional": metadata.DIMENSIONAL, "dimensionless": metadata.DIMENSIONLESS}
#: Keys of each (table, set): an aircraft file gives a set once it gives any of these.
GROUP_NAMES: dict[tuple[str, str], tuple[str, ...]] = {
    (kind, group): tuple(name for name, q in table.items() if q.group == group)
    for kind, table in _TABLES.items() for group in ("longitudinal", "lateral")
}
#: Entries a set must give once any entry of its group is present; the others default to
#: 0, as CR-2144 leaves e.g. Zq, Zwdot, CLq, CLadot blank.
REQUIRED: dict[tuple[str, str], tuple[str, ...]] = {
    **{("dimensional", g): names for g, names in metadata.REQUIRED_DERIVATIVES.items()},
    **{("dimensionless", g): names for g, names in metadata.REQUIRED_COEFFICIENTS.items()},
}


@dataclass(frozen=True)
class PublishedValue:
    """A value a source publishes for a condition (CR-2144's roots, CAP, n/α), with its trust.

    ``quantity`` is a key of ``smallpert.generated.metadata.PUBLISHED`` (internal units); ``mode``
    the
    name of the mode it belongs to ("" for a condition's figure such as n/α).
    """

    mode: str
    quantity: str
    value: float
    trust: str
    source: str
    note: str = ""


@dataclass(frozen=True)
class GivenStateSpace:
    """M·ẋ = A·x + B·u given directly in a file, in internal units and documented order.

    ``states`` and ``inputs`` are the generated model's (u, w, q, θ; δe, δT or β, p, r, φ;
    δa, δr); an input the file does not give has a zero column in B.
    """

    M: tuple[tuple[float, ...], ...]
    A: tuple[tuple[float, ...], ...]
    B: tuple[tuple[float, ...], ...]
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    given_inputs: tuple[str, ...]


@dataclass
class ConditionRecord:
    """One validated flight condition: scalars in internal units and its derivative sets."""

    name: str
    where: str
    description: str = ""
    inertia_axes: str = "body"
    values: dict[str, float] = field(default_factory=dict)
    dimensional: dict[str, float] = field(default_factory=dict)
    lateral_primed: bool = True
    mass_normalised: bool = True
    dimensionless: dict[str, float] = field(default_factory=dict)
    provenance: dict[str, str] = field(default_factory=dict)
    provenance_keys: dict[str, tuple[str, ...]] = field(default_factory=dict)
    groups: set[tuple[str, str]] = field(default_factory=set)
    supplements: set[str] = field(default_factory=set)
    notes: list[str] = field(default_factory=list)
    udot_derivatives: str = "from_alphadot"
    category: str = ""
    phase: str = ""
    published: list[PublishedValue] = field(default_factory=list)
    state_space: dict[str, GivenStateSpace] = field(default_factory=dict)


@dataclass
class AircraftRecord:
    """A validated aircraft file."""

    label: str
    name: str
    source: str
    description: str
    geometry: dict[str, float]
    conditions: list[ConditionRecord]
    aircraft_class: str = ""


def _check_keys(table: dict[str, Any], allowed: tuple[str, ...], where: str) -> None:
    """Reject unknown keys, suggesting the closest allowed one (difflib)."""
    for key in table:
        if key in allowed:
            continue
        folded = {name.lower(): name for name in allowed}
        import difflib  # only for a mistake: not on the path of every run

        guess = [folded[key.lower()]] if key.lower() in folded else difflib.get_close_matches(
            key, allowed, n=1, cutoff=0.6)
        hint = (f"; did you mean '{guess[0]}'?" if guess
                else f"; expected one of {', '.join(allowed)}")
        raise SmallpertError(f"{where}: unknown key {key!r}{hint}"[:400])


def _table(parent: dict[str, Any], key: str, where: str, *, required: bool) -> dict[str, Any]:
    value = parent.get(key)
    if value is None:
        if required:
            raise SmallpertError(f"{where}: missing key '{key}': expected a table [{key}]")
        return {}
    if not isinstance(value, dict):
        raise SmallpertError(f"{where}: key '{key}': expected a table, got {type(value).__name__}")
    return value


def _string(parent: dict[str, Any], key: str, where: str, *, required: bool,
            choices: tuple[str, ...] = ()) -> str | None:
    value = parent.get(key)
    if value is None:
        if required:
            raise SmallpertError(f"{where}: missing key '{key}': expected a string")
        return None
    if not isinstance(value, str):
        raise SmallpertError(f"{where}: key '{key}': expected a string, got "
                             f"{type(value).__name__}")
    if choices and value not in choices:
        raise SmallpertError(f"{where}: key '{key}': expected one of "
                             f"{', '.join(map(repr, choices))}, got {value[:40]!r}")
    # Names and notes end up in terminals, Markdown and HTML: control characters shown.
    return printable(value, limit=2000)


def _decode(path: Path, label: str) -> dict[str, Any]:
    try:
        raw = path.read_bytes()
    except OSError as error:
        raise SmallpertError(f"{label}: cannot read the file ({error.strerror})") from None
    if not raw.strip():
        raise SmallpertError(f"{label}: the file is empty: expected an aircraft TOML file")
    if b"\x00" in raw:
        raise SmallpertError(f"{label}: binary data: expected an aircraft TOML text file")
    if len(raw) > MAX_FILE_BYTES:
        raise SmallpertError(f"{label}: {len(raw):,} bytes: expected an aircraft file of at "
                             f"most {MAX_FILE_BYTES:,} bytes")
    try:
        text = raw.decode("utf-8-sig")  # a byte-order mark, as some editors write, is fine
    except UnicodeDecodeError:
        raise SmallpertError(f"{label}: not UTF-8 text: expected an aircraft TOML file") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise SmallpertError(f"{label}: TOML syntax error: {error}") from None
    except RecursionError:
        raise SmallpertError(f"{label}: TOML nested too deeply: expected tables of keys "
                             "and values, as docs/aircraft-format.md describes") from None


def read_aircraft_file(path: Path, label: str) -> AircraftRecord:
    """Read, validate and convert an aircraft file to internal units.

    Parameters
    ----------
    path : Path
        The TOML file.
    label : str
        How error messages name the file.

    Returns
    -------
    AircraftRecord
        Validated values in ft, slug, s, lbf, rad.

    Examples
    --------
    >>> from smallpert.analysis.aircraft import builtin_path
    >>> record = read_aircraft_file(builtin_path("f104a"), "f104a.toml")
    >>> [c.name for c in record.conditions]
    ['FC1', 'M0.8', 'M1.1']
    """
    document = _decode(path, label)
    _check_keys(document, TOP_KEYS, label)
    name = _string(document, "name", label, required=True)
    system = UnitSystem(
        _string(document, "units", label, required=False, choices=tuple(SYSTEMS)) or "US",
        _string(document, "angles", label, required=False, choices=ANGLE_UNITS) or "rad",
    )
    geometry_table = _table(document, "geometry", label, required=True)
    _check_keys(geometry_table, tuple(metadata.GEOMETRY), f"{label}: table [geometry]")
    geometry = {}
    for key, quantity in metadata.GEOMETRY.items():
        where = f"{label}: key 'geometry.{key}'"
        if key not in geometry_table:
            raise SmallpertError(f"{label}: missing key 'geometry.{key}': expected the "
                                 f"{quantity.description}, a positive value in {quantity.unit}")
        geometry[key] = _in_range(_positive(system.to_internal(
            geometry_table[key], quantity.unit, where), quantity.unit, where), quantity, where)
    conditions_table = _table(document, "conditions", label, required=True)
    if not conditions_table:
        raise SmallpertError(f"{label}: key 'conditions': expected at least one condition "
                             "table [conditions.NAME]")
    conditions = []
    for raw_name, table in conditions_table.items():
        condition_name = printable(raw_name, limit=80)
        where = f"{label}: condition '{condition_name}'"
        if not isinstance(table, dict):
            raise SmallpertError(f"{where}: expected a table [conditions.{condition_name}], got "
                                 f"{type(table).__name__}")
        conditions.append(_read_condition(condition_name, table, where, system))
    return AircraftRecord(label=label, name=name or "",
                          source=_string(document, "source", label, required=False) or "",
                          description=_string(document, "description", label,
                                              required=False) or "",
                          geometry=geometry, conditions=conditions,
                          aircraft_class=_string(document, "class", label,
                                                 required=False) or "")


def _positive(value: float, unit: str, where: str) -> float:
    if value <= 0.0:
        raise SmallpertError(f"{where}: expected a positive value ({unit}), got {value!r}")
    return value


def _in_range(value: float, quantity: Any, where: str) -> float:
    """The value, if in the quantity's range (smallpert.generated.metadata); else one line."""
    low, high = quantity.minimum, quantity.maximum
    if (low is not None and value < low) or (high is not None and value > high):
        unit = "" if quantity.unit == "1" else f" {quantity.unit}"
        raise SmallpertError(f"{where}: expected a value from {low:g} to {high:g}{unit}, "
                             f"got {value:g}")
    return value


def _read_condition(name: str, table: dict[str, Any], where: str,
                    system: UnitSystem) -> ConditionRecord:
    _check_keys(table, CONDITION_KEYS, where)
    record = ConditionRecord(name=name, where=where)
    record.description = _string(table, "description", where, required=False) or ""
    record.inertia_axes = _string(table, "inertia_axes", where, required=False,
                                  choices=("body", "stability")) or "body"
    record.udot_derivatives = _string(table, "udot_derivatives", where, required=False,
                                      choices=UDOT_RULES) or UDOT_RULES[0]
    record.category = _string(table, "category", where, required=False) or ""
    record.phase = _string(table, "phase", where, required=False) or ""
    for key, quantity in metadata.CONDITION.items():
        if key in table:
            key_where = f"{where}: key '{key}'"
            value = system.to_internal(table[key], quantity.unit, key_where,
                                       angle=quantity.angle)
            if key in POSITIVE:
                value = _positive(value, quantity.unit, key_where)
            if not quantity.angle:  # angles: the |value| < 90 deg check below
                value = _in_range(value, quantity, key_where)
            if quantity.angle and abs(value) >= math.pi / 2:
                raise SmallpertError(f"{key_where}: expected an angle with |{key}| < 90 deg, "
                                     f"got {math.degrees(value):.6g} deg")
            record.values[key] = value
    if "altitude" in record.values:
        from smallpert.analysis.aircraft.atmosphere import standard_atmosphere

        try:
            standard_atmosphere(record.values["altitude"])
        except SmallpertError as error:
            raise SmallpertError(f"{where}: key 'altitude': {error}") from None
    _check_mass_properties(record, where)
    dimensional = _table(table, "dimensional", where, required=False)
    _check_keys(dimensional, DIMENSIONAL_KEYS, f"{where}: table 'dimensional'")
    for flag in DIMENSIONAL_FLAGS:
        if flag in dimensional:
            value = dimensional[flag]
            if not isinstance(value, bool):
                raise SmallpertError(f"{where}: key 'dimensional.{flag}': expected true or "
                                     f"false, got {value!r}"[:300])
            setattr(record, flag, value)
    if not record.mass_normalised:
        if dimensional.get("lateral_primed") is True:
            raise SmallpertError(f"{where}: keys 'dimensional.mass_normalised' and "
                                 "'dimensional.lateral_primed': derivatives that are not "
                                 "divided by the inertias are unprimed; expected "
                                 "lateral_primed = false (or leave it out)")
        record.lateral_primed = False
    for key, value in dimensional.items():
        key_where = f"{where}: key 'dimensional.{key}'"
        if key not in DIMENSIONAL_FLAGS:
            quantity = metadata.DIMENSIONAL[key]
            unit = quantity.unit
            if not record.mass_normalised:
                # A force per unit (lbf per ft/s, N·s/m) or a moment per unit.
                force = metadata.DIMENSIONAL[quantity.canonical or key].force
                unit = f"({unit})*{_DIVISOR_UNIT[force]}"
            record.dimensional[key] = system.to_internal(
                value, unit, key_where, angle_exponents=_angle_exponents(quantity))
            if record.mass_normalised:
                _in_range(record.dimensional[key], quantity, key_where)
    for key in dimensional:
        if key not in DIMENSIONAL_FLAGS and not metadata.DIMENSIONAL[key].in_model \
                and record.dimensional[key] != 0.0:
            record.notes.append(f"{where}: key 'dimensional.{key}': {key} = "
                                f"{record.dimensional[key]:g} is not in the derived model "
                                f"(excluded in derivation/model.py): it has no effect"
                                f"{removed_with(key, record)}")
    dimensionless = _table(table, "dimensionless", where, required=False)
    _check_keys(dimensionless, DIMENSIONLESS_KEYS, f"{where}: table 'dimensionless'")
    for key, value in dimensionless.items():
        key_where = f"{where}: key 'dimensionless.{key}'"
        record.dimensionless[key] = _in_range(system.to_internal(
            value, metadata.DIMENSIONLESS[key].unit, key_where), metadata.DIMENSIONLESS[key],
            key_where)
    record.published = _read_published(table.get("published"), where)
    state_space = _table(table, "state_space", where, required=False)
    _check_keys(state_space, ("longitudinal", "lateral"), f"{where}: table 'state_space'")
    for group, given in state_space.items():
        record.state_space[group] = _read_state_space(
            group, given, f"{where}: table 'state_space.{group}'", system)
    provenance = _table(table, "provenance", where, required=False)
    allowed = ("dimensional", "dimensionless", *PROVENANCE_KEYS, *metadata.CONDITION,
               *metadata.DIMENSIONAL, *DIMENSIONLESS_KEYS)
    _check_keys(provenance, allowed, f"{where}: table 'provenance'")
    for key in provenance:
        if key in PROVENANCE_KEYS:
            continue
        record.provenance[key] = _string(provenance, key, f"{where}: table 'provenance'",
                                         required=True) or ""
    _read_provenance_keys(provenance, record, f"{where}: table 'provenance'")
    _check_groups(record, where)
    return record


def udot_rule_derives(rule: str, udot: str) -> bool:
    """Whether the u̇ rule ``rule`` (one of ``UDOT_RULES``) derives ``udot`` from its ẇ partner.

    Parameters
    ----------
    rule : ``"from_alphadot"`` (every u̇ derivative), ``"moment_only"`` (``Mudot`` only) or
        ``"zero"`` (none).
    udot : a u̇ derivative name, a key of ``UDOT_FROM_WDOT`` (``Xudot``, ``Zudot``, ``Mudot``).

    Returns
    -------
    bool
        True when ``udot = -tan(alpha0) * wdot`` under the rule; else it is 0 unless given.

    Examples
    --------
    >>> [udot_rule_derives("moment_only", name) for name in ("Xudot", "Zudot", "Mudot")]
    [False, False, True]
    """
    if rule == "moment_only":
        return metadata.DIMENSIONAL[udot].force == metadata.DIMENSIONAL["Mudot"].force
    return rule == "from_alphadot"


def _read_provenance_keys(provenance: dict[str, Any], record: ConditionRecord,
                          where: str) -> None:
    """``dimensional_keys`` / ``dimensionless_keys``: the values a table-wide note describes.

    Without such a list the ``dimensional`` (``dimensionless``) note describes every value of
    its table; with it, only those listed, so that a value added to a copy of a file later
    is not given the trust of the source it never came from.
    """
    for table, key in zip(("dimensional", "dimensionless"), PROVENANCE_KEYS):
        if key not in provenance:
            continue
        names = provenance[key]
        if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
            raise SmallpertError(f"{where}: key '{key}': expected a list of names")
        if table not in record.provenance:
            raise SmallpertError(f"{where}: key '{key}': expected a '{table}' note for the "
                                 "values it lists")
        known = tuple(metadata.DIMENSIONAL) if table == "dimensional" else DIMENSIONLESS_KEYS
        for name in names:
            if name not in known:
                raise SmallpertError(f"{where}: key '{key}': lists {printable(name, 40)!r}, "
                                     f"which is not a {table} derivative")
        record.provenance_keys[table] = tuple(names)


def removed_with(name: str, record: ConditionRecord) -> str:
    """What an excluded derivative takes with it: the u̇ derivative derived from it.

    Parameters
    ----------
    name : an excluded derivative (``Mwdot``).
    record : the condition as read: its own u̇ values and its ``udot_derivatives`` rule.

    Returns
    -------
    str
        "" when nothing else is derived from ``name`` for this condition (another
        derivative, the file's own u̇ value, or ``udot_derivatives = "zero"``); else the
        clause that a note about the exclusion ends with.

    Examples
    --------
    >>> removed_with("Mwdot", ConditionRecord("FC1", "f.toml"))
    ', nor has Mudot = -tan(alpha0)*Mwdot, derived from it (taken as 0)'
    """
    removed = [udot for udot, wdot in UDOT_FROM_WDOT.items()
               if wdot == name and metadata.DIMENSIONAL[udot].in_model
               and udot not in record.dimensional
               and udot_rule_derives(record.udot_derivatives, udot)]
    return "".join(f", nor has {udot} = -tan(alpha0)*{name}, derived from it (taken as 0)"
                   for udot in removed)


def _matrix(value: Any, rows: int, columns: int, where: str) -> list[list[float]]:
    if not (isinstance(value, list) and len(value) == rows
            and all(isinstance(row, list) and len(row) == columns for row in value)):
        raise SmallpertError(f"{where}: expected a {rows} x {columns} array of arrays of numbers")
    return [[plain_number(entry, f"{where}[{i + 1}][{j + 1}]") for j, entry in enumerate(row)]
            for i, row in enumerate(value)]


def _read_state_space(group: str, table: Any, where: str,
                      system: UnitSystem) -> GivenStateSpace:
    """A family's matrices given directly: checked, converted to internal units, reordered."""
    from smallpert.generated import lateral, longitudinal

    module = longitudinal if group == "longitudinal" else lateral
    if not isinstance(table, dict):
        raise SmallpertError(f"{where}: expected a table with A, B (and M, states, inputs)")
    _check_keys(table, STATE_SPACE_KEYS, where)
    states = table.get("states", list(module.STATES))
    inputs = table.get("inputs", list(module.INPUTS))
    for key, names, documented in (("states", states, module.STATES),
                                   ("inputs", inputs, module.INPUTS)):
        if (not isinstance(names, list) or not all(isinstance(n, str) for n in names)
                or len(set(names)) != len(names) or not set(names) <= set(documented)
                or (key == "states" and set(names) != set(documented))):
            expected = ("the states " if key == "states" else "some of the inputs ")
            raise SmallpertError(f"{where}: key '{key}': expected {expected}"
                                 f"{', '.join(documented)} in any order, got {names!r}"[:300])
    n, k = len(states), len(inputs)
    A = _matrix(table.get("A"), n, n, f"{where}: key 'A'")
    B = _matrix(table.get("B"), n, k, f"{where}: key 'B'") if "B" in table else \
        [[0.0] * k for _ in range(n)]
    M = _matrix(table["M"], n, n, f"{where}: key 'M'") if "M" in table else \
        [[float(i == j) for j in range(n)] for i in range(n)]
    # Plain numbers are in the file's unit system: x_internal = s·x_file per signal.
    scale = {name: system.to_internal(1.0, metadata.SIGNALS[name].unit, where)
             for name in (*states, *inputs)}
    order = [states.index(name) for name in module.STATES]
    columns = {name: inputs.index(name) for name in inputs}

    def state_entry(matrix: list[list[float]], i: int, j: int) -> float:
        row, column = states[i], states[j]
        return matrix[i][j] * scale[row] / scale[column]

    reordered = {
        "M": tuple(tuple(state_entry(M, i, j) for j in order) for i in order),
        "A": tuple(tuple(state_entry(A, i, j) for j in order) for i in order),
        "B": tuple(tuple(B[i][columns[u]] * scale[states[i]] / scale[u] if u in columns
                         else 0.0 for u in module.INPUTS) for i in order),
    }
    return GivenStateSpace(reordered["M"], reordered["A"], reordered["B"],
                           tuple(module.STATES), tuple(module.INPUTS), tuple(inputs))


def _angle_exponents(quantity: Any) -> tuple[int, ...]:
    """Powers of the radian a derivative's unit may be written with.

    The exact one, and the ones with the radian of an angular acceleration (the response
    of a moment: M_δe in "1/s**2/deg" for rad/s² per deg) or of a rate variable (X_q in
    "ft/s" per rad/s) left out, as the format allows.
    """
    exact = _radians(quantity.unit)
    out = {exact}
    force, variable = quantity.force, quantity.variable
    if force and metadata.FORCES[force][1].startswith("rad"):
        out.add(exact - 1)
    if variable and variable in metadata.VARIABLES:
        if metadata.VARIABLES[variable].unit.startswith("rad/"):
            out.add(exact + 1)
    return tuple(sorted(out))


def _radians(unit: str) -> int:
    """The power of the radian in a canonical unit spelling (smallpert.generated.metadata)."""
    numerator, _, denominator = unit.partition("/")
    count = sum(1 for term in numerator.split("*") if term.strip() == "rad")
    return count - sum(1 for term in denominator.strip("()").split("*") if term.strip() == "rad")


def _read_published(entries: Any, where: str) -> list[PublishedValue]:
    """The [[conditions.NAME.published]] entries: mode, quantity, value, trust, source."""
    if entries is None:
        return []
    if not isinstance(entries, list):
        raise SmallpertError(f"{where}: key 'published': expected an array of tables "
                             "[[conditions.NAME.published]]")
    values = []
    for index, entry in enumerate(entries, 1):
        at = f"{where}: published entry {index}"
        if not isinstance(entry, dict):
            raise SmallpertError(f"{at}: expected a table with quantity, value, trust, source")
        _check_keys(entry, PUBLISHED_KEYS, at)
        quantity = _string(entry, "quantity", at, required=True,
                           choices=tuple(metadata.PUBLISHED)) or ""
        mode = _string(entry, "mode", at, required=False, choices=MODE_NAMES) or ""
        unit = metadata.PUBLISHED[quantity].unit
        value = _in_range(UnitSystem().to_internal(entry.get("value"), unit,
                                                   f"{at}: key 'value'"),
                          _PUBLISHED_RANGE, f"{at}: key 'value'")
        values.append(PublishedValue(
            mode=mode, quantity=quantity, value=value,
            trust=_string(entry, "trust", at, required=True, choices=tuple(TRUST_MARKS)) or "",
            source=_string(entry, "source", at, required=True) or "",
            note=_string(entry, "note", at, required=False) or ""))
    return values


def _check_mass_properties(record: ConditionRecord, where: str) -> None:
    values = record.values
    if "weight" in values and "mass" in values:
        raise SmallpertError(f"{where}: keys 'weight' and 'mass': expected one of them, not both")
    if "airspeed" not in values and not ("mach" in values and "altitude" in values):
        raise SmallpertError(f"{where}: missing key 'airspeed': expected a true airspeed "
                             "(or 'mach' together with 'altitude')")
    if "alpha0" not in values:
        raise SmallpertError(f"{where}: missing key 'alpha0': expected the trim angle of attack")
    Ix, Iz, Ixz = (values.get(key) for key in ("Ix", "Iz", "Ixz"))
    if Ix is not None and Iz is not None and Ixz is not None and Ix * Iz <= Ixz ** 2:
        raise SmallpertError(f"{where}: keys 'Ix', 'Iz', 'Ixz': expected Ix·Iz > Ixz² "
                             "(a positive-definite inertia tensor)")
    moments = {key: values[key] for key in ("Ix", "Iy", "Iz") if key in values}
    if len(moments) == 3:
        # Ix + Iy − Iz = 2∫z² dm ≥ 0, and likewise for each axis: the triangle inequality.
        for key, value in moments.items():
            others = sum(v for k, v in moments.items() if k != key)
            if value > others * (1.0 + 1e-9):
                raise SmallpertError(
                    f"{where}: keys 'Ix', 'Iy', 'Iz': expected each moment of inertia at most "
                    f"the sum of the other two (Ix + Iy >= Iz, ...), got {key} = {value:g} "
                    f"slug*ft**2 > {others:g}")


def _supplements(record: ConditionRecord, group: str) -> bool:
    """Whether the dimensional entries of ``group`` only add to the dimensionless set.

    A condition with a dimensionless set may give, in its dimensional table, derivatives
    that the conversion has no formula for (a model change); they are used beside the
    converted ones, and the dimensional set need not be complete.
    """
    from smallpert.analysis.aircraft.conversions import CONVERTED

    names = GROUP_NAMES[("dimensional", group)]
    given = [name for name in names if name in record.dimensional]
    has_dimensionless = any(name in record.dimensionless
                            for name in GROUP_NAMES[("dimensionless", group)])
    return has_dimensionless and all(
        name not in CONVERTED and not metadata.DIMENSIONAL[name].canonical for name in given)


def _check_groups(record: ConditionRecord, where: str) -> None:
    """Each present derivative group complete; the data its conversion needs present."""
    for (kind, group), names in GROUP_NAMES.items():
        given = record.dimensional if kind == "dimensional" else record.dimensionless
        if not any(name in given for name in names):
            continue
        if kind == "dimensional" and _supplements(record, group):
            record.supplements.add(group)
            continue
        record.groups.add((kind, group))
        for name in REQUIRED[(kind, group)]:
            spellings = [name] + [key for key, q in metadata.DIMENSIONAL.items()
                                  if q.canonical == name] if kind == "dimensional" else [name]
            if not any(spelling in given for spelling in spellings):
                alternatives = "".join(f" (or '{kind}.{a}')" for a in spellings[1:])
                raise SmallpertError(f"{where}: missing key '{kind}.{name}'{alternatives}: "
                                     f"expected it with the other {group} {kind} derivatives")
    needs: list[str] = []
    if ("dimensionless", "longitudinal") in record.groups:
        needs += ["mass", "Iy", "density"]
    if ("dimensionless", "lateral") in record.groups:
        needs += ["mass", "Ix", "Iz", "Ixz", "density"]
    if ("dimensional", "lateral") in record.groups and not record.lateral_primed:
        needs += ["Ix", "Iz", "Ixz"]
    if not record.mass_normalised:
        if ("dimensional", "longitudinal") in record.groups:
            needs += ["mass", "Iy"]
        if ("dimensional", "lateral") in record.groups:
            needs += ["mass", "Ix", "Iz", "Ixz"]
    if record.inertia_axes == "stability":
        needs += ["Ix", "Iz", "Ixz"]
    for key in dict.fromkeys(needs):
        present = key in record.values or (key == "mass" and "weight" in record.values) or (
            key == "density" and "altitude" in record.values)
        if not present:
            alternative = {"mass": " (or 'weight')", "density": " (or 'altitude')"}.get(key, "")
            raise SmallpertError(f"{where}: missing key '{key}'{alternative}: expected it to "
                                 "convert this condition's derivatives")
    for group in record.state_space:
        if any(g == group for _, g in record.groups):
            raise SmallpertError(f"{where}: table 'state_space.{group}': the condition gives "
                                 f"its {group} derivatives too: expected one of the two")
        record.groups.add(("state_space", group))
    if not record.groups:
        raise SmallpertError(f"{where}: missing table 'dimensional', 'dimensionless' or "
                             "'state_space': expected derivatives or matrices for at least "
                             "one of the two axes groups")
