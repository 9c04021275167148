"""``smallpert derive``: regenerate generated/ from the symbolic derivation, or check it."""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "derive",
        help="regenerate generated/ from the symbolic derivation (sympy)",
        description="Derive the small-perturbation equations and write generated/.",
    )
    parser.add_argument(
        "--check",
        action="store_true",
        help="write nothing; exit 1 with a unified diff if generated/ is not current",
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from derivation.derive import main as derive_main

    return derive_main(check=args.check)
