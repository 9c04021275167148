"""``smallpert control``: design the closed loops, evaluate them, write the report."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from smallpert.analysis.commands import add_aircraft_arguments, selected_condition
from smallpert.analysis.commands.flags import try_writing_in
from smallpert.analysis.reports.formats import REPORT_FORMATS, add_format_argument

__all__ = ["register", "run"]


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``smallpert control`` parser to ``subparsers``, with :func:`run` as its handler.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The sub-command parsers of the ``smallpert`` program.
    """
    parser = subparsers.add_parser(
        "control",
        help="design and evaluate closed loops (PID, yaw damper, LQR) on the linear models",
        description="Design the student report's six single loops (with, beside the two "
                    "that no single PID can make meet the requirements, the structure that "
                    "can), the pitch/speed/roll/heading autopilot loops and MIMO LQR; print a "
                    "table or write the report (Markdown, HTML or LaTeX; JSON; Figures 2-4). "
                    "Progress goes to standard error when it is a terminal.",
    )
    add_aircraft_arguments(parser)
    parser.add_argument("--channel", metavar="NAME", action="append", default=None,
                        help="loop to design (repeatable; default: all available)")
    parser.add_argument("--out", metavar="DIR", default=None,
                        help="write the report (control.md, .html or .tex), control.json "
                             "and the figures into DIR")
    add_format_argument(parser)
    parser.add_argument("--json", action="store_true",
                        help="print the JSON report on standard output")
    parser.add_argument("--quiet", action="store_true",
                        help="no progress lines on standard error")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``smallpert control``; return the exit status.

    Parameters
    ----------
    args : argparse.Namespace
        The arguments parsed by the parser that :func:`register` adds.
    """
    from smallpert.analysis.closed_loop.evaluation import LOOP_NAMES, loop_family, loop_inputs
    from smallpert.analysis.closed_loop.system import from_linear_model
    from smallpert.analysis.errors import SmallpertError
    from smallpert.analysis.linear.statespace import lateral_model, longitudinal_model
    from smallpert.analysis.output import check_output_directory
    from smallpert.analysis.reports.control_report import build_report, summary_lines, write_report

    # every argument is checked before the aircraft is read and the loops designed
    if args.channel:
        unknown = [n for n in args.channel if n not in LOOP_NAMES]
        if unknown:
            raise SmallpertError(f"--channel {unknown[0]!r} unknown; expected one of "
                                 f"{', '.join(LOOP_NAMES)}")
    if args.out:
        check_output_directory(args.out)
        try_writing_in(args.out, "--out")
    aircraft, condition = selected_condition(args)
    source = aircraft.path.name if aircraft.path else aircraft.name
    where = f"{source}: condition {condition.name!r}"
    available = {"longitudinal": condition.has_longitudinal, "lateral": condition.has_lateral}
    names = list(dict.fromkeys(args.channel or LOOP_NAMES))
    missing = [n for n in names if not available[loop_family(n)]]
    if missing and args.channel:
        raise SmallpertError(f"{where}: no {loop_family(missing[0])} data, so loop "
                             f"{missing[0]!r} cannot be designed")
    skipped = {n: f"no {loop_family(n)} data" for n in missing}
    names = [n for n in names if n not in missing]
    for name in names:
        # a loop needs the control derivatives of every input it drives
        lacking = [u for u in loop_inputs(name) if condition.missing_input(u)]
        if lacking and args.channel:
            raise SmallpertError(f"{condition.missing_input(lacking[0])}: loop {name!r} "
                                 f"drives {lacking[0]}")
        if lacking:
            skipped[name] = f"drives {', '.join(lacking)}, which the condition does not give"
    names = [n for n in names if n not in skipped]
    if not names:
        raise SmallpertError(f"{where}: no loop can be designed ("
                             + "; ".join(f"{k}: {v}" for k, v in skipped.items()) + ")")
    models = {}
    if available["longitudinal"]:
        models["longitudinal"] = from_linear_model(longitudinal_model(condition))
    if available["lateral"]:
        models["lateral"] = from_linear_model(lateral_model(condition, extended=True))

    show = not args.quiet and sys.stderr.isatty()

    def progress(name: str, done: int, total: int, seconds: float) -> None:
        if show:
            print(f"smallpert control: [{done}/{total}] {name} ({seconds:.1f} s)",
                  file=sys.stderr, flush=True)

    report, loops = build_report(models, names, aircraft=aircraft.name,
                                 condition=condition.name, progress=progress,
                                 skipped=skipped)
    if args.out:
        try:
            write_report(report, loops, args.out, args.format)
        except OSError as error:
            raise SmallpertError(f"--out {args.out}: cannot write the report: "
                                 f"{error.strerror or error}") from None
    if args.json:
        json.dump(report, sys.stdout, indent=2, allow_nan=False)
        sys.stdout.write("\n")
        return 0
    from smallpert.analysis.reports.numbers import true_minus

    print(f"# Closed-loop control: {report['aircraft']} {report['condition']}\n")
    print(true_minus(report["method"] + "\n"))
    print(true_minus("\n".join(summary_lines(report))))
    if report.get("stabilization_statement"):
        print(true_minus("\n" + report["stabilization_statement"]))
    if args.out:
        main = f"control{REPORT_FORMATS[args.format]}"
        print(f"\nwrote {Path(args.out) / main}, control.json and "
              f"{len(report['figures']) // 2} figures (PNG and SVG)")
    return 0
