"""The linear report of one condition as a document, and the tables the handout shares.

:func:`report_document` is ``smallpert analyze``'s report: the condition, the stability
statement, each family's modes and mode shapes, the computed values beside the published
ones, the MIL-F-8785C rating, the factored transfer functions with their checks, the
residues and the figures. The blocks it is made of are built here once and composed by the
teaching handout too (:mod:`smallpert.analysis.handout.content`): :func:`mode_table`,
:func:`shape_table`, :func:`comparison_table`, :func:`transfer_table`,
:func:`transfer_equations`, :func:`condition_table`. What the cells say (1/T for real
modes, noise as 0, flagged DC gains) is :mod:`smallpert.analysis.reports.mode_tables` and
:mod:`smallpert.analysis.reports.transfer_tables`.

Names and texts from the aircraft file are always :class:`~smallpert.analysis.documents.Text`,
shown literally in every format.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from smallpert.analysis.documents import (
    Document,
    Equation,
    Figure,
    ItemList,
    Math,
    Note,
    Paragraph,
    Section,
    Table,
    Text,
)
from smallpert.analysis.documents.model import Block, Inline
from smallpert.analysis.linear.condition import (
    RATE_CHANNELS,
    SEED_CHANNELS,
    FamilyAnalysis,
    display_name,
)
from smallpert.analysis.linear.factored import FactoredTransferFunction
from smallpert.analysis.linear.published import TRUST_MARKS
from smallpert.analysis.linear.residues import residue_of
from smallpert.analysis.linear.responses import mode_windows
from smallpert.analysis.reports.display import latex, symbol
from smallpert.analysis.reports.mode_tables import (
    LATERAL_SHAPE,
    LONGITUDINAL_SHAPE,
    condition_header,
    mode_cells,
    mode_rows,
    numbered_notes,
    shape_cells,
    shape_rows,
)
from smallpert.analysis.reports.numbers import (
    NOISE_STATEMENT,
    format_complex,
    format_number,
    percent_text,
)
from smallpert.analysis.reports.rating_document import rating_blocks
from smallpert.analysis.reports.transfer_tables import (
    cleaned_factors,
    dc_gain_text,
    factor_text,
    factored_latex,
    residue_terms,
)
from smallpert.generated import metadata

__all__ = ["DC_FLAG", "DC_NOTE", "MODE_COLUMNS", "comparison_table", "condition_table",
           "mode_table", "report_document", "shape_table", "transfer_equations",
           "transfer_table", "window_sentence"]

DC_FLAG = "†"
DC_NOTE = (f"{DC_FLAG} not reached: the channel has poles in the right half-plane, so its "
           "response diverges and never settles at the DC gain (the final-value theorem "
           "does not apply); ∞: a pole at the origin (an integrator).")

#: Columns of the modes table: key of :func:`~smallpert.analysis.reports.mode_tables.mode_cells`
#: -> heading (markup: ``$…$`` is math).
MODE_COLUMNS = {"mode": "mode", "roots": "roots (1/s)", "omega": r"$\omega_n$ (rad/s)",
                "zeta": r"$\zeta$", "period": "period (s)", "inverse_T": "$1/T$ (1/s)",
                "T": "$T$ (s)", "half": r"$t_{1/2}$ (s)", "double": "$t_2$ (s)",
                "status": "status"}


def mode_table(family: FamilyAnalysis, caption: Inline, *, roots: bool = True) -> Table:
    """Return the modes of a family: ω_n, ζ, period for oscillations, 1/T and T for real roots.

    Parameters
    ----------
    family : FamilyAnalysis
        One family of :func:`smallpert.analysis.linear.condition.analyze_condition`.
    caption : inline content
        The table's caption.
    roots : bool
        With the column of roots (the report); the handout lists them in the mode shapes.

    Examples
    --------
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> from smallpert.analysis.linear.condition import analyze_condition
    >>> lateral = analyze_condition(load_aircraft("f104a").condition()).families["lateral"]
    >>> table = mode_table(lateral, "Lateral modes")
    >>> [cell[0].value for cell in table.rows[0][:2]]
    ['roll', '−1.86']
    """
    keys = [key for key in MODE_COLUMNS if roots or key != "roots"]
    rows: list[list[Inline]] = []
    ambiguous = []
    for row in mode_rows(family.modes):
        cells = mode_cells(row) | {"mode": display_name(row.name)
                                   + (" (ambiguous)" if row.ambiguous else "")}
        rows.append([Text(cells[key]) for key in keys])
        if row.ambiguous is not None:
            ambiguous.append(Text(f"Ambiguous: {display_name(row.name)}: {row.ambiguous}"))
    return Table([MODE_COLUMNS[key] for key in keys], rows, caption=caption,
                 align="l" + "r" * (len(keys) - 2) + "l", notes=ambiguous)


def shape_table(family: FamilyAnalysis) -> Table:
    """Return the normalised mode shapes: u/V, α, θ per unit θ or β, φ, p, r per unit φ.

    Parameters
    ----------
    family : FamilyAnalysis
        One family of the analysis.

    Examples
    --------
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> from smallpert.analysis.linear.condition import analyze_condition
    >>> lateral = analyze_condition(load_aircraft("f104a").condition()).families["lateral"]
    >>> shape_table(lateral).rows[0][2]
    (Math(latex='\\\\phi'),)
    """
    keys = LONGITUDINAL_SHAPE if family.family == "longitudinal" else LATERAL_SHAPE
    header = ["mode", "root (1/s)", "per unit of"] + [f"${tex}$ ({unit})"
                                                     for _, _, tex, unit in keys]
    rows: list[list[Inline]] = [
        [Text(display_name(row.mode)), Text(format_complex(row.eigenvalue)),
         Math(latex(row.reference)), *(Text(c) for c in shape_cells(row))]
        for row in shape_rows(family.modes, family.model)]
    return Table(header, rows, caption=f"{family.family.capitalize()} mode shapes",
                 align="llc" + "r" * len(keys),
                 notes=["Amplitude of each quantity per unit of the reference angle: "
                        r"$|a|\angle$phase for an oscillatory mode, signed for a real one; "
                        "angles in rad per rad, rates in (rad/s) per rad = 1/s."])


def comparison_table(rows: Sequence[Any], caption: Inline) -> Table:
    """Return computed values beside the published ones, with trust marks and numbered notes.

    Parameters
    ----------
    rows : sequence of PublishedComparison
        Rows of ``ConditionAnalysis.published``.
    caption : inline content
        The table's caption.

    Examples
    --------
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> from smallpert.analysis.linear.condition import analyze_condition
    >>> analysis = analyze_condition(load_aircraft("f104a").condition())
    >>> table = comparison_table(analysis.published, "Published")
    >>> [cell[0].value for cell in table.header][-3:]
    ['trust', 'source', 'note']
    """
    references, notes = numbered_notes([r.note or r.reason or "" for r in rows])
    cells: list[list[Inline]] = []
    for row, reference in zip(rows, references):
        computed = (format_number(row.computed) if row.computed is not None
                    else "not computable")
        difference = ("" if row.relative_difference is None
                      else percent_text(row.relative_difference))
        cells.append([Text(display_name(row.mode) if row.mode else "condition"),
                      Math(metadata.PUBLISHED[row.quantity].latex),
                      Text(computed), Text(format_number(row.published)), Text(difference),
                      Text(row.trust), Text(row.source), Text(reference)])
    return Table(["mode", "quantity", "computed here", "published", "difference", "trust",
                  "source", "note"], cells, caption=caption, align="lcrrrcll",
                 notes=[Text(f"[{k}] {note}") for k, note in enumerate(notes, start=1)])


def trust_legend() -> Paragraph:
    """Return the sentence that defines every trust mark (bold mark, then its meaning)."""
    parts: list[Inline] = ["Trust marks of the published values and of the aircraft data: "]
    for index, (mark, meaning) in enumerate(TRUST_MARKS.items()):
        parts += [Text("; " if index else ""), Text(mark, "strong"), Text(f" {meaning}")]
    return Paragraph([*parts, "."])


def window_sentence(family: FamilyAnalysis) -> str:
    """Return which window Figure 1 gives each mode, and which divergent mode capped any.

    Parameters
    ----------
    family : FamilyAnalysis
        One family of the analysis.
    """
    windows = mode_windows(family.modes)
    parts = [f"{display_name(w.mode)} {w.horizon:g} s" for w in windows]
    capped = [w for w in windows if w.limited_by]
    text = "Figure 1 windows, one per mode: " + ", ".join(parts) + "."
    if capped:
        names = ", ".join(display_name(w.mode) for w in capped)
        text += (f" The {names} window is capped at ten doubling times of the divergent "
                 f"{display_name(capped[0].limited_by or '')}, which dominates any longer "
                 "linear response.")
    return text


def _factors(factors: Sequence[Any]) -> str:
    return "; ".join(factor_text(f) for f in factors) or "1"


def _tf_row(g: FactoredTransferFunction, checks: Sequence[Any]) -> list[Inline]:
    zeros, poles = cleaned_factors(g)
    worst = max((c.error for c in checks if c.error is not None), default=None)
    verdict = (Text("pass") if all(c.passed for c in checks) else Text("FAIL", "strong"))
    dc, caveat = dc_gain_text(g)
    if caveat.startswith("not reached"):
        dc = f"{dc} {DC_FLAG}"
    return [Text(f"{symbol(g.output)}/{symbol(g.input)}"),
            Text(f"{g.output_unit} per {g.input_unit}"), Text(format_number(g.gain, 5)),
            Text(_factors(zeros)), Text(_factors(poles)), Text(dc),
            [verdict, Text(f" ({format_number(worst, 2)})")]]


def transfer_table(family: FamilyAnalysis) -> Table:
    """Return every transfer function of a family, factored, with DC gain and checks.

    Parameters
    ----------
    family : FamilyAnalysis
        One family of the analysis.

    Examples
    --------
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> from smallpert.analysis.linear.condition import analyze_condition
    >>> lateral = analyze_condition(load_aircraft("f104a").condition()).families["lateral"]
    >>> transfer_table(lateral).rows[0][0][0].value
    'β/δa'
    """
    rows = [_tf_row(g, family.checks[(g.input, g.output)]) for g in family.transfer_functions]
    return Table(["channel", "unit", "$K$", "numerator", "denominator", "DC gain", "checks"],
                 rows, caption=f"{family.family.capitalize()} transfer functions",
                 align="llrllrl", notes=[Text(DC_NOTE)])


def _channels(family: FamilyAnalysis) -> list[FactoredTransferFunction]:
    """The student report's channels of a family and the two rate channels, where computed."""
    return [family.tf(i, o) for f, i, o in SEED_CHANNELS + RATE_CHANNELS
            if f == family.family and family.has_tf(i, o)]


