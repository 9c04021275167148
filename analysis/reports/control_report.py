"""``smallpert control``'s output: the JSON record and the report, with Figures 2-4.

:func:`build_report` designs and evaluates the loops (:mod:`smallpert.analysis.closed_loop`)
and assembles the JSON record; :func:`smallpert.analysis.reports.control_document.control_document`
turns it into the report document; :func:`write_report` writes the set as a whole through
:mod:`smallpert.analysis.output`, in Markdown, HTML or LaTeX. The method text is generated
from the design's own settings (:func:`method_text`), and every verdict from the numbers
printed beside it.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

from smallpert.analysis.closed_loop.channels import ACTUATOR_LAGS, CHANNELS
from smallpert.analysis.closed_loop.design import design_settings
from smallpert.analysis.closed_loop.evaluation import (
    DesignedLoop,
    Progress,
    design_loops,
    lateral_stabilization,
    loop_record,
    stabilization_statement,
)
from smallpert.analysis.closed_loop.requirements import ROLES, requirements_text
from smallpert.analysis.documents import Figure, Text
from smallpert.analysis.output import output_set
from smallpert.analysis.reports.control_document import (
    control_document,
    missed_items,
    skipped_text,
    summary_table,
)
from smallpert.analysis.reports.control_figures import closed_loop_figures
from smallpert.analysis.reports.writing import figure_names, terminal_table, write_document

__all__ = ["build_report", "method_text", "report_figures", "summary_lines", "write_report"]


def method_text() -> str:
    """The method paragraph, generated from the design's settings and requirements.

    Examples
    --------
    >>> "ISTSE" in method_text() and "20 % for" not in method_text()
    True
    """
    settings = design_settings()
    surfaces = ", ".join(f"{name} {lag:g} s" for name, lag in ACTUATOR_LAGS.items())
    sensors = sorted({(f.measured, f.sensor_lag) for c in CHANNELS for f in c.feedbacks})
    sensor_text = ", ".join(f"{name} {lag:g} s" for name, lag in sensors)
    steps = settings["steps"]
    return (
        "Loops: two-degree-of-freedom PID (derivative on the measurement with a "
        f"{settings['derivative_filter_s']:g} s filter, set-point weight b on the proportional "
        "term), PI on thrust and on loops commanding an inner loop, P for heading by bank; "
        f"first-order actuators ({surfaces}) and sensors ({sensor_text}); step disturbances "
        "at the plant input. Design, loop by loop from the inside out: the gains minimise the "
        f"{settings['criterion']} (steps: 1° or 1 ft/s command; "
        f"{math.degrees(steps['delta_e']):g}° or {steps['delta_T']:g} lbf disturbance) with "
        "the requirements below as penalties (margins weighted "
        f"{settings['margin_penalty'] / settings['performance_penalty']:g} times more), every "
        f"pole left of {settings['stability_barrier_per_s']:g} 1/s; Nelder–Mead (at most "
        f"{settings['max_iterations']} iterations, to {100 * settings['gain_tolerance']:g} % "
        f"of the gains and {settings['cost_tolerance']:g} of the cost) from the best of a "
        "fixed grid of classical "
        "PID starts, then, only if that misses a requirement, a seeded differential "
        f"evolution ({settings['global_generations']} generations) and a polish: deterministic. "
        f"The washed-out ({settings['washout_s']:g} s) yaw damper places the Dutch roll at "
        f"ζ = {settings['dutch_roll_damping']}. LQR: Bryson's-rule weights on plant, actuator "
        "and error-integral states. Margins are loop-at-a-time at each controller output, "
        "every gain-margin crossing confirmed by eigenvalues. Steady-state errors: final-value "
        "theorem on the closed loop and, as a check, the matrix exponential at the end of the "
        "response. " + requirements_text())


def summary_lines(report: Mapping[str, Any]) -> list[str]:
    """Return the per-loop table, the loops that miss a requirement and the skipped loops,
    as plain text for a terminal (the report's own table, :func:`summary_table`).

    Parameters
    ----------
    report : mapping
        The record of :func:`build_report`.
    """
    lines = terminal_table(summary_table(report))
    missed = missed_items(report)
    if missed:
        lines += ["", "Loops that miss a requirement, and why:", ""]
        lines += [f"- {item}" for item in missed]
    if skipped_text(report):
        lines += ["", skipped_text(report)]
    return lines


def report_figures(loops: Sequence[DesignedLoop]) -> list[Figure]:
    """Return Figures 2–4 of the loops as document figures.

    Parameters
    ----------
    loops : sequence of DesignedLoop
        The evaluated loops of :func:`build_report`.
    """
    return [Figure(figure, caption=Text(f"{title}."), name=name)
            for name, title, figure in closed_loop_figures(loops)]


def build_report(models: Mapping[str, Any], names: Sequence[str] | None, *,
                 aircraft: str, condition: str, skipped: Mapping[str, str] | None = None,
                 workers: int | None = None, progress: Progress | None = None
                 ) -> tuple[dict[str, Any], list[DesignedLoop]]:
    """Design and evaluate the loops; return the JSON-ready report and the loops.

    The report is strict JSON (no NaN or infinity: ``null`` where a value does not exist).

    Parameters
    ----------
    models : mapping of str to NamedSystem
        ``"longitudinal"`` and ``"lateral"`` (extended) plants; either may be missing.
    names : sequence of str or None
        Loops to design (None: all).
    aircraft, condition : str
        Names for the report's title.
    skipped : mapping of str to str, optional
        Loops left out, with the reason.
    workers : int, optional
        Number of processes (default one per available core).
    progress : callable, optional
        Called as ``progress(name, done, total, seconds)`` when each loop is finished.

    Examples
    --------
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> from smallpert.analysis.linear.statespace import longitudinal_statespace
    >>> models = {"longitudinal": longitudinal_statespace(load_aircraft("f104a").condition("FC1"))}
    >>> report, loops = build_report(models, ["theta_elevator"], aircraft="F-104A",
    ...                              condition="FC1")
    >>> report["loops"]["theta_elevator"]["steady_state_error_command"] == 0.0
    True
    """
    loops = design_loops(models, names, workers=workers, progress=progress)
    records = {loop.name: loop_record(loop) for loop in loops}
    report: dict[str, Any] = {
        "aircraft": aircraft, "condition": condition, "method": method_text(),
        "requirements": {role: {k: (v if not isinstance(v, float) or math.isfinite(v)
                                    else None) for k, v in asdict(r).items()}
                         for role, r in ROLES.items()},
        "design_settings": design_settings(), "loops": records,
        "skipped": dict(skipped or {}),
    }
    roll = next((candidate for candidate in loops if candidate.name == "roll_hold"), None)
    if roll is not None and roll.design is not None:
        rows = lateral_stabilization(models["lateral"], roll.design)
        report["stabilization"] = rows
        report["stabilization_statement"] = stabilization_statement(rows)
    json.dumps(report, allow_nan=False)  # the contract: strict JSON, checked where it leaves
    return report, loops


def write_report(report: dict[str, Any], loops: Sequence[DesignedLoop],
                 out_dir: Path | str, fmt: str = "md") -> list[Path]:
    """Replace ``out_dir`` with the report, control.json and the three figures, as a whole.

    Parameters
    ----------
    report : dict
        The record of :func:`build_report`; its ``figures`` entry is set to the names of
        the figure files.
    loops : sequence of DesignedLoop
        The loops of :func:`build_report`, for the figures.
    out_dir : path
        The output directory, replaced as a whole.
    fmt : {"md", "html", "tex"}
        The report's format: ``control.md``, ``control.html`` or ``control.tex``
        (landscape pages: the loop table is wide).

    Parameters
    ----------
    report : dict
        The JSON-ready report of :func:`build_report`.
    loops : sequence of DesignedLoop
        The loops it was built from (for the figures).
    out_dir : str or Path
        The output directory, replaced as a whole.

    Examples
    --------
    >>> import tempfile
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> from smallpert.analysis.linear.statespace import longitudinal_statespace
    >>> models = {"longitudinal": longitudinal_statespace(load_aircraft("f104a").condition("FC1"))}
    >>> report, loops = build_report(models, ["theta_elevator"], aircraft="F-104A",
    ...                              condition="FC1")
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = write_report(report, loops, Path(d) / "control")
    ...     sorted(p.name for p in (Path(d) / "control").iterdir())[1:3]
    ['control.json', 'control.md']
    """
    figures = report_figures(loops)
    document = control_document(report, figures)
    report["figures"] = figure_names(document)
    with output_set(out_dir, command="smallpert control") as out:
        written = write_document(out, "control", document, fmt, landscape=True)
        written.append(out.write_text("control.json",
                                      json.dumps(report, indent=2, allow_nan=False) + "\n"))
    return written
