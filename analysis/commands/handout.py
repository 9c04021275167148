"""``smallpert handout``: a teaching handout of one condition, and its answers file."""

from __future__ import annotations

import argparse
import re

from smallpert.analysis.commands import (
    add_aircraft_arguments,
    add_cache_argument,
    add_rating_arguments,
    rating_request,
    selected_condition,
)

__all__ = ["FORMAT_NAMES", "MAX_VARIANTS", "checked_count", "checked_date", "checked_format",
           "register", "run"]

FORMAT_NAMES = ("html", "tex", "md")
#: Most variants one run writes (a class; each variant takes the time of a handout).
MAX_VARIANTS = 200


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``smallpert handout`` parser to ``subparsers``, with :func:`run` as its handler.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The sub-command parsers of the ``smallpert`` program.
    """
    parser = subparsers.add_parser(
        "handout",
        help="teaching handout of a condition: derivation, data, numbers, figures, exercises",
        description="Write a handout an instructor can give a class: the equations from "
                    "the derivation with their assumptions, the aircraft data with sources "
                    "and trust marks, the numeric M, A, B, factored transfer functions, "
                    "the modes beside the published values, open- and closed-loop and "
                    "nonlinear figures, and exercises, with the answers in a separate "
                    "file. HTML is one self-contained page (MathML, inline SVG); LaTeX "
                    "compiles with pdflatex; Markdown has $...$ math for GitHub and Jupyter.",
    )
    add_aircraft_arguments(parser, default="f104a")
    add_rating_arguments(parser)
    parser.add_argument("--format", metavar="FORMAT", default="html",
                        help="html (default), tex or md")
    parser.add_argument("--out", metavar="DIR", default="smallpert-handout",
                        help="output directory (default: ./smallpert-handout)")
    parser.add_argument("--date", metavar="YYYY-MM-DD", default=None,
                        help="date printed under the title (default: none, so that the same "
                             "inputs give the same bytes)")
    parser.add_argument("--variants", metavar="N", default=None,
                        help="write N variants instead, each with its own derivatives (the "
                             "condition's, each × (1 + δ), |δ| ≤ 10 %%, kept only if every "
                             "exercise stays meaningful) and answers, in DIR/variant-NN/, and "
                             "an instructor sheet with every variant's answers")
    parser.add_argument("--seed", metavar="S", default="0",
                        help="seed of the variants' draws (default 0): the same seed gives "
                             "the same files")
    parser.add_argument("--roster", metavar="FILE.csv", default=None,
                        help="name the variants after the students of a CSV file's 'name' "
                             "column (one variant each, unless --variants says how many)")
    add_cache_argument(parser)
    parser.set_defaults(func=run)


def checked_format(value: str) -> str:
    """Return ``value`` if it names a format; SmallpertError naming the choices otherwise.

    Parameters
    ----------
    value : str
        The ``--format`` value.

    Examples
    --------
    >>> checked_format("tex")
    'tex'
    """
    from smallpert.analysis.errors import SmallpertError, printable

    if value not in FORMAT_NAMES:
        raise SmallpertError(f"--format {printable(value)!r}: expected one of "
                             f"{', '.join(FORMAT_NAMES)}")
    return value


def checked_count(option: str, value: str | None, minimum: int,
                  maximum: int | None = None) -> int | None:
    """Return ``value`` as an integer within [minimum, maximum] (None stays None).

    Parameters
    ----------
    option : str
        The option's name, for the message.
    value : str or None
        The option's text, or None when it is not given.
    minimum : int
        The smallest number allowed.
    maximum : int, optional
        The largest number allowed (None: no upper bound).

    Examples
    --------
    >>> checked_count("--variants", "12", 1, MAX_VARIANTS)
    12
    """
    from smallpert.analysis.errors import SmallpertError, printable

    if value is None:
        return None
    expected = (f"between {minimum} and {maximum}" if maximum is not None
                else f"from {minimum}")
    try:
        number = int(value, 10)
        if number < minimum or (maximum is not None and number > maximum):
            raise ValueError
    except ValueError:
        raise SmallpertError(f"{option} {printable(value)!r}: expected a whole number "
                             f"{expected}") from None
    return number


def checked_date(value: str | None) -> str | None:
    """Return a valid ``YYYY-MM-DD`` date (or None); SmallpertError otherwise.

    Parameters
    ----------
    value : str or None
        The ``--date`` value (None: not given).

    Examples
    --------
    >>> checked_date("2026-03-02"), checked_date(None)
    ('2026-03-02', None)
    """
    import datetime

    from smallpert.analysis.errors import SmallpertError, printable

    if value is None:
        return None
    try:
        if not re.fullmatch(r"\d{4}-\d{2}-\d{2}", value):
            raise ValueError
        datetime.date.fromisoformat(value)
    except ValueError:
        raise SmallpertError(f"--date {printable(value)!r}: expected a calendar date "
                             "YYYY-MM-DD, e.g. 2026-03-02") from None
    return value


def run(args: argparse.Namespace) -> int:
    """Run ``smallpert handout``; return the exit status.

    Parameters
    ----------
    args : argparse.Namespace
        The arguments parsed by the parser that :func:`register` adds.
    """
    import sys

    from smallpert.analysis.documents.figure_cache import FigureMemory, figure_cache
    from smallpert.analysis.documents.figure_farm import FigureFarm
    from smallpert.analysis.handout import HandoutContext, write_handout
    from smallpert.analysis.handout.build import FIGURE_FORMATS
    from smallpert.analysis.output import check_output_directory

    fmt = checked_format(args.format)
    date = checked_date(args.date)
    count = checked_count("--variants", args.variants, 1, MAX_VARIANTS)
    seed = checked_count("--seed", args.seed, 0)
    if count is not None or args.roster is not None:
        if date is not None:
            from smallpert.analysis.errors import SmallpertError

            raise SmallpertError("--date: not with --variants or --roster (the variants are "
                                 "undated, so that a seed gives the same bytes)")
        return _run_variants(args, fmt, count, seed or 0)
    check_output_directory(args.out)
    aircraft, condition = selected_condition(args)
    context = HandoutContext.for_condition(aircraft, condition, date,
                                           rating_request(args, condition))
    with FigureFarm(FIGURE_FORMATS[fmt]) as farm:  # figures drawn in child processes
        cache = figure_cache(context.cache_inputs(), enabled=not args.no_cache, farm=farm)
        context.figure_cache = cache if cache is not None else FigureMemory(farm)
        for reason in context.analysis.omitted.values():
            print(f"smallpert handout: {reason}", file=sys.stderr)
        for path in write_handout(context, args.out, fmt):
            print(f"wrote {path}")
    if cache is not None:
        print(cache.summary())
    return 0


def _run_variants(args: argparse.Namespace, fmt: str, count: int | None, seed: int) -> int:
    from smallpert.analysis.errors import SmallpertError
    from smallpert.analysis.handout.variants import read_roster, variants, write_variants
    from smallpert.analysis.output import check_output_directory

    students = read_roster(args.roster) if args.roster is not None else None
    if students is not None and count is not None and count != len(students):
        raise SmallpertError(f"--variants {count}: the roster {args.roster} names "
                             f"{len(students)} students: expected the same number, or no "
                             "--variants")
    count = len(students) if students is not None else count
    if count is None or count > MAX_VARIANTS:
        raise SmallpertError(f"--roster {args.roster}: expected at most {MAX_VARIANTS} students")
    check_output_directory(args.out)
    aircraft, condition = selected_condition(args)
    made = variants(aircraft, condition, count, seed, students, rating_request(args, condition))
    for path in write_variants(made, args.out, fmt, condition.name):
        print(f"wrote {path}")
    return 0
