"""The linear analysis of one flight condition, as a JSON summary and a Markdown report.

:func:`analyze_condition` computes models, modes, horizons, every transfer function with
its consistency checks, and the residues of the seed report's six; :func:`write_report`
writes figures, ``summary.json`` and ``report.md`` into a directory, each file atomically
(temporary file in the same directory, then ``os.replace``).
"""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from analysis.factored import FactoredTransferFunction
from analysis.modes import ModeSet, identify_modes
from analysis.residues import residue_of
from analysis.responses import Horizons, choose_horizons
from analysis.statespace import LinearModel, lateral_system, longitudinal_system
from analysis.transfer import Check, check_transfer_function, transfer_function

# The seed report's Figure 1 channels, then the rate versions it actually plotted.
SEED_CHANNELS = (("longitudinal", "delta_e", "theta"), ("longitudinal", "delta_T", "theta"),
                 ("lateral", "delta_a", "phi"), ("lateral", "delta_a", "psi"),
                 ("lateral", "delta_r", "phi"), ("lateral", "delta_r", "psi"))
RATE_CHANNELS = (("lateral", "delta_a", "p"), ("lateral", "delta_r", "r"))

# Published modes, NASA CR-2144 Tables III-4 and III-8 as transcribed in the project's
# reference data: (mode, quantity) -> (value, trust mark).
PUBLISHED = {
    ("f104a", "FC1"): {
        ("roll", "1/T"): (1.86, "A"),
        ("spiral", "1/T"): (-0.000594, "A"),
        ("dutch roll", "zeta"): (-0.0345, "A"),
        ("dutch roll", "omega"): (2.10, "A"),
        ("short period", "zeta"): (0.303, "C"),
        ("short period", "omega"): (1.59, "C"),
        ("phugoid", "zeta"): (0.249, "C"),
        ("phugoid", "omega"): (0.142, "C"),
    },
}
TRUST_C_NOTE = (
    "[C]: the longitudinal published values do not follow from the tabulated derivatives "
    "(no single plausible change explains the gap; a transcription slip is likely). The "
    "computed column is what the derivatives give; the published value is shown beside it.")


@dataclass
class FamilyAnalysis:
    """Models, modes, horizons and transfer functions of one family (longitudinal/lateral)."""

    family: str
    model: LinearModel
    extended: LinearModel
    modes: ModeSet
    extended_modes: ModeSet
    horizons: Horizons
    transfer_functions: list[FactoredTransferFunction] = field(default_factory=list)
    checks: dict[tuple[str, str], tuple[Check, ...]] = field(default_factory=dict)

    def model_for(self, output: str) -> LinearModel:
        """The smallest model that has ``output`` (the extended one for ψ, h, x_E, y_E)."""
        return self.model if output in self.model.outputs else self.extended

    def tf(self, input_name: str, output: str) -> FactoredTransferFunction:
        """Return the computed transfer function output/input."""
        for g in self.transfer_functions:
            if g.input == input_name and g.output == output:
                return g
        raise KeyError((input_name, output))


@dataclass
class ConditionAnalysis:
    """Everything the report says about one condition; ``omitted`` explains missing sets."""

    aircraft: str
    key: str
    condition: str
    families: dict[str, FamilyAnalysis]
    omitted: dict[str, str]

    def all_checks_pass(self) -> bool:
        """True when every consistency check of every transfer function passed."""
        return all(c.passed for fam in self.families.values() for cs in fam.checks.values()
                   for c in cs)


def analyze_family(family: str, condition: Any) -> FamilyAnalysis:
    """Build and analyse one family of a condition (SmallpertError if it lacks the data).

    Examples
    --------
    >>> from analysis.aircraft import load_aircraft
    >>> fam = analyze_family("lateral", load_aircraft("f104a").condition())
    >>> fam.modes.names(), len(fam.transfer_functions)
    (('roll', 'dutch roll', 'spiral'), 10)
    """
    build = longitudinal_system if family == "longitudinal" else lateral_system
    model, extended = build(condition), build(condition, extended=True)
    modes = identify_modes(model.M, model.A, model.states, model.airspeed)
    extended_modes = identify_modes(extended.M, extended.A, extended.states, extended.airspeed)
    result = FamilyAnalysis(family, model, extended, modes, extended_modes,
                            choose_horizons(modes))
    outputs = list(model.outputs) + [s for s in extended.states if s not in model.outputs
                                     and s in ("psi", "h")]
    for input_name in model.inputs:
        for output in outputs:
            source = result.model_for(output)
            g = transfer_function(source, input_name, output)
            result.transfer_functions.append(g)
            result.checks[(input_name, output)] = check_transfer_function(source, g)
    return result


