"""Emit a form as a numpy module: ``matrices(**parameters) -> (M, A, B)``.

The emitted function is straight-line code after common-subexpression elimination and
broadcasts: every parameter may be an array of one common shape, for sweeps over flight
conditions or uncertain derivatives, and M, A, B then have shape ``(..., n, n)``.
"""

from __future__ import annotations

import sympy as sp

from smallpert.derivation.codegen import NumPyPrinter, banner, eliminate_common, nonzero_entries
from smallpert.derivation.forms import Form
from smallpert.derivation.names import quantity

INDENT = "    "


def _quantity_table(names: tuple[str, ...], attribute: str) -> str:
    rows = []
    for name in names:
        q = quantity(name)
        rows.append(f"{INDENT}{name!r}: {getattr(q, attribute)!r},")
    return "\n".join(rows)


def numpy_module(form: Form) -> str:
    """The text of ``generated/<form.name>.py``."""
    printer = NumPyPrinter({"fully_qualified_modules": True})
    blocks = [("M", form.M), ("A", form.A), ("B", form.B)]
    entries = [(label, i, j, e) for label, m in blocks for i, j, e in nonzero_entries(m)]
    replacements, reduced = eliminate_common([e for *_, e in entries])

    names = tuple(dict.fromkeys(form.outputs + form.inputs + form.parameters))
    n, k = len(form.states), len(form.inputs)
    arguments = ", ".join(form.parameters)
    shapes = ", ".join(f"numpy.shape({p})" for p in form.parameters)
    body = [f"{INDENT}shape = numpy.broadcast_shapes({shapes})"]
    body += [f"{INDENT}{t} = {printer.doprint(e)}" for t, e in replacements]
    body += [f"{INDENT}M = numpy.zeros(shape + ({n}, {n}))",
             f"{INDENT}A = numpy.zeros(shape + ({n}, {n}))",
             f"{INDENT}B = numpy.zeros(shape + ({n}, {k}))"]
    body += [f"{INDENT}{label}[..., {i}, {j}] = {printer.doprint(e)}"
             for (label, i, j, _), e in zip(entries, reduced)]
    body.append(f"{INDENT}return M, A, B")

    return f'''"""{form.title}.

Implicit form M·ẋ = A·x + B·u, states {", ".join(form.states)}; inputs {", ".join(form.inputs)}.
Units: ft, slug, s, lbf, rad; derivatives mass-normalised (see UNITS and DESCRIPTIONS).
"""
{banner("smallpert.derivation.forms")}
import numpy

STATES = {form.states!r}
INPUTS = {form.inputs!r}
OUTPUTS = {form.outputs!r}
PARAMETERS = {form.parameters!r}

UNITS = {{
{_quantity_table(names, "unit")}
}}

DESCRIPTIONS = {{
{_quantity_table(names, "description")}
}}


def matrices(*, {arguments}):
    """Return (M, A, B) of M·ẋ = A·x + B·u for the given parameters (see PARAMETERS).

    Every argument may be a float or an array; arrays broadcast to one shape S and the
    matrices then have shape S + (n, n) and S + (n, m).
    """
{chr(10).join(body)}


{_output_function(form, printer)}'''


def _output_function(form: Form, printer: NumPyPrinter) -> str:
    """``output_matrix(**parameters) -> C`` of y = C·x (the states, then derived outputs)."""
    used = tuple(p for p in form.parameters if sp.Symbol(p, real=True) in form.C.free_symbols)
    replacements, reduced = eliminate_common([e for *_, e in nonzero_entries(form.C)])
    body = [f"{INDENT}{p} = parameters[{p!r}]" for p in used]
    shapes = ", ".join(f"numpy.shape({p})" for p in used)
    body.append(f"{INDENT}shape = numpy.broadcast_shapes({shapes})")
    body += [f"{INDENT}{t} = {printer.doprint(e)}" for t, e in replacements]
    body.append(f"{INDENT}C = numpy.zeros(shape + ({form.C.rows}, {form.C.cols}))")
    body += [f"{INDENT}C[..., {i}, {j}] = {printer.doprint(e)}"
             for (i, j, _), e in zip(nonzero_entries(form.C), reduced)]
    body.append(f"{INDENT}return C")
    doc = (f'{INDENT}"""Return C of y = C·x for OUTPUTS (exact linearisations about the '
           f"reference).\n\n{INDENT}Takes the same keyword arguments as :func:`matrices` (extra "
           f'ones are ignored).\n{INDENT}"""\n')
    return "def output_matrix(**parameters):\n" + doc + "\n".join(body) + "\n"


def priming_module(prime: sp.Matrix, unprime: sp.Matrix) -> str:
    """The text of ``generated/priming.py`` from the derived priming relations."""
    printer = NumPyPrinter({"fully_qualified_modules": True})

    def function(name: str, doc: str, args: str, exprs: sp.Matrix) -> str:
        replacements, reduced = eliminate_common(list(exprs))
        lines = [f"{INDENT}{t} = {printer.doprint(e)}" for t, e in replacements]
        lines.append(f"{INDENT}return ({printer.doprint(reduced[0])}, "
                     f"{printer.doprint(reduced[1])})")
        return f'def {name}({args}):\n{INDENT}"""{doc}"""\n' + "\n".join(lines) + "\n"

    functions = (function("prime", "Return (L', N') from unprimed (L, N) and body-axis inertias.",
                          "Ix, Iz, Ixz, L, N", prime)
                 + "\n\n" + function("unprime", "Return unprimed (L, N) from primed (L', N') and "
                                     "body-axis inertias.", "Ix, Iz, Ixz, L_primed, N_primed",
                                     unprime))
    # Plain arithmetic: the module imports numpy only if the printed code calls it.
    imports = "\nimport numpy\n" if "numpy." in functions else ""
    return f'''"""Primed lateral derivatives (CR-2144), from solving the roll-yaw inertia coupling.

L' = (L + (Ixz/Ix)·N)·G and N' = (N + (Ixz/Iz)·L)·G with G = 1/(1 − Ixz²/(Ix·Iz)), for
L = (1/Ix)·∂L/∂x and N = (1/Iz)·∂N/∂x of any lateral variable x; body-axis inertias.
"""
{banner("smallpert.derivation.forms.priming_relations")}{imports}

{functions}'''


def package_init(modules: tuple[str, ...]) -> str:
    """The text of ``generated/__init__.py``."""
    listing = "".join(f"- ``{m}``\n" for m in modules)
    return f'''"""Code written by :mod:`derivation`; never edited by hand.

Modules:

{listing}"""
{banner("smallpert.derivation.derive")}'''
