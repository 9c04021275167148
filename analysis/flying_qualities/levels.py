"""Rate one flight condition against MIL-F-8785C: a Level per criterion, with its limit.

:func:`rate` judges a :class:`~smallpert.analysis.flying_qualities.metrics.FlyingQualityMetrics` for
an airplane class, a flight-phase category and optionally a flight phase, criterion by
criterion (phugoid, short-period frequency and damping, Dutch roll, roll mode, spiral). Each
:class:`CriterionRating` gives the Level (1, 2, 3 or :data:`WORSE_THAN_LEVEL_3`; ``None``
with a reason when not rated), its limit nearest to failing, the limit of the better Level
that was missed, the paragraph, table or figure and page. What a table shows is the
:attr:`~CriterionRating.deciding` limit, the one that placed the criterion at its Level:
at Level 1 the limit nearest to failing (a margin of zero or more), at Level 2 or 3 the
missed limit of the Level above (a negative margin: why it is not better), worse than
Level 3 the Level 3 limit most violated.

The decision rule, shared with :mod:`.batched` (which must agree with this module exactly):
for Level 1, 2, 3 in turn, if a quantity the Level's limits need is missing the criterion is
not rated; if every limit holds that is the Level; after Level 3 it is worse than Level 3.
The limit values are the data file's, except two notes of Table VI: the ζ_d·ω_nd minimum rises
by k·(ω_nd²|φ/β|_d − 20) when that exceeds 20 (k = 0.014, 0.009, 0.005 for Levels 1–3), and for
Class III ζ_d ≥ 0.7 meets both damping minimums.

Examples
--------
>>> from smallpert.analysis.flying_qualities.metrics import FlyingQualityMetrics
>>> result = rate(FlyingQualityMetrics(roll_time_constant=1.2), "IV", "C")
>>> r = result["roll_mode"]
>>> r.verdict, r.limit.describe(), round(r.limit.margin, 3), r.missed.describe()
('Level 2', 'roll_time_constant ≤ 1.4', 0.2, 'roll_time_constant ≤ 1')
>>> r.deciding_text(), round(r.deciding.margin, 3)
('roll_time_constant ≤ 1 (Level 1)', -0.2)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from smallpert.analysis.beside import digits_beside
from smallpert.analysis.flying_qualities.metrics import QUANTITY_UNITS, FlyingQualityMetrics
from smallpert.analysis.flying_qualities.tables import (
    Criterion,
    Limit,
    Specification,
    load_specification,
)

__all__ = [
    "NOT_RATED",
    "WORSE_THAN_LEVEL_3",
    "CriterionRating",
    "FlyingQualitiesRating",
    "LimitCheck",
    "level_name",
    "rate",
]

#: Level code of a criterion that could not be rated (batched arrays use it too).
NOT_RATED = 0
#: Level code of "worse than Level 3".
WORSE_THAN_LEVEL_3 = 4


def level_name(code: int) -> str:
    """Return "Level 1", "Level 2", "Level 3", "worse than Level 3" or "not rated".

    Parameters
    ----------
    code : int
        1, 2, 3; 4 for worse than Level 3; :data:`NOT_RATED` (0) for not rated.

    Examples
    --------
    >>> level_name(4)
    'worse than Level 3'
    """
    return {NOT_RATED: "not rated", WORSE_THAN_LEVEL_3: "worse than Level 3"}.get(
        code, f"Level {code}")


@dataclass(frozen=True)
class LimitCheck:
    """One limit of one Level applied to the measured value.

    ``value`` is the limit used (after the Table VI increase, if any); ``margin`` is how far
    the measurement is inside it, in the quantity's ``unit`` (negative outside; zero on an
    inclusive limit is inside, on an exclusive one outside); ``relative_margin`` is the margin
    divided by |value| (±inf where the value is 0 and the margin is not: a sign condition
    such as ζ_d > 0 never decides a Level it meets, and decides one it misses).
    """

    level: int
    quantity: str
    bound: str
    value: float
    exclusive: bool
    measured: float
    margin: float
    relative_margin: float
    met: bool
    unit: str
    note: str | None = None

    @property
    def measured_figures(self) -> int:
        """Significant figures to print :attr:`measured` with beside the limit: 4, or more
        where 4 would print it as the limit or past it (:func:`digits_beside`)."""
        return digits_beside(self.measured, self.value, 4)

    def describe(self) -> str:
        """Return e.g. "roll_time_constant ≤ 1.4"."""
        return Limit(self.quantity, self.bound, self.value, self.exclusive).describe()

    def to_json(self) -> dict:
        """Return the record as JSON-ready data (inf margins as None)."""
        return {"level": self.level, "quantity": self.quantity, "bound": self.bound,
                "value": self.value, "exclusive": self.exclusive,
                "measured": _finite(self.measured), "margin": _finite(self.margin),
                "met": self.met, "unit": self.unit, "note": self.note}


@dataclass(frozen=True)
class CriterionRating:
    """The Level of one criterion, the limit that decided it and where it comes from.

    Attributes
    ----------
    key, title : str
        Criterion key of the data file ("dutch_roll") and its title.
    level : int or None
        1, 2, 3 or :data:`WORSE_THAN_LEVEL_3`; None when not rated.
    citation : str
        Specification, paragraph, table or figure and page of the rows used.
    limit : LimitCheck or None
        For a Level: its limit with the smallest relative margin (the nearest to failing);
        worse than Level 3: the Level 3 limit most violated.
    missed : LimitCheck or None
        For Level 2, 3 or worse: the limit of the next better Level most violated.
    checks : tuple of LimitCheck
        Every limit evaluated, Level by Level.
    reason : str or None
        Why the criterion is not rated.
    notes : tuple of str
        Notes of the specification applied or not applied (Table VI increase, ceiling).
    paragraph : str
        The paragraph of MIL-F-8785C ("3.3.1.1").
    """

    key: str
    title: str
    level: int | None
    citation: str
    limit: LimitCheck | None
    missed: LimitCheck | None
    checks: tuple[LimitCheck, ...]
    reason: str | None = None
    notes: tuple[str, ...] = ()
    paragraph: str = ""

    @property
    def code(self) -> int:
        """Level code: :data:`NOT_RATED` when not rated, else the level."""
        return NOT_RATED if self.level is None else self.level

    @property
    def deciding(self) -> LimitCheck | None:
        """The limit that placed the criterion at its Level: the one a table shows.

        Level 1: its limit nearest to failing (every limit of Level 1 holds). Level 2 or 3:
        the limit of the Level above most violated (why the criterion is not better; the
        Level's own limits all hold). Worse than Level 3: the Level 3 limit most violated.
        None when not rated. Below Level 1 it is a limit missed: its margin is negative, or
        zero on a strict bound (ζ_d > 0 at ζ_d = 0).
        """
        return self.missed if self.level in (2, 3) else self.limit

    def deciding_text(self) -> str:
        """The deciding limit as text, its Level named when it is not the verdict's own
        (``"roll_time_constant ≤ 1 (Level 1)"`` for a Level 2 roll mode); "" if not rated."""
        c = self.deciding
        if c is None:
            return ""
        return c.describe() + ("" if c.level == self.level else f" (Level {c.level})")

    @property
    def verdict(self) -> str:
        """Return "Level 2", "worse than Level 3" or "not rated: <reason>"."""
        return f"not rated: {self.reason}" if self.level is None else level_name(self.level)

    def to_json(self) -> dict:
        """Return the record as JSON-ready data."""
        return {"criterion": self.key, "title": self.title, "level": self.level,
                "verdict": self.verdict, "paragraph": self.paragraph,
                "citation": self.citation,
                "limit": None if self.limit is None else self.limit.to_json(),
                "missed": None if self.missed is None else self.missed.to_json(),
                "deciding": None if self.deciding is None else self.deciding.to_json(),
                "reason": self.reason, "notes": list(self.notes)}


@dataclass(frozen=True)
class FlyingQualitiesRating:
    """All criteria of one flight condition for one class, category and flight phase."""

    aircraft_class: str
    category: str
    phase: str | None
    ratings: tuple[CriterionRating, ...]

    def __getitem__(self, key: str) -> CriterionRating:
        for rating in self.ratings:
            if rating.key == key:
                return rating
        raise KeyError(f"no criterion {key!r}; criteria: "
                       f"{', '.join(r.key for r in self.ratings)}")

    @property
    def level(self) -> int | None:
        """The worst Level over the rated criteria (None when nothing was rated)."""
        rated = [r.level for r in self.ratings if r.level is not None]
        return max(rated) if rated else None

    def to_json(self) -> dict:
        """Return the record as JSON-ready data."""
        return {"specification": "MIL-F-8785C", "class": self.aircraft_class,
                "category": self.category, "phase": self.phase, "level": self.level,
                "criteria": [r.to_json() for r in self.ratings]}

    #: Headings of :meth:`table_rows`.
    TABLE_HEADER = ("criterion", "verdict", "deciding limit", "measured", "margin", "source")

    def table_rows(self) -> list[tuple[str, ...]]:
        """Return one row of text per criterion (columns of :attr:`TABLE_HEADER`), with its
        :attr:`~CriterionRating.deciding` limit: a negative margin below Level 1."""
        rows: list[tuple[str, ...]] = []
        for r in self.ratings:
            c = r.deciding
            unit = "" if c is None or c.unit == "1" else f" {c.unit}"
            measured = "" if c is None else _shown(c.measured, f".{c.measured_figures}g")
            cells = ("", "", "") if c is None else (r.deciding_text(), measured,
                                                    _shown(c.margin, "+.3g", unit, ""))
            rows.append((r.title, r.verdict, *cells, r.citation))
        return rows

    def to_markdown(self) -> str:
        """Return a table: criterion, verdict, deciding limit, measured, margin, source."""
        lines = ["| " + " | ".join(self.TABLE_HEADER) + " |",
                 "|" + "---|" * len(self.TABLE_HEADER)]
        lines += ["| " + " | ".join(row) + " |" for row in self.table_rows()]
        return "\n".join(lines) + "\n"


def rate(
    metrics: FlyingQualityMetrics,
    aircraft_class: str,
    category: str,
    phase: str | None = None,
    specification: Specification | None = None,
) -> FlyingQualitiesRating:
    """Rate one flight condition against every criterion of the limit tables.

    Parameters
    ----------
    metrics : FlyingQualityMetrics
        The condition's modal figures (missing ones give "not rated" with a reason).
    aircraft_class : str
        "I", "II-C", "II-L", "III" or "IV" (MIL-F-8785C 1.3; "II" where no table splits it).
    category : str
        Flight-phase category "A", "B" or "C" (1.4).
    phase : str, optional
        Flight phase of 1.4 ("CO", "PA", ...); only Table VI's CO/GA row depends on it.
    specification : Specification, optional
        Limit tables; the built-in ``mil_f_8785c.toml`` by default.

    Examples
    --------
    >>> from smallpert.analysis.flying_qualities.metrics import FlyingQualityMetrics
    >>> m = FlyingQualityMetrics(dutch_roll_damping=-0.0344, dutch_roll_frequency=2.096)
    >>> rate(m, "IV", "C")["dutch_roll"].verdict
    'worse than Level 3'
    """
    spec = specification or load_specification()
    cls, category, phase = spec.check_context(aircraft_class, category, phase)
    values, reasons = metrics.quantities()
    ratings = tuple(_rate_criterion(criterion, values, reasons, cls, category, phase)
                    for criterion in spec.criteria.values())
    return FlyingQualitiesRating(cls, category, phase, ratings)


def _rate_criterion(criterion: Criterion, values: dict[str, float | None],
                    reasons: dict[str, str], cls: str, category: str,
                    phase: str | None) -> CriterionRating:
    rows = criterion.select(cls, category, phase)
    references = dict.fromkeys(f"{row.reference} (p. {row.page})" for row in rows)
    citation = f"MIL-F-8785C {criterion.paragraph}, {', '.join(references)}"
    notes = _notes(criterion, values, cls)
    checks: list[LimitCheck] = []
    by_level: dict[int, list[LimitCheck]] = {}
    for row in rows:
        absent = [limit.quantity for limit in row.limits if values[limit.quantity] is None]
        if absent:
            return CriterionRating(criterion.key, criterion.title, None, citation, None, None,
                                   tuple(checks), reasons[absent[0]], notes,
                                   criterion.paragraph)
        level_checks = [_check(criterion, row.level, limit, values, cls) for limit in row.limits]
        checks.extend(level_checks)
        by_level[row.level] = level_checks
        if all(c.met for c in level_checks):
            missed = _most_violated(by_level.get(row.level - 1, []))
            deciding = min(level_checks, key=lambda c: c.relative_margin)
            return CriterionRating(criterion.key, criterion.title, row.level, citation,
                                   deciding, missed, tuple(checks), None, notes,
                                   criterion.paragraph)
    worst = _most_violated(by_level[3])
    return CriterionRating(criterion.key, criterion.title, WORSE_THAN_LEVEL_3, citation,
                           worst, worst, tuple(checks), None, notes, criterion.paragraph)


def _check(criterion: Criterion, level: int, limit: Limit, values: dict[str, float | None],
           cls: str) -> LimitCheck:
    measured = values[limit.quantity]
    assert measured is not None
    value = _limit_value(criterion, level, limit, values)
    met = limit.holds(measured, value)
    note = limit.note
    ceiling = criterion.ceiling
    if (not met and ceiling is not None and cls in ceiling.classes
            and limit.quantity in ceiling.replaces):
        level_ok = values[ceiling.quantity]
        if level_ok is not None and level_ok >= ceiling.value:
            met = True
            note = (f"met through {ceiling.reference}: {ceiling.quantity} ≥ {ceiling.value:g} "
                    f"is the most required of Class {cls}")
    margin = limit.margin(measured, value)
    relative = (margin / abs(value) if value != 0
                else math.copysign(math.inf, margin) if margin != 0 else 0.0)
    return LimitCheck(level, limit.quantity, limit.bound, value, limit.exclusive, measured,
                      margin, relative, met, QUANTITY_UNITS[limit.quantity], note)


def _limit_value(criterion: Criterion, level: int, limit: Limit,
                 values: dict[str, float | None]) -> float:
    """The tabulated value, raised by the Table VI note when ω_nd²|φ/β|_d exceeds 20."""
    increase = criterion.increase
    if increase is None or limit.quantity != increase.quantity:
        return limit.value
    omega, phi_beta = values["dutch_roll_frequency"], values["dutch_roll_phi_beta"]
    if omega is None or phi_beta is None:
        return limit.value
    x = omega * omega * phi_beta
    if x > increase.threshold:
        return limit.value + increase.coefficients[level - 1] * (x - increase.threshold)
    return limit.value


def _notes(criterion: Criterion, values: dict[str, float | None], cls: str) -> tuple[str, ...]:
    notes = []
    if criterion.increase is not None:
        inc = criterion.increase
        omega, phi_beta = values["dutch_roll_frequency"], values["dutch_roll_phi_beta"]
        if phi_beta is None:
            notes.append(f"{inc.reference} not applied: |φ/β|_d not given (the minimum "
                         f"ζ_d·ω_nd rises when ω_nd²|φ/β|_d > {inc.threshold:g})")
        elif omega is not None:
            x = omega * omega * phi_beta
            applied = "applied" if x > inc.threshold else "not needed"
            notes.append(f"{inc.reference} {applied}: ω_nd²|φ/β|_d = {x:.4g} (rad/s)²")
    if criterion.ceiling is not None and cls in criterion.ceiling.classes:
        c = criterion.ceiling
        notes.append(f"{c.reference}: {c.quantity} ≥ {c.value:g} meets the damping minimums")
    return tuple(notes)


def _shown(x: float, spec: str = ".4g", unit: str = "", why: str = " (no divergence)") -> str:
    """A table cell: the number, or what an infinite one means (no time to double)."""
    if math.isinf(x):
        return ("infinite" if x > 0 else "-infinite") + why
    return f"{x:{spec}}{unit}"


def _finite(x: float) -> float | None:
    return x if math.isfinite(x) else None


def _most_violated(checks: list[LimitCheck]) -> LimitCheck | None:
    failed = [c for c in checks if not c.met]
    return min(failed, key=lambda c: c.relative_margin) if failed else None