def transfer_equations(transfer_functions: Sequence[FactoredTransferFunction]
                       ) -> list[Equation]:
    """Return each transfer function as a display equation, G(s) = K · zeros / poles.

    Parameters
    ----------
    transfer_functions : sequence of FactoredTransferFunction
        The channels to show.
    """
    return [Equation(factored_latex(g)) for g in transfer_functions]


def condition_table(condition: Any) -> Table:
    """Return the flight condition: altitude, Mach, speed, density, weight, inertias, trim.

    Parameters
    ----------
    condition : Condition
        The aircraft file's condition (:func:`smallpert.analysis.aircraft.load_aircraft`).
    """
    return Table(["flight condition", "value"],
                 [[Text(label), Text(value)] for label, value in condition_header(condition)],
                 caption="The flight condition (body axes; angles in degrees)", align="ll")


def _condition_section(analysis: Any) -> Section:
    blocks: list[Block] = []
    if analysis.flight_condition is not None:
        condition = analysis.flight_condition
        blocks += [condition_table(condition),
                   Paragraph(["Data: ", Text(condition.aircraft.source), "."])]
    blocks.append(Paragraph(["Small-perturbation models in body axes (ft, slug, s, lbf, rad "
                             "inside; angles in rad unless marked). Written by ",
                             Text("smallpert analyze", "code"), "."]))
    return Section("The condition", blocks)


