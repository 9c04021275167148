"""The MIL-F-8785C rating of a condition as document blocks, for the report and the handout.

``smallpert analyze``'s report (:mod:`smallpert.analysis.reports.linear_document`) and the
teaching handout (:mod:`smallpert.analysis.handout.content`) show the same rating from here:
the context (class, category, phase), n/α and the two CAPs, and one row per criterion with
its Level and the limit that decided it (its
:attr:`~smallpert.analysis.flying_qualities.levels.CriterionRating.deciding` limit: below
Level 1, the missed limit of the Level above), written as math (ζ_d > 0). The rating itself is
:func:`smallpert.analysis.flying_qualities.condition.rate_condition`.
"""

from __future__ import annotations

from typing import Any

from smallpert.analysis.documents import ItemList, Math, Note, Paragraph, Table, Text
from smallpert.analysis.documents.model import Block, Inline
from smallpert.analysis.flying_qualities.condition import CRITERION_MODES
from smallpert.analysis.reports.numbers import format_number, latex_number

__all__ = ["CRITERION_LABELS", "LIMIT_SYMBOLS", "figure_items", "limit_math", "rating_blocks",
           "rating_table"]

#: Short labels of the criteria for the handout's table (the titles are in its sources).
CRITERION_LABELS = {"phugoid": "phugoid", "short_period_frequency": "short-period frequency",
                    "short_period_damping": "short-period damping", "dutch_roll": "Dutch roll",
                    "roll_mode": "roll mode", "spiral": "spiral"}
#: The quantities of MIL-F-8785C's limits as symbols.
LIMIT_SYMBOLS = {
    "phugoid_damping": r"\zeta_p", "phugoid_time_to_double": r"T_{2,p}",
    "short_period_damping": r"\zeta_{sp}", "short_period_frequency": r"\omega_{n,sp}",
    "load_factor_per_alpha": r"n/\alpha", "control_anticipation_parameter": r"\mathrm{CAP}",
    "dutch_roll_damping": r"\zeta_d", "dutch_roll_frequency": r"\omega_{n,d}",
    "dutch_roll_zeta_omega": r"\zeta_d\omega_{n,d}", "roll_time_constant": r"T_R",
    "spiral_time_to_double": r"T_{2,s}"}


def limit_math(check: Any, *, name_level: bool = False) -> Inline:
    """Return a limit as math, e.g. ζ_d > 0, with its unit; the name where no symbol is known.

    Parameters
    ----------
    check : LimitCheck
        The deciding limit of a criterion's rating.
    name_level : bool
        Follow it with its Level, "(Level 1)": for a limit of another Level than the
        verdict's (the missed limit that keeps a criterion at Level 2 or 3).
    """
    tag = f" (Level {check.level})" if name_level else ""
    name = LIMIT_SYMBOLS.get(check.quantity)
    if name is None:
        return Text(check.describe() + tag)
    relation = {("min", False): r"\ge", ("min", True): ">", ("max", False): r"\le",
                ("max", True): "<"}[(check.bound, check.exclusive)]
    unit = "" if check.unit == "1" else f" {check.unit}"
    return [Math(f"{name} {relation} {latex_number(check.value)}"), Text(unit + tag)]


def figure_items(rating: Any) -> ItemList:
    """Return n/α, the CAP MIL-F-8785C rates and CR-2144's CAP, each with its unit.

    Parameters
    ----------
    rating : ConditionRating
        :func:`smallpert.analysis.flying_qualities.condition.rate_condition`'s result.
    """
    figures: list[tuple[str, float | None, str]] = [
        (r"$n/\alpha$", rating.load_factor_per_alpha, "g/rad"),
        (r"CAP $= \omega_{n,sp}^2/(n/\alpha)$", rating.control_anticipation_parameter,
         "(rad/s)²/(g/rad)"),
        (r"CR-2144's CAP $\ddot\theta(0)/\Delta n$", rating.pitch_acceleration_per_load_factor,
         "(rad/s²)/g")]
    return ItemList([[label, ": ", Text(rating.missing_figure if value is None
                                        else f"{format_number(value)} {unit}")]
                     for label, value, unit in figures])


def rating_table(rating: Any, caption: Inline, *, short: bool = False) -> Table:
    """Return one row per criterion: its Level and the limit that decided it.

    Parameters
    ----------
    rating : ConditionRating
        :func:`smallpert.analysis.flying_qualities.condition.rate_condition`'s result.
    caption : inline content
        The table's caption.
    short : bool
        The handout's table: short criterion names, the paragraph of the specification and
        the sources below; otherwise the report's, with the margin and the source per row.

    Examples
    --------
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> from smallpert.analysis.flying_qualities.condition import rate_condition
    >>> table = rating_table(rate_condition(load_aircraft("f104a").condition()), "Levels")
    >>> [cell[0].value for cell in table.header]
    ['criterion', 'verdict', 'deciding limit', 'measured', 'margin', 'source']
    """
    r = rating.rating
    rows: list[list[Inline]] = []
    for x, text in zip(r.ratings, r.table_rows(), strict=True):
        c = x.deciding
        limit: Inline = (Text("") if c is None  # a missed limit of the Level above named so
                         else limit_math(c, name_level=c.level != x.level))
        if short:
            unit = "" if c is None or c.unit == "1" else f" {c.unit}"
            measured = Text("" if c is None or c.measured is None
                            else f"{format_number(c.measured, c.measured_figures)}{unit}")
            rows.append([Text(CRITERION_LABELS.get(x.key, x.title)), Text(x.verdict), limit,
                         measured, Text(x.paragraph)])
        else:
            rows.append([Text(x.title), Text(x.verdict), limit, Text(text[3]), Text(text[4]),
                         Text(x.citation)])
    if short:
        citations = list(dict.fromkeys(x.citation for x in r.ratings))
        return Table(["criterion", "Level", "deciding limit", "measured", "paragraph"], rows,
                     caption=caption, align="lllrl",
                     notes=[Text("Sources: " + "; ".join(citations) + ".")])
    return Table(list(r.TABLE_HEADER), rows, caption=caption, align="lllrrl")


def rating_blocks(rating: Any) -> list[Block]:
    """Return the report's rating: context, n/α and CAP, criteria table, Level, notes.

    Parameters
    ----------
    rating : ConditionRating
        :func:`smallpert.analysis.flying_qualities.condition.rate_condition`'s result.
    """
    r = rating.rating
    phase = f", flight phase {r.phase}" if r.phase else ""
    sources = ", ".join(f"{key} from the {where}" if where != "not given" else
                        f"{key} not given" for key, where in rating.context_source.items())
    blocks: list[Block] = [
        Paragraph(Text(f"MIL-F-8785C, Class {r.aircraft_class}, Category {r.category}{phase} "
                       f"({sources}).")),
        figure_items(rating),
        rating_table(rating, "MIL-F-8785C criteria: the limit that decides each Level"),
        Paragraph(Text(rating.level_sentence())),
    ]
    blocks += [Note(Text(f"{r[key].title} judges the {CRITERION_MODES[key]}, whose name is "
                         f"ambiguous: {why}."))
               for key, why in rating.mode_ambiguities().items()]
    return blocks