def analyze_condition(aircraft: Any, condition: Any) -> ConditionAnalysis:
    """Analyse every family the condition has data for.

    Examples
    --------
    >>> from analysis.aircraft import load_aircraft
    >>> a = load_aircraft("f104a")
    >>> analyze_condition(a, a.condition("M0.8")).omitted["longitudinal"][:34]
    'no longitudinal data in f104a.toml'
    """
    key = Path(getattr(aircraft, "path", "") or "").stem
    families, omitted = {}, {}
    for family in ("longitudinal", "lateral"):
        if getattr(condition, f"has_{family}"):
            families[family] = analyze_family(family, condition)
        else:
            omitted[family] = (f"no {family} data in {Path(aircraft.path).name} for "
                               f"condition {condition.name!r}; {family} modes and transfer "
                               "functions are not computed")
    return ConditionAnalysis(aircraft.name, key, condition.name, families, omitted)


def published_comparison(analysis: ConditionAnalysis) -> list[dict[str, Any]]:
    """Rows (mode, quantity, computed, published, trust) for the condition, if published.

    Examples
    --------
    >>> from analysis.aircraft import load_aircraft
    >>> a = load_aircraft("f104a")
    >>> row = published_comparison(analyze_condition(a, a.condition()))[0]
    >>> row["mode"], row["published"], round(row["computed"], 3)
    ('roll', 1.86, 1.86)
    """
    table = PUBLISHED.get((analysis.key, analysis.condition), {})
    rows = []
    for (mode_name, quantity), (value, trust) in table.items():
        mode = next((m for fam in analysis.families.values() for m in fam.modes
                     if m.name == mode_name), None)
        if mode is None:
            continue
        computed = {"zeta": mode.damping_ratio, "omega": mode.natural_frequency,
                    "1/T": None if mode.time_constant is None else 1.0 / mode.time_constant}
        rows.append({"mode": mode_name, "quantity": quantity, "computed": computed[quantity],
                     "published": value, "trust": trust})
    return rows


def divergence_statement(analysis: ConditionAnalysis) -> str:
    """One sentence on stability, built from the mode statuses (never assumed).

    Examples
    --------
    >>> from analysis.aircraft import load_aircraft
    >>> a = load_aircraft("f104a")
    >>> divergence_statement(analyze_condition(a, a.condition()))[:40]
    'The bare F-104A Starfighter is not fully'
    """
    divergent = [(display_name(m.name), m.time_to_double) for fam in analysis.families.values()
                 for m in fam.modes if m.status == "divergent"]
    computed = " and ".join(analysis.families) or "no"
    if not divergent:
        return (f"Every {computed} mode of the bare airframe is convergent at this condition"
                + (f" ({' and '.join(analysis.omitted)} not computed)." if analysis.omitted
                   else "."))
    parts = [f"the {name} (time to double {t:.3g} s)" for name, t in divergent]
    listed = parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]
    return (f"The bare {analysis.aircraft} is not fully stable at this condition: {listed} "
            f"{'is' if len(divergent) == 1 else 'are'} divergent.")


def display_name(mode_name: str) -> str:
    """Mode name for prose.

    Examples
    --------
    >>> display_name("dutch roll")
    'Dutch roll'
    """
    return mode_name.replace("dutch", "Dutch")