def _family_section(family: FamilyAnalysis) -> Section:
    name = family.family.capitalize()
    blocks: list[Block] = [
        mode_table(family, f"{name} modes"),
        Paragraph(["Oscillatory modes as ", Math(r"\omega_n"), ", ", Math(r"\zeta"),
                   " and period; first-order modes as ", Math("1/T"), " and ", Math("T"),
                   " (CR-2144's factor ", Math("s + 1/T"), "; negative when divergent); ",
                   Math(r"t_{1/2}"), " time to half, ", Math("t_2"),
                   " time to double the amplitude."]),
        Paragraph(Text(window_sentence(family))),
        shape_table(family),
        Paragraph(Text(NOISE_STATEMENT)),
    ]
    neutral = [m.name for m in family.extended_modes if m.status == "neutral"]
    if neutral:
        blocks.append(Paragraph(Text(
            f"With the position/heading states included ({', '.join(family.extended.states)})"
            f", the extra modes are neutral: {', '.join(neutral)}.")))
    return Section(f"{name} modes", blocks)


def _transfer_section(analysis: Any, summary: dict[str, Any]) -> Section:
    blocks: list[Block] = [Paragraph(Text(
        "Factored as CR-2144 prints them: gain K (leading numerator coefficient over a "
        "monic denominator), real factors (s + 1/T) as 1/T, quadratics "
        "(s² + 2ζω·s + ω²) as ζ, ω (rad/s). Poles are eigenvalues, zeros transmission "
        "zeros. Checks: poles are the roots of det(sM − A), DC gain = −C·A⁻¹·B + D where finite, "
        "factored G(jω) = state-space G(jω) to 1e-9 relative (worst error shown). "
        + NOISE_STATEMENT))]
    subsections = []
    for family in analysis.families.values():
        sub: list[Block] = [transfer_table(family)]
        channels = _channels(family)
        if channels:
            sub.append(Paragraph("The student report's channels, factored:"))
            sub += transfer_equations(channels)
        sub += [Note(Text(f"Not computed: {reason}."), kind="unavailable")
                for reason in family.missing_inputs.values()]
        subsections.append(Section(family.family.capitalize(), sub))
    verdict = "yes" if summary["all_checks_pass"] else "NO"
    blocks.append(Paragraph(Text(f"All consistency checks pass: {verdict}.")))
    return Section("Transfer functions", blocks, subsections)


