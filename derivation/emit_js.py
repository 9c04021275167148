"""Emit each form as a JavaScript object ``SMALLPERT.<form>`` with ``matrices(p)``.

For the interactive explorer (:mod:`smallpert.analysis.explore`), which computes in the
browser: ``matrices(p)`` returns ``{M, A, B}`` of M·ẋ = A·x + B·u as arrays of rows, and
``outputMatrix(p)`` returns C of y = C·x, for ``p`` an object whose keys are the form's
parameters (the same names as the Python ``PARAMETERS``). The expressions are printed by
sympy's JavaScript printer from the same common-subexpression-eliminated expressions as the
numpy code; M is left for the caller to solve numerically, never inverted here.
"""

from __future__ import annotations

import json

import sympy as sp

from smallpert.derivation.codegen import banner, eliminate_common, jscode, nonzero_entries
from smallpert.derivation.forms import Form

INDENT = "  "


def _zeros(label: str, rows: int, cols: int) -> str:
    row = "[" + ", ".join(["0"] * cols) + "]"
    return f"{INDENT * 2}const {label} = [" + ", ".join([row] * rows) + "];"


def _body(blocks: list[tuple[str, sp.Matrix]], used: tuple[str, ...]) -> list[str]:
    """Straight-line JavaScript filling the named matrices from the parameters ``used``."""
    entries = [(label, i, j, e) for label, m in blocks for i, j, e in nonzero_entries(m)]
    replacements, reduced = eliminate_common([e for *_, e in entries])
    lines = [f"{INDENT * 2}const {p} = p.{p};" for p in used]
    lines += [f"{INDENT * 2}const {jscode(e, assign_to=t)}" for t, e in replacements]
    lines += [_zeros(label, m.rows, m.cols) for label, m in blocks]
    lines += [f"{INDENT * 2}{label}[{i}][{j}] = {jscode(e)};"
              for (label, i, j, _), e in zip(entries, reduced)]
    return lines


def js_module(form: Form) -> str:
    """The text of ``generated/js/<form.name>.js``."""
    matrices = _body([("M", form.M), ("A", form.A), ("B", form.B)], form.parameters)
    used = tuple(p for p in form.parameters if sp.Symbol(p, real=True) in form.C.free_symbols)
    output = _body([("C", form.C)], used)
    names = {"title": form.title, "states": list(form.states), "inputs": list(form.inputs),
             "outputs": list(form.outputs), "parameters": list(form.parameters)}
    fields = "".join(f"{INDENT}{key}: {json.dumps(value, ensure_ascii=False)},\n"
                     for key, value in names.items())
    return (
        f"// {form.title}: M·ẋ = A·x + B·u, y = C·x (units ft, slug, s, lbf, rad).\n"
        + banner("smallpert.derivation.emit_js", comment="//")
        + "var SMALLPERT = typeof SMALLPERT === \"undefined\" ? {} : SMALLPERT;\n"
        + f"SMALLPERT.{form.name} = {{\n{fields}"
        + f"{INDENT}matrices(p) {{\n" + "\n".join(matrices)
        + f"\n{INDENT * 2}return {{ M, A, B }};\n{INDENT}}},\n"
        + f"{INDENT}outputMatrix(p) {{\n" + "\n".join(output)
        + f"\n{INDENT * 2}return C;\n{INDENT}}},\n}};\n"
    )
