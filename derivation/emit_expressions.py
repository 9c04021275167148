"""Emit ``generated/expressions.py``: every entry of M, A and B as text, for checking by hand.

``smallpert verify`` compares a hand derivation with the derived equations symbolically; to
answer in well under two seconds it reads the derived entries from this module (parsed with
the same whitelisted expression grammar as the hand file) instead of deriving them again.
The text is sympy's ``str`` form: numbers, parameter names, ``+ - * / **``, parentheses and
``sin cos tan sqrt``.
"""

from __future__ import annotations

from collections.abc import Mapping

import sympy as sp

from smallpert.derivation.codegen import banner, sstr
from smallpert.derivation.forms import Form

INDENT = "    "


def _matrix(matrix: sp.Matrix) -> str:
    rows = ", ".join("(" + ", ".join(repr(sstr(matrix[i, j])) for j in range(matrix.cols))
                     + ("," if matrix.cols == 1 else "") + ")" for i in range(matrix.rows))
    return "(" + rows + ("," if matrix.rows == 1 else "") + ")"


def form_entry(form: Form) -> str:
    """The entry of one form in ``FORMS``, as :func:`expressions_module` prints it.

    Parameters
    ----------
    form : Form
        The form to print.
    """
    return (f"{INDENT}{form.name!r}: {{\n"
            f"{INDENT * 2}'states': {form.states!r},\n"
            f"{INDENT * 2}'inputs': {form.inputs!r},\n"
            f"{INDENT * 2}'parameters': {form.parameters!r},\n"
            f"{INDENT * 2}'M': {_matrix(form.M)},\n"
            f"{INDENT * 2}'A': {_matrix(form.A)},\n"
            f"{INDENT * 2}'B': {_matrix(form.B)},\n"
            f"{INDENT}}},\n")


def expressions_module(forms: tuple[Form, ...], entries: Mapping[str, str]) -> str:
    """The text of ``generated/expressions.py``, assembled from its printed pieces.

    Parameters
    ----------
    forms : tuple of Form
        Every emitted form, in order.
    entries : mapping
        The text of :func:`form_entry` by form name (printed in whichever process derived
        the form).
    """
    return f'''"""The derived M, A, B of every form as text (sympy ``str``), entry by entry.

For ``smallpert verify``: parse with the verifier's whitelisted grammar, never with eval.
"""
{banner("smallpert.derivation.emit_expressions")}
FORMS: dict[str, dict[str, tuple]] = {{
{"".join(entries[f.name] for f in forms)}}}
'''
