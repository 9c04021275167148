"""``smallpert analyze``: figures, a report (Markdown, HTML or LaTeX) and a JSON summary."""

from __future__ import annotations

import argparse

from smallpert.analysis.commands import (
    add_aircraft_arguments,
    add_cache_argument,
    add_rating_arguments,
    add_states_argument,
    rating_request,
    selected_condition,
)
from smallpert.analysis.reports.formats import REPORT_FORMATS, add_format_argument

__all__ = ["register", "run"]


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``smallpert analyze`` parser to ``subparsers``, with :func:`run` as its handler.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The sub-command parsers of the ``smallpert`` program.
    """
    parser = subparsers.add_parser(
        "analyze",
        help="linear analysis report of a condition (default: the built-in F-104A, FC1)",
        description="Modes, factored transfer functions with consistency checks, residues, "
                    "step responses, pole-zero map and Bode plots, written into DIR.",
    )
    add_aircraft_arguments(parser, default="f104a")
    add_rating_arguments(parser)
    add_states_argument(parser)
    parser.add_argument("--out", metavar="DIR", default="smallpert-report",
                        help="output directory (default: ./smallpert-report)")
    parser.add_argument("--no-figures", action="store_true",
                        help="write only the report and summary.json")
    add_cache_argument(parser)
    add_format_argument(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``smallpert analyze``; return the exit status.

    Parameters
    ----------
    args : argparse.Namespace
        The arguments parsed by the parser that :func:`register` adds.
    """
    import contextlib
    import sys

    from smallpert.analysis.flying_qualities.condition import rating_or_reason
    from smallpert.analysis.linear.condition import analyze_condition, divergence_statement
    from smallpert.analysis.output import check_output_directory
    from smallpert.analysis.reports.linear_report import write_report

    check_output_directory(args.out)
    aircraft, condition = selected_condition(args)
    request = rating_request(args, condition)
    analysis = analyze_condition(condition, states=args.states)
    rating, unrated = rating_or_reason(condition, **request)
    for reason in analysis.omitted.values():
        print(f"smallpert analyze: {reason}", file=sys.stderr)
    cache = figures = None
    farm = contextlib.nullcontext()
    if not args.no_figures:
        from smallpert.analysis.documents.figure_cache import FigureMemory, figure_cache
        from smallpert.analysis.documents.figure_farm import FigureFarm
        from smallpert.analysis.reports.writing import figure_formats

        farm = FigureFarm(figure_formats(args.format))
        cache = figure_cache(("smallpert analyze", analysis), enabled=not args.no_cache,
                             farm=farm)
        figures = cache if cache is not None else FigureMemory(farm)
    with farm:  # the figures drawn in child processes while the report is written
        written = write_report(analysis, args.out, figures=not args.no_figures,
                               rating=rating, unrated=unrated, fmt=args.format,
                               cache=figures)
    print(f"{aircraft.name}, condition {condition.name}: {divergence_statement(analysis)}")
    for path in written:
        print(f"wrote {path}")
    if cache is not None:
        print(cache.summary())
    if not analysis.all_checks_pass():
        print("smallpert analyze: some consistency checks failed; see "
              f"report{REPORT_FORMATS[args.format]}", file=sys.stderr)
        return 1
    return 0
