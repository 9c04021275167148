"""The handout's sections, one builder each: ``(HandoutContext) -> Section``.

The numbers come from the analysis of the condition
(:func:`smallpert.analysis.linear.condition.analyze_condition`) and are shown as
:mod:`smallpert.analysis.reports.mode_tables` shows them in ``smallpert analyze``'s report; the
equations come from the derivation's LaTeX (:mod:`smallpert.analysis.handout.derivation`). A part
a condition does not have is a :class:`~smallpert.analysis.documents.Note` of kind "unavailable".
"""

from __future__ import annotations

from functools import partial
from typing import Any

import numpy as np

from smallpert.analysis.documents import (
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
from smallpert.analysis.handout.context import VALIDITY_TOLERANCE, HandoutContext, Unavailable
from smallpert.analysis.handout.derivation import derivation_sections
from smallpert.analysis.linear.condition import FamilyAnalysis, display_name, divergence_statement
from smallpert.analysis.linear.published import TRUST_MARKS
from smallpert.analysis.linear.responses import mode_windows
from smallpert.analysis.reports import linear_document, rating_document
from smallpert.analysis.reports.display import display_unit, latex, symbol
from smallpert.analysis.reports.mode_tables import (
    HEADER_KEYS,
    condition_header,
    numbered_notes,
    trust_mark,
)
from smallpert.analysis.reports.numbers import (
    NOISE_STATEMENT,
    format_number,
    latex_number,
)
from smallpert.analysis.reports.transfer_tables import cleaned_product, dc_gain_text
from smallpert.generated import metadata

__all__ = ["FAMILIES", "aircraft_section", "condition_metadata",
           "equations_section", "figures_section", "flying_qualities_section",
           "matrices_section", "matrix_latex", "mode_table", "modes_section",
           "transfer_function_section", "gain_unit", "unit_text"]

FAMILIES = ("longitudinal", "lateral")


def unit_text(unit: str) -> str:
    """An internal unit in pint's spelling, as a reader writes it.

    Parameters
    ----------
    unit : str
        A unit as the metadata spells it for pint (``"ft/(rad*s**2)"``).

    Examples
    --------
    >>> unit_text("ft/(rad*s**2)"), unit_text("slug*ft**2")
    ('ft/(rad·s²)', 'slug·ft²')
    """
    return (unit.replace("**2", "²").replace("**3", "³").replace("*", "·")
            if unit != "1" else "–")


_SUPERSCRIPTS = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")


def gain_unit(g: Any) -> str:
    """The unit of a factored transfer function's gain K: output per input per sⁿ.

    At high frequency G(s) ≈ K·s⁻ⁿ, n the number of poles less the number of zeros, and
    s is in 1/s, so K is in (output unit)·s⁻ⁿ per (input unit).

    Parameters
    ----------
    g : FactoredTransferFunction
        The factored transfer function (its poles, zeros and input and output units).

    Examples
    --------
    >>> from smallpert.analysis.linear.factored import Factor, FactoredTransferFunction
    >>> g = FactoredTransferFunction("delta_e", "theta", -4.8, (Factor("real", 0.5),),
    ...     (Factor("quadratic", damping_ratio=0.3, natural_frequency=1.5),
    ...      Factor("quadratic", damping_ratio=0.2, natural_frequency=0.15)),
    ...     input_unit="rad", output_unit="rad")
    >>> gain_unit(g)
    'rad·s⁻³ per rad'
    """
    def degree(factors: Any) -> int:
        return sum(2 if f.kind == "quadratic" else 1 for f in factors)

    n = degree(g.poles) - degree(g.zeros)
    power = "" if n == 0 else f"·s{str(-n).translate(_SUPERSCRIPTS)}"
    return f"{unit_text(g.output_unit)}{power} per {unit_text(g.input_unit)}"


def _unavailable(family: str, context: HandoutContext) -> Note:
    return Note(Text(context.analysis.omitted[family]), kind="unavailable",
                title=f"{family.capitalize()} set not available")


def equations_section(context: HandoutContext) -> Section:
    """The assumptions, the nonlinear equations, the perturbation steps, M ẋ = A x + B u.

    Parameters
    ----------
    context : HandoutContext
        The inputs of the handout: the analysis of the condition, and the nonlinear study
        and closed loops when first asked for.
    """
    return Section("From the rigid-body equations to $M\\dot{x} = Ax + Bu$", [
        Paragraph(["Every equation below was printed by the symbolic derivation from the "
                   "same expressions that the numerical analysis evaluates, and none is "
                   "typed by hand: ", Text("smallpert derive", "code"), " writes them into "
                   "the folder ", Text("generated/latex", "code"), " of the program. The "
                   "perturbation variables are the departures from the reference flight; "
                   "the stability derivatives are dimensional, body axes, mass-normalised "
                   "as NASA CR-2144 prints them."]),
    ], derivation_sections())


def _sourced_table(header: list[str], rows: list[tuple[list[Any], str, str]], caption: Any,
                   align: str) -> Table:
    """A table whose last two columns are a trust mark and a numbered source note."""
    references, notes = numbered_notes([source for _, _, source in rows])
    body = [[*cells, Text(mark), Text(reference)]
            for (cells, mark, _), reference in zip(rows, references)]
    return Table([*header, "trust", "source"], body, caption=caption, align=align + "cl",
                 notes=[Text(f"[{k}] {note}") for k, note in enumerate(notes, start=1)])


def _condition_table(context: HandoutContext) -> Table:
    condition, aircraft = context.condition, context.aircraft
    provenance = condition.provenance
    rows: list[tuple[list[Any], str, str]] = []
    for label, value in condition_header(condition)[1:]:  # [0], the name, is the caption
        names = HEADER_KEYS.get(label, ())
        marks = sorted({trust_mark(provenance.get(k, ""))[0] for k in names} - {""})
        sources = [trust_mark(provenance[k])[1] for k in names if k in provenance]
        rows.append(([Text(label), Text(value)], ", ".join(marks),
                     "; ".join(dict.fromkeys(sources))))
    for name, quantity in metadata.GEOMETRY.items():
        rows.append(([Text(quantity.description), Math(
            f"{quantity.latex} = {latex_number(getattr(aircraft, name), 5)}"
            rf"\ \mathrm{{{unit_text(quantity.unit).replace('²', '^{2}')}}}")], "",
            aircraft.source))
    return _sourced_table(["quantity", "value"], rows,
                          caption=[Text(f"{aircraft.name}, condition {condition.name}")],
                          align="ll")


def _derivative_table(context: HandoutContext, family: str) -> Block:
    condition = context.condition
    if condition.given_state_space(family) is not None:
        return Note(f"the {family} set is given as state-space matrices, not derivatives",
                    kind="unavailable")
    values = getattr(condition, family)
    provenance = condition.provenance
    rows: list[tuple[list[Any], str, str]] = []
    for name in metadata.DERIVATIVE_NAMES[family]:
        quantity = metadata.DIMENSIONAL[name]
        mark, source = trust_mark(provenance.get(name, ""))
        rows.append(([Math(quantity.latex), Text(name, "code"),
                      Text(format_number(values[name], 4)), Text(unit_text(quantity.unit))],
                     mark, source))
    kind = condition.source_of(family)
    primed = "; $L'$, $N'$ primed" if family == "lateral" else ""
    return _sourced_table(["derivative", "file key", "value", "unit"], rows,
                          caption=f"{family.capitalize()} dimensional derivatives used "
                                  f"({kind} set; body axes{primed})", align="llrl")


def aircraft_section(context: HandoutContext) -> Section:
    """The aircraft, the condition and every derivative, with sources and trust marks.

    Parameters
    ----------
    context : HandoutContext
        The inputs of the handout: the analysis of the condition, and the nonlinear study
        and closed loops when first asked for.
    """
    condition = context.condition
    described = f" ({condition.description})" if condition.description else ""
    blocks: list[Block] = [
        Paragraph(["The data of the ", Text(context.aircraft.name), " at condition ",
                   Text(condition.name + described), ", from ", Text(context.aircraft.source),
                   ". Each value carries the trust mark its aircraft file gives it:"]),
        ItemList([[Text(mark, "strong"), Text(f": {meaning}")]
                  for mark, meaning in TRUST_MARKS.items()]),
        _condition_table(context),
    ]
    blocks += [Note(Text(note), kind="warning", title="About the data")
               for note in context.analysis.data_notes]
    for family in FAMILIES:
        if family in context.analysis.families:
            blocks.append(_derivative_table(context, family))
        else:
            blocks.append(_unavailable(family, context))
    return Section("The aircraft and its data", blocks)


def matrix_latex(matrix: np.ndarray, digits: int = 4) -> str:
    """A numeric matrix as LaTeX (``\\left[\\begin{matrix}…``), zeros as 0.

    Parameters
    ----------
    matrix : ndarray
        A two-dimensional numeric matrix.
    digits : int, default 4
        Significant figures.

    Examples
    --------
    >>> print(matrix_latex(np.array([[1.0, -0.000304], [0.0, 2.5e-9]])))
    \\left[\\begin{matrix}1 & -0.000304 \\\\ 0 & 2.5 \\times 10^{-9}\\end{matrix}\\right]
    """
    rows = [" & ".join(latex_number(float(x) + 0.0, digits) for x in row)
            for row in np.atleast_2d(matrix)]
    return r"\left[\begin{matrix}" + r" \\ ".join(rows) + r"\end{matrix}\right]"


def _column(names: tuple[str, ...]) -> str:
    return "(" + ", ".join(latex(n) for n in names) + ")^{T}"


def _matrices(family: FamilyAnalysis) -> list[Block]:
    model = family.model
    inverse = np.linalg.inv(model.M)  # display only: the analysis solves, never inverts
    return [
        Paragraph(["State ", Math("x = " + _column(model.states)), ", inputs ",
                   Math("u = " + _column(model.inputs)), "; units: ",
            Text(", ".join(f"{symbol(n)} {unit_text(model.units[n])}"
                           for n in model.states + model.inputs)), "."]),
        Equation(rf"M = {matrix_latex(model.M)}"),
        Equation(rf"A = {matrix_latex(model.A)}"),
        Equation(rf"B = {matrix_latex(model.B)}"),
        Paragraph("Solved numerically (never inverted symbolically), the explicit form "
                  r"$\dot{x} = \tilde{A}x + \tilde{B}u$ has"),
        Equation(rf"\tilde{{A}} = M^{{-1}}A = {matrix_latex(cleaned_product(inverse, model.A))}"),
        Equation(rf"\tilde{{B}} = M^{{-1}}B = {matrix_latex(cleaned_product(inverse, model.B))}"),
        Paragraph(Text(NOISE_STATEMENT)),
    ]


def matrices_section(context: HandoutContext) -> Section:
    """The numeric M, A, B of each family (and M⁻¹A, M⁻¹B).

    Parameters
    ----------
    context : HandoutContext
        The inputs of the handout: the analysis of the condition, and the nonlinear study
        and closed loops when first asked for.
    """
    subsections = []
    for family in FAMILIES:
        fam = context.analysis.families.get(family)
        blocks = _matrices(fam) if fam else [_unavailable(family, context)]
        subsections.append(Section(f"{family.capitalize()}", blocks))
    return Section("The numbers: $M$, $A$, $B$", [
        Paragraph("The matrices of the linear equations above, evaluated for this "
                  "condition (internal units: ft, slug, s, lbf, rad)."),
    ], subsections)


def _tf_blocks(family: FamilyAnalysis) -> list[Block]:
    blocks: list[Block] = list(linear_document.transfer_equations(family.transfer_functions))
    rows: list[list[Inline]] = []
    for g in family.transfer_functions:
        dc, caveat = dc_gain_text(g)
        rows.append([Math(rf"{latex(g.output)}/{latex(g.input)}"),
                     Text(f"{unit_text(g.output_unit)} per {unit_text(g.input_unit)}"),
                     Text(format_number(g.gain, 5)), Text(gain_unit(g)), Text(dc),
                     Text(caveat)])
    blocks.append(Table(["channel", "unit", "gain $K$", "unit of $K$", "DC gain", "caveat"],
                        rows,
                        caption=f"{family.family.capitalize()} channels: high-frequency gain "
                                "and DC gain", align="llrlrl"))
    blocks += [Note(Text(reason), kind="unavailable")
               for reason in family.missing_inputs.values()]
    return blocks


def transfer_function_section(context: HandoutContext) -> Section:
    """Every transfer function of each family in CR-2144's factored form.

    Parameters
    ----------
    context : HandoutContext
        The inputs of the handout: the analysis of the condition, and the nonlinear study
        and closed loops when first asked for.
    """
    subsections = []
    for family in FAMILIES:
        fam = context.analysis.families.get(family)
        blocks = _tf_blocks(fam) if fam else [_unavailable(family, context)]
        subsections.append(Section(family.capitalize(), blocks))
    return Section("Transfer functions", [
        Paragraph("Each channel as gain × zeros / poles: first-order factors "
                  r"$(s + 1/T)$, quadratic factors $s^{2} + 2\zeta\omega s + \omega^{2}$ "
                  r"written with their $\zeta$ and $\omega$; the poles are the eigenvalues "
                  r"of $M^{-1}A$, the zeros the transmission zeros. "),
        Paragraph(Text(NOISE_STATEMENT)),
        Paragraph("A DC gain is the final value after a unit step only when every pole is "
                  "in the left half-plane: a channel with a divergent mode never settles "
                  "(caveat “not reached”), one with a pole at the origin integrates (∞)."),
    ], subsections)


def mode_table(family: FamilyAnalysis, caption: str) -> Table:
    """The modes of a family as the report shows them, without the roots (the mode shapes
    list them): :func:`smallpert.analysis.reports.linear_document.mode_table`.

    Parameters
    ----------
    family : FamilyAnalysis
        The analysed family (longitudinal or lateral).
    caption : str
        The table's caption.
    """
    return linear_document.mode_table(family, Text(caption), roots=False)


def _comparison(context: HandoutContext, family: FamilyAnalysis) -> list[Block]:
    names = {m.name for m in family.modes}
    rows = [r for r in context.analysis.published if r.mode in names]
    if not rows:
        return [Paragraph(["The aircraft file publishes no values for the ",
                           Text(family.family), " modes of this condition."])]
    return [linear_document.comparison_table(
        rows, f"{family.family.capitalize()} modes beside the published values")]


def modes_section(context: HandoutContext) -> Section:
    """The modes, the published values beside them with the reasons they differ, shapes.

    Parameters
    ----------
    context : HandoutContext
        The inputs of the handout: the analysis of the condition, and the nonlinear study
        and closed loops when first asked for.
    """
    subsections = []
    for family in FAMILIES:
        fam = context.analysis.families.get(family)
        if fam is None:
            subsections.append(Section(family.capitalize(), [_unavailable(family, context)]))
            continue
        windows = ", ".join(f"{display_name(w.mode)} {w.horizon:g} s"
                            for w in mode_windows(fam.modes))
        subsections.append(Section(family.capitalize(), [
            mode_table(fam, f"{family.capitalize()} modes of {context.aircraft.name}, "
                            f"condition {context.condition.name}"),
            *_comparison(context, fam),
            linear_document.shape_table(fam),
            Paragraph(f"The open-loop figures show each mode in its own window: {windows}."),
        ]))
    return Section("Modes of motion", [
        Paragraph(["Oscillatory modes as natural frequency ", Math(r"\omega_n"),
                   ", damping ratio ", Math(r"\zeta"), " and period; first-order modes as ",
                   Math("1/T"), " and ", Math("T"), " (CR-2144's factor ", Math("s + 1/T"),
                   "; negative when divergent), with the time to half or to double "
                   "amplitude."]),
        Paragraph(Text(divergence_statement(context.analysis))),
    ], subsections)


def flying_qualities_section(context: HandoutContext) -> Section:
    """The condition rated against MIL-F-8785C: context, n/α and CAP, one row per criterion
    with its Level, the limit that decided it and the paragraph.

    Parameters
    ----------
    context : HandoutContext
        The inputs of the handout: the analysis of the condition, and the nonlinear study
        and closed loops when first asked for.
    """
    rating = context.flying_qualities
    if isinstance(rating, Unavailable):
        return Section("Flying qualities", [Note(Text(rating.reason), kind="unavailable")])
    r = rating.rating
    phase = f", flight phase {r.phase}" if r.phase else ""
    return Section("Flying qualities", [
        Paragraph(Text(f"The condition rated against MIL-F-8785C for Class {r.aircraft_class}, "
                       f"Category {r.category}{phase}: each criterion's Level, the limit that "
                       "decided it (at Level 1, its limit nearest to failing; at Level 2 or "
                       "3, the limit of the Level above that it misses; worse than Level 3, "
                       "the Level 3 limit most missed) and the paragraph of the "
                       "specification.")),
        rating_document.figure_items(rating),
        rating_document.rating_table(
            rating, Text(f"MIL-F-8785C Levels of {context.aircraft.name}, condition "
                         f"{context.condition.name}"), short=True),
        Paragraph(Text(rating.level_sentence())),
    ])


def _open_loop(context: HandoutContext) -> list[Block]:
    from smallpert.analysis.linear.condition import RATE_CHANNELS, SEED_CHANNELS
    from smallpert.analysis.reports.linear_figures import STEP, mode_step_figure, pole_zero_figure

    validity = context.validity_facts()
    ranges = None if isinstance(validity, Unavailable) else validity["ranges"]
    checked = ", ".join(f"{symbol(k)} {format_number(v, 3)} {display_unit(k)[0]}"
                        for k, v in (ranges or {}).items())
    shading = ("Shaded, panel by panel: the part of a response after its own output has "
               "left the amplitude range in which that output's linear error stayed within "
               f"{VALIDITY_TOLERANCE:.0%}, the error being the peak |linear − nonlinear| as "
               "a fraction of the peak nonlinear response for elevator doublets and aileron "
               "pulses of growing amplitude (the nonlinear model below). The ranges: "
               f"{checked}. Beyond its range a curve is not to be trusted; an output the "
               "study does not measure is not shaded."
               if ranges else "Not shaded: the nonlinear model is not available for this "
               "condition, so the amplitude range of the linear model was not measured.")
    blocks: list[Block] = []
    for name, family in context.analysis.families.items():
        thrust = (f" ({STEP['lbf'][1]} of thrust)"
                  if "lbf" in (family.model.units[i] for i in family.model.inputs) else "")
        blocks.append(Figure(context.drawn(f"figure1-{name}",
                                           partial(mode_step_figure, family, ranges=ranges)),
                             caption=[f"Open loop, {name} (the student report's Figure 1): "
                                      f"responses to a {STEP['rad'][1]} control step{thrust} "
                                      "from trim, one row per mode in that mode's window. ",
                                      Text(shading)],
                             name=f"figure1-{name}"))
    fams = context.analysis.families
    groups = {f: [fams[f].tf(i, o) for g, i, o in SEED_CHANNELS + RATE_CHANNELS
                  if g == f and fams[f].has_tf(i, o)] for f in fams}
    if groups:
        blocks.append(Figure(context.drawn("s-plane", partial(pole_zero_figure, groups)),
                             caption="Poles (×) and transmission zeros of the student report's "
                                     "channels on linear axes, with lines of constant "
                                     r"$\zeta$ and circles of constant $\omega_n$; each "
                                     "channel has its own marker, so coincident zeros show as "
                                     "concentric rings.", name="s-plane"))
    return blocks


def _closed_loop(context: HandoutContext) -> list[Block]:
    from smallpert.analysis.closed_loop.requirements import requirements_text
    from smallpert.analysis.reports.control_figures import (
        CLOSED_LOOP_FIGURES,
        closed_loop_figure,
    )

    loops = context.loop_facts()
    if isinstance(loops, Unavailable):
        return [Note(Text(loops.reason), kind="unavailable")]
    blocks: list[Block] = [Paragraph([
        "The student report's Figures 2–4, for the loops flown in practice: pitch-attitude "
        "hold with autothrottle, roll-attitude hold with a washed-out yaw damper, heading "
        "hold through a bank command. PID gains minimise the integral of $t^{2}e^{2}$ "
        "after a step command and a step disturbance, under the requirements below; "
        "actuators and sensors are first-order lags (", Text("smallpert control", "code"),
        " designs and tabulates every loop)."]), Paragraph(Text(requirements_text()))]
    for stem, title in CLOSED_LOOP_FIGURES:
        def draw(stem: str = stem) -> Any:  # the loops are designed only if it is missing
            return closed_loop_figure(_designed(context), stem)

        blocks.append(Figure(context.drawn(stem, draw, lambda: _designed(context)),
                             caption=Text(f"{title}."), name=stem))
    blocks.append(_loop_table(loops["loops"]))
    blocks += [Note(Text(f"{name}: {reason}"), kind="unavailable")
               for name, reason in loops["skipped"].items()]
    return blocks


def _loop_table(loops: list[tuple[str, dict[str, Any]]]) -> Table:
    """Margins and step figures of the designed loops (their evaluation's record)."""
    rows: list[list[Inline]] = []
    for name, record in loops:
        stable = record["closed_loop_stable"]

        def shown(key: str, missing: str, record: dict = record, stable: bool = stable) -> Text:
            if not stable:
                return Text("—")
            value = record[key]
            return Text(missing if value is None else format_number(value, 3))

        rows.append([Text(name, "code"), Text("yes" if stable else "no"),
                     shown("gain_margin_db", "∞"), shown("phase_margin_deg", "∞"),
                     *(shown(key, "—") for key in ("rise_time_s", "settling_time_s",
                                                   "overshoot_percent")),
                     Text("yes" if record["requirements_met"] else "no")])
    return Table(["loop", "stable", "GM (dB)", "PM (deg)", "rise (s)",
                  "settling (s)", "overshoot (%)", "met"], rows,
                 caption="The loops of Figures 2–4: the smallest margins over their break "
                         "points, and the response to the step command", align="lcrrrrrc",
                 notes=["GM, PM: gain and phase margins; met: every requirement above is "
                        "met. ∞: no crossing, so no gain (or phase) change makes the loop "
                        "unstable; —: the figure does not exist (an unstable loop has no "
                        "margins, rise or settling)."])


def _designed(context: HandoutContext) -> list[Any]:
    """The designed loops (designed here if their facts came from the cache)."""
    loops = context.closed_loops
    assert not isinstance(loops, Unavailable)  # their facts said they are available
    return loops.loops


def _study(context: HandoutContext) -> Any:
    """The amplitude study's responses (run here if the facts came from the cache)."""
    validity = context.validity
    assert not isinstance(validity, Unavailable)  # its facts said it is available
    return validity.study


def _nonlinear(context: HandoutContext) -> list[Block]:
    from smallpert.analysis.reports.validity_report import validity_figure

    validity = context.validity_facts()
    if isinstance(validity, Unavailable):
        return [Note(Text(validity.reason), kind="unavailable")]
    rows: list[list[Inline]] = []
    for row in validity["rows"]:
        errors = ", ".join(f"{symbol(k)} {100 * v:.2g} %" for k, v in
                           row["relative_error"].items())
        rows.append([Text(row["manoeuvre"]), Text(format_number(row["amplitude_deg"], 3)),
                     Text(errors)])
    ranges = ", ".join(f"{symbol(k)} {format_number(v, 3)}" for k, v in
                       validity["ranges"].items())
    return [
        Paragraph("The nonlinear six-degree-of-freedom model (the derivation's rigid-body "
                  "equations with an aerodynamic model built from the dimensionless "
                  "derivatives) trimmed at this condition, and its linearisation, both "
                  "driven by the same elevator doublets and aileron pulses of growing "
                  "amplitude."),
        Figure(context.drawn("nonlinear-vs-linear",
                             lambda: validity_figure(_study(context)),
                             lambda: _study(context)),
               caption="Nonlinear (solid, one colour per amplitude) against linear "
                       "(dashed) responses per degree of input, and the linear model's "
                       "peak error against the amplitude.", name="nonlinear-vs-linear"),
        Table(["manoeuvre", "amplitude (deg)", "peak error of the linear model"], rows,
              caption="Linear model error: peak |linear − nonlinear| as a percentage of the "
                      "peak nonlinear response", align="lrl",
              notes=[Text(f"Amplitude range checked (error ≤ {VALIDITY_TOLERANCE:.0%}), "
                          f"largest peak perturbation, deg, deg/s or ft/s: {ranges}.")]),
    ]


def figures_section(context: HandoutContext) -> Section:
    """Open loop (Figure 1, s-plane), closed loop (Figures 2–4), nonlinear vs linear.

    Parameters
    ----------
    context : HandoutContext
        The inputs of the handout: the analysis of the condition, and the nonlinear study
        and closed loops when first asked for.
    """
    return Section("Figures", [], [
        Section("Open loop", _open_loop(context)),
        Section("Closed loop", _closed_loop(context)),
        Section("The nonlinear model against the linear one", _nonlinear(context)),
    ])


def condition_metadata(context: HandoutContext) -> list[tuple[Any, Any]]:
    """The document's metadata pairs: aircraft, condition (altitude, Mach), the program.

    Parameters
    ----------
    context : HandoutContext
        The inputs of the handout: the analysis of the condition, and the nonlinear study
        and closed loops when first asked for.
    """
    condition = context.condition
    mach = "" if condition.mach is None else f", Mach {format_number(condition.mach)}"
    altitude = ("" if condition.altitude is None
                else f", altitude {format_number(condition.altitude, 6)} ft")
    return [("Aircraft", Text(context.aircraft.name)),
            ("Condition", Text(f"{condition.name}{altitude}{mach}")),
            ("Written by", Text("smallpert handout"))]