def _residue_section(analysis: Any) -> Section:
    items = []
    for family in analysis.families.values():
        for g in _channels(family):
            terms = "; ".join(f"p = {p}: r = {r}" for p, r in residue_terms(g, residue_of(g)))
            items.append(Text(f"{symbol(g.output)}/{symbol(g.input)}: {terms}"))
    return Section("Residues of the student report's channels", [
        Paragraph(["Partial fractions ", Math("r/(s - p)"), " in MATLAB ",
                   Text("residue", "code"), " layout, from the eigenvalue poles (internal "
                   "units)."]),
        *([ItemList(items)] if items else [])])


def report_document(analysis: Any, summary: dict[str, Any], rating: Any = None,
                    figures: Sequence[Figure] = ()) -> Document:
    """Return ``smallpert analyze``'s report of one condition.

    Parameters
    ----------
    analysis : ConditionAnalysis
        :func:`smallpert.analysis.linear.condition.analyze_condition`'s result.
    summary : dict
        The JSON summary (:func:`smallpert.analysis.reports.linear_report.summary_dict`):
        the stability statement, the published comparison's presence, the data notes, the
        reason a condition is not rated.
    rating : ConditionRating, optional
        The MIL-F-8785C rating, or None (the summary says why).
    figures : sequence of Figure
        The figures (:func:`smallpert.analysis.reports.linear_report.report_figures`).

    Examples
    --------
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> from smallpert.analysis.documents import render_markdown
    >>> from smallpert.analysis.linear.condition import analyze_condition
    >>> from smallpert.analysis.reports.linear_report import summary_dict
    >>> analysis = analyze_condition(load_aircraft("f104a").condition())
    >>> document = report_document(analysis, summary_dict(analysis, []))
    >>> render_markdown(document).text.splitlines()[0]
    '# Linear analysis: F-104A Starfighter, condition FC1'
    """
    sections = [_condition_section(analysis)]
    if summary["data_notes"]:
        sections.append(Section("About the data",
                                [ItemList([Text(note) for note in summary["data_notes"]])]))
    sections.append(Section("Stability", [
        Paragraph(Text(summary["stability"])),
        *(Note(Text(f"{family.capitalize()}: {reason}."), kind="unavailable")
          for family, reason in analysis.omitted.items())]))
    sections += [_family_section(family) for family in analysis.families.values()]
    if analysis.published:
        sections.append(Section("Computed beside the published values", [
            trust_legend(),
            comparison_table(analysis.published, "Computed beside the published values")]))
    sections.append(Section("Flying qualities (MIL-F-8785C)", rating_blocks(rating)
                            if rating is not None else [Paragraph(
                                ["Not rated: ", Text(summary["flying_qualities"]["reason"])])]))
    sections.append(_transfer_section(analysis, summary))
    sections.append(_residue_section(analysis))
    if figures:
        sections.append(Section("Figures", list(figures)))
    return Document(["Linear analysis: ", Text(analysis.aircraft), ", condition ",
                     Text(analysis.condition)], sections)
