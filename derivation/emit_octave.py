"""Emit each form as a MATLAB/Octave function ``[M, A, B] = <form>_matrices(p)``.

For users coming from MATLAB: ``p`` is a struct whose fields are the form's parameters
(the same names as the Python ``PARAMETERS``); the expressions are printed by sympy's
Octave printer from the same common-subexpression-eliminated expressions as the numpy code.
"""

from __future__ import annotations

from smallpert.derivation.codegen import banner, eliminate_common, nonzero_entries, octave_code
from smallpert.derivation.forms import Form

INDENT = "  "


def octave_function(form: Form) -> str:
    """The text of ``generated/octave/<form.name>_matrices.m``."""
    blocks = [("M", form.M), ("A", form.A), ("B", form.B)]
    entries = [(label, i, j, e) for label, m in blocks for i, j, e in nonzero_entries(m)]
    replacements, reduced = eliminate_common([e for *_, e in entries])
    n, k = len(form.states), len(form.inputs)
    lines = [f"{INDENT}{p} = p.{p};" for p in form.parameters]
    lines += [f"{INDENT}{octave_code(e, assign_to=t)}" for t, e in replacements]
    lines += [f"{INDENT}M = zeros({n}, {n});", f"{INDENT}A = zeros({n}, {n});",
              f"{INDENT}B = zeros({n}, {k});"]
    lines += [f"{INDENT}{label}({i + 1}, {j + 1}) = {octave_code(e)};"
              for (label, i, j, _), e in zip(entries, reduced)]
    name = f"{form.name}_matrices"
    return (
        f"function [M, A, B] = {name}(p)\n"
        f"% {name.upper()} {form.title}.\n"
        f"%   [M, A, B] = {name}(p) returns M*xdot = A*x + B*u.\n"
        f"%   States: {', '.join(form.states)}. Inputs: {', '.join(form.inputs)}.\n"
        f"%   p has the fields {', '.join(form.parameters)}\n"
        f"%   (units ft, slug, s, lbf, rad; see the Python module generated.{form.name}).\n"
        + banner("smallpert.derivation.emit_octave", comment="%")
        + "\n".join(lines) + "\nend\n"
    )
