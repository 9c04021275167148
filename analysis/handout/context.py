"""What a handout is built from: one condition's analysis, and the parts computed on demand.

:class:`HandoutContext` holds the aircraft, the condition and its linear analysis, and
computes, the first time a section asks, the parts that cost seconds: the nonlinear
amplitude study (:attr:`HandoutContext.validity`), the closed loops
(:attr:`HandoutContext.closed_loops`) and the flying-qualities rating
(:attr:`HandoutContext.flying_qualities`). A part that cannot be had for a condition (no
dimensionless derivatives for the nonlinear model, no longitudinal data at M0.8) is an
:class:`Unavailable` with the reason, which the section shows as a visible note; it is
never replaced by something else.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from smallpert.analysis.errors import SmallpertError
from smallpert.analysis.linear.condition import ConditionAnalysis, analyze_condition

__all__ = ["CLOSED_LOOPS", "VALIDITY_TOLERANCE", "ClosedLoops", "HandoutContext",
           "Unavailable", "ValidityStudy", "validated_ranges"]

#: The loops of the handout's Figures 2–4: the architecture flown in practice (pitch
#: attitude with autothrottle, roll attitude with a washed-out yaw damper, heading).
CLOSED_LOOPS = ("pitch_hold", "speed_hold", "roll_hold", "heading_hold")
#: The linear model's peak error (fraction of the peak response) up to which an amplitude
#: counts as checked: the shading of Figure 1 starts where a response leaves that range.
VALIDITY_TOLERANCE = 0.05
# What a part of the pipeline may raise for a condition it cannot handle; anything else is
# a bug and propagates.
_EXPECTED = (SmallpertError, ValueError, ArithmeticError, np.linalg.LinAlgError)


#: The keys of a loop's record that the handout's table of loops prints.
LOOP_TABLE_KEYS = ("closed_loop_stable", "gain_margin_db", "phase_margin_deg", "rise_time_s",
                   "settling_time_s", "overshoot_percent", "requirements_met")


@dataclass(frozen=True)
class Unavailable:
    """A part of the handout that this condition cannot have, and why."""

    reason: str


@dataclass(frozen=True)
class ValidityStudy:
    """The nonlinear amplitude study of a condition, its error rows and checked ranges."""

    trim: Any
    study: dict[str, list[Any]]
    rows: list[dict[str, Any]]
    ranges: dict[str, float]


@dataclass(frozen=True)
class ClosedLoops:
    """Designed loops, and the requested loops left out with the reason."""

    loops: list[Any]
    skipped: dict[str, str] = field(default_factory=dict)


def validated_ranges(rows: list[dict[str, Any]],
                     tolerance: float = VALIDITY_TOLERANCE) -> dict[str, float]:
    """Output -> the largest peak response (display units) whose linear error ≤ ``tolerance``.

    An output whose smallest studied amplitude already errs more has range 0.

    Parameters
    ----------
    rows : list of dict
        The rows of :func:`smallpert.analysis.nonlinear.validity.error_table`.
    tolerance : float, default 0.05
        Largest relative error of the linear model accepted.

    Examples
    --------
    >>> rows = [{"peak_response": {"phi": 2.0}, "relative_error": {"phi": 0.01}},
    ...         {"peak_response": {"phi": 40.0}, "relative_error": {"phi": 0.07}}]
    >>> validated_ranges(rows)
    {'phi': 2.0}
    """
    ranges: dict[str, float] = {}
    for row in rows:
        for name, error in row["relative_error"].items():
            peak = row["peak_response"][name] if error <= tolerance else 0.0
            ranges[name] = max(ranges.get(name, 0.0), peak)
    return ranges


@dataclass
class HandoutContext:
    """The inputs of every section builder of a handout.

    Examples
    --------
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> a = load_aircraft("f104a")
    >>> context = HandoutContext.for_condition(a, a.condition("M0.8"))
    >>> isinstance(context.validity, Unavailable), sorted(context.analysis.families)
    (True, ['lateral'])
    """

    aircraft: Any
    condition: Any
    analysis: ConditionAnalysis
    date: str | None = None
    #: The MIL-F-8785C context asked for (``aircraft_class``, ``category``, ``phase``);
    #: what is not given comes from the aircraft file.
    rating_context: dict[str, str | None] = field(default_factory=dict)
    #: Where the figures are kept by the inputs' hash
    #: (:class:`~smallpert.analysis.documents.figure_cache.FigureCache`); None: drawn now.
    figure_cache: Any = None

    @classmethod
    def for_condition(cls, aircraft: Any, condition: Any, date: str | None = None,
                      rating_context: dict[str, str | None] | None = None) -> HandoutContext:
        """Analyse ``condition`` and return the context of its handout."""
        return cls(aircraft, condition, analyze_condition(condition), date,
                   dict(rating_context or {}))

    def dated(self, date: str | None) -> HandoutContext:
        """The same context with another date; the parts already computed are kept.

        Parameters
        ----------
        date : str or None
            ``YYYY-MM-DD`` shown on the documents (None: no date).

        Examples
        --------
        >>> from smallpert.analysis.aircraft import load_aircraft
        >>> a = load_aircraft("f104a")
        >>> HandoutContext.for_condition(a, a.condition("M1.1")).dated("2026-03-02").date
        '2026-03-02'
        """
        other = HandoutContext(self.aircraft, self.condition, self.analysis, date,
                               self.rating_context, self.figure_cache)
        for name in ("validity", "closed_loops", "flying_qualities"):
            if name in self.__dict__:
                other.__dict__[name] = self.__dict__[name]
        return other

    def cache_inputs(self) -> tuple[Any, ...]:
        """What the handout's figures and cached facts are drawn from, for their key.

        The condition itself, not only its linear analysis: the nonlinear study reads the
        dimensionless derivatives and the geometry, which the linear models do not show.
        The date is not among them (no figure shows it).
        """
        return ("smallpert handout", self.condition, self.analysis, self.rating_context)

    def drawn(self, name: str, draw: Callable[[], Any],
              prepare: Callable[[], object] | None = None) -> Any:
        """The figure ``draw()`` returns, or its stand-in from :attr:`figure_cache`.

        Parameters
        ----------
        name : str
            The figure's file stem (unique in the handout).
        draw : callable
            Draws the matplotlib figure.
        prepare : callable, optional
            Computes what ``draw`` needs of this context (a cached property), here, before
            the figure goes to a child process (:meth:`FigureCache.figure`).
        """
        if self.figure_cache is None:
            return draw()
        return self.figure_cache.figure(name, draw, prepare)

    def validity_facts(self) -> dict[str, Any] | Unavailable:
        """``{"ranges": ..., "rows": ...}`` of :attr:`validity`, from the cache when there.

        What the handout prints of the amplitude study: with a :attr:`figure_cache`, kept
        there with the figures drawn from it, so that a handout found in the cache does
        not run the study again.
        """
        def compute() -> dict[str, Any]:
            validity = self.validity
            if isinstance(validity, Unavailable):
                return {"unavailable": validity.reason}
            return {"ranges": validity.ranges, "rows": validity.rows}

        facts = compute() if self.figure_cache is None else self.figure_cache.facts(
            "validity", compute)
        return Unavailable(facts["unavailable"]) if "unavailable" in facts else facts

    def loop_facts(self) -> dict[str, Any] | Unavailable:
        """``{"loops": [(name, record), ...], "skipped": ...}`` of :attr:`closed_loops`.

        The loops' names and the JSON records of
        :func:`~smallpert.analysis.closed_loop.evaluation.loop_record` (the keys the
        handout's table prints), from the cache when there, as :meth:`validity_facts`.
        """
        def compute() -> dict[str, Any]:
            from smallpert.analysis.closed_loop.evaluation import loop_record

            loops = self.closed_loops
            if isinstance(loops, Unavailable):
                return {"unavailable": loops.reason}
            records = [(loop.name, {key: loop_record(loop)[key] for key in LOOP_TABLE_KEYS})
                       for loop in loops.loops]
            return {"loops": records, "skipped": loops.skipped}

        facts = compute() if self.figure_cache is None else self.figure_cache.facts(
            "closed_loops", compute)
        return Unavailable(facts["unavailable"]) if "unavailable" in facts else facts

    @cached_property
    def flying_qualities(self) -> Any:
        """The condition's MIL-F-8785C rating (a ConditionRating), or why there is none
        (no class or category in the file or the request)."""
        from smallpert.analysis.flying_qualities.condition import rating_or_reason

        rating, reason = rating_or_reason(self.condition, **self.rating_context)
        return rating if rating is not None else Unavailable(f"not rated: {reason}")

    @cached_property
    def validity(self) -> ValidityStudy | Unavailable:
        """The nonlinear-against-linear amplitude study, or why it cannot be made."""
        from smallpert.analysis.nonlinear.trim import trim_condition
        from smallpert.analysis.nonlinear.validity import amplitude_study, error_table

        try:
            trim = trim_condition(self.condition)
            study = amplitude_study(trim)
        except _EXPECTED as error:
            return Unavailable(f"the nonlinear model cannot be trimmed for this condition: "
                               f"{error}")
        rows = error_table(study)
        return ValidityStudy(trim, study, rows, validated_ranges(rows))

    @cached_property
    def closed_loops(self) -> ClosedLoops | Unavailable:
        """The :data:`CLOSED_LOOPS` designed on this condition's plants, or why not."""
        from smallpert.analysis.closed_loop.evaluation import design_loops, loop_family, loop_inputs
        from smallpert.analysis.closed_loop.system import from_linear_model
        from smallpert.analysis.linear.statespace import lateral_model, longitudinal_model

        families = self.analysis.families
        models = {}
        if "longitudinal" in families:
            models["longitudinal"] = from_linear_model(longitudinal_model(self.condition))
        if "lateral" in families:
            models["lateral"] = from_linear_model(lateral_model(self.condition, extended=True))
        wanted, skipped = [], {}
        for name in CLOSED_LOOPS:
            family = loop_family(name)
            if family not in models:
                skipped[name] = f"no {family} data for this condition"
                continue
            missing = [u for u in loop_inputs(name) if u in families[family].missing_inputs]
            if missing:
                skipped[name] = (f"it drives {', '.join(missing)}, which this condition "
                                 f"does not give ({families[family].missing_inputs[missing[0]]})")
                continue
            wanted.append(name)
        if not wanted:
            return Unavailable("neither family has data for a loop: "
                               + "; ".join(f"{k}: {v}" for k, v in skipped.items()))
        with warnings.catch_warnings():
            # overflow in the matrix exponential of candidate gains the design rejects:
            # not about a result (the plants are NamedSystems: python-control, whose import
            # alone is a second, is not loaded)
            warnings.simplefilter("ignore", RuntimeWarning)
            try:
                loops = design_loops(models, wanted)
            except _EXPECTED:
                # One loop failed: design each alone, so that the others are still shown.
                loops = []
                for name in wanted:
                    try:
                        loops += design_loops(models, [name])
                    except _EXPECTED as error:
                        skipped[name] = f"could not be designed: {error}"
        finite = []
        for loop in loops:
            if loop.closed is None:
                skipped[loop.name] = f"could not be designed: {loop.design_error}"
                continue
            matrices = (loop.closed.A, loop.closed.B, loop.closed.C, loop.closed.D)
            if all(np.isfinite(m).all() for m in matrices):
                finite.append(loop)
            else:
                skipped[loop.name] = "the design gave a closed loop that is not finite"
        loops = finite
        if not loops:
            return Unavailable("no loop could be designed: " + "; ".join(
                f"{k}: {v}" for k, v in skipped.items()))
        return ClosedLoops(loops, skipped)