def summary_dict(analysis: ConditionAnalysis, figures: list[str]) -> dict:
    """Return the JSON summary (modes, horizons, transfer functions with checks, residues).

    Examples
    --------
    >>> from analysis.aircraft import load_aircraft
    >>> a = load_aircraft("f104a")
    >>> summary_dict(analyze_condition(a, a.condition()), [])["all_checks_pass"]
    True
    """
    families = {}
    for name, fam in analysis.families.items():
        seed = [(f, i, o) for f, i, o in SEED_CHANNELS + RATE_CHANNELS if f == name]
        families[name] = {
            "states": list(fam.model.states),
            "modes": fam.modes.to_json(),
            "extended_modes": fam.extended_modes.to_json(),
            "horizons": {"short": fam.horizons.short, "long": fam.horizons.long,
                         "short_modes": list(fam.horizons.short_modes),
                         "long_modes": list(fam.horizons.long_modes)},
            "transfer_functions": [
                g.to_dict() | {"checks": [c.to_dict() for c in fam.checks[(g.input, g.output)]]}
                for g in fam.transfer_functions],
            "residues": [_residue_dict(fam.tf(i, o)) for _, i, o in seed],
        }
    return {
        "aircraft": analysis.aircraft,
        "condition": analysis.condition,
        "stability": divergence_statement(analysis),
        "all_checks_pass": analysis.all_checks_pass(),
        "published_comparison": published_comparison(analysis),
        "published_note": TRUST_C_NOTE,
        "omitted": analysis.omitted,
        "figures": figures,
        **families,
    }


def _residue_dict(g: FactoredTransferFunction) -> dict:
    r, p, k = residue_of(g)
    return {"input": g.input, "output": g.output,
            "r": [[z.real, z.imag] for z in r], "p": [[z.real, z.imag] for z in p],
            "k": [float(x) for x in k]}


def write_text_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same directory.

    Examples
    --------
    >>> import tempfile
    >>> target = Path(tempfile.mkdtemp()) / "note.md"
    >>> write_text_atomic(target, "hello")
    >>> target.read_text()
    'hello'
    """
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as stream:
            stream.write(text)
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise


def write_report(analysis: ConditionAnalysis, directory: Path | str, *,
                 figures: bool = True) -> list[Path]:
    """Write figures, ``summary.json`` and ``report.md`` into ``directory``; return the paths.

    Examples
    --------
    >>> import tempfile
    >>> from analysis.aircraft import load_aircraft
    >>> a = load_aircraft("f104a")
    >>> out = tempfile.mkdtemp()
    >>> sorted(p.name for p in write_report(analyze_condition(a, a.condition()), out,
    ...                                     figures=False))
    ['report.md', 'summary.json']
    """
    from analysis.report_markdown import markdown_report

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    written = write_figures(analysis, directory) if figures else []
    names = [p.name for p in written]
    summary = summary_dict(analysis, names)
    json_path, markdown_path = directory / "summary.json", directory / "report.md"
    write_text_atomic(json_path, json.dumps(summary, indent=2) + "\n")
    write_text_atomic(markdown_path, markdown_report(analysis, summary))
    return written + [json_path, markdown_path]


def write_figures(analysis: ConditionAnalysis, directory: Path) -> list[Path]:
    """Write Figure 1 (two windows), the pole-zero map and the Bode plots (PNG and SVG).

    Examples
    --------
    >>> import tempfile
    >>> from analysis.aircraft import load_aircraft
    >>> a = load_aircraft("f104a")
    >>> paths = write_figures(analyze_condition(a, a.condition()), Path(tempfile.mkdtemp()))
    >>> len(paths)
    8
    """
    import matplotlib.pyplot as plt

    from analysis.plots import bode_figure, pole_zero_figure, save_figure, step_figure

    fams = analysis.families
    panels = [(fams[f].model_for(o), i, o, f) for f, i, o in SEED_CHANNELS if f in fams]
    horizons = {f: fam.horizons for f, fam in fams.items()}
    seed_tfs = [fams[f].tf(i, o) for f, i, o in SEED_CHANNELS if f in fams]
    groups = {f: [fams[f].tf(i, o) for g, i, o in SEED_CHANNELS + RATE_CHANNELS if g == f]
              for f in fams}
    written = []
    for stem, figure in (("figure1_steps_short", step_figure(panels, horizons, "short")),
                         ("figure1_steps_long", step_figure(panels, horizons, "long")),
                         ("pole_zero_map", pole_zero_figure(groups)),
                         ("bode", bode_figure(seed_tfs))):
        written += save_figure(figure, directory, stem)
        plt.close(figure)
    return written
