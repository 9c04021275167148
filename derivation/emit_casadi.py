"""Emit the forms and the nonlinear rigid-body equations as CasADi ``Function`` builders.

The expressions are the same sympy expressions the numpy emitter prints, printed by a
sympy code printer whose functions are CasADi's; entries that are structurally zero stay
structural zeros of the CasADi matrices.
"""

from __future__ import annotations

from collections.abc import Mapping

import sympy as sp

from smallpert.derivation.codegen import (
    PythonCodePrinter,
    banner,
    eliminate_common,
    nonzero_entries,
)
from smallpert.derivation.forms import Form
from smallpert.derivation.names import FORCES, MASS_PROPERTIES, MOMENTS, NONLINEAR_STATES
from smallpert.derivation.rigid_body import nonlinear_implicit

INDENT = "    "


class CasadiPrinter(PythonCodePrinter):
    """Python code printer that calls ``casadi.<function>`` instead of ``math.<function>``."""

    def _module_format(self, fqn: str, register: bool = True) -> str:
        if fqn.startswith("math."):
            fqn = "casadi." + fqn[len("math."):]
        return super()._module_format(fqn, register)


def _matrix_code(label: str, matrix: sp.Matrix, reduced: list[sp.Expr],
                 printer: CasadiPrinter) -> list[str]:
    lines = [f"{INDENT}{label} = casadi.SX({matrix.rows}, {matrix.cols})"]
    for (i, j, _), expr in zip(nonzero_entries(matrix), reduced):
        lines.append(f"{INDENT}{label}[{i}, {j}] = {printer.doprint(expr)}")
    return lines


def _body(blocks: list[tuple[str, sp.Matrix]], printer: CasadiPrinter) -> list[str]:
    expressions = [e for _, m in blocks for *_, e in nonzero_entries(m)]
    replacements, reduced = eliminate_common(expressions)
    lines = [f"{INDENT}{t} = {printer.doprint(e)}" for t, e in replacements]
    start = 0
    for label, matrix in blocks:
        count = len(nonzero_entries(matrix))
        lines += _matrix_code(label, matrix, reduced[start:start + count], printer)
        start += count
    return lines


def _form_function(form: Form, printer: CasadiPrinter) -> str:
    lines = [f"{INDENT}{p} = casadi.SX.sym({p!r})" for p in form.parameters]
    lines += _body([("M", form.M), ("A", form.A), ("B", form.B)], printer)
    lines.append(f"{INDENT}return casadi.Function({form.name!r}, [{', '.join(form.parameters)}], "
                 f"[M, A, B], PARAMETERS[{form.name!r}], ['M', 'A', 'B'])")
    return (f"def {form.name}():\n"
            f'{INDENT}"""casadi.Function {form.name!r}: scalar inputs PARAMETERS[{form.name!r}],'
            f' outputs M, A, B.\n\n{INDENT}{form.title}.\n{INDENT}"""\n' + "\n".join(lines) + "\n")


def _unpack(vector: str, names: tuple[str, ...]) -> list[str]:
    return [f"{INDENT}{n} = {vector}[{i}]" for i, n in enumerate(names)]


def _rigid_body_functions(printer: CasadiPrinter) -> str:
    _symbols, E, f = nonlinear_implicit()
    groups = {
        "x": tuple(q.name for q in NONLINEAR_STATES),
        "forces": tuple(q.name for q in FORCES),
        "moments": tuple(q.name for q in MOMENTS),
        "mass": tuple(q.name for q in MASS_PROPERTIES),
    }
    header = [f"{INDENT}{g} = casadi.SX.sym({g!r}, {len(n)})" for g, n in groups.items()]
    for g, n in groups.items():
        header += _unpack(g, n)
    implicit = header + _body([("E", E), ("f", f)], printer)
    implicit.append(f"{INDENT}return casadi.Function('rigid_body_implicit', "
                    "[x, forces, moments, mass], [E, f], "
                    "['x', 'forces', 'moments', 'mass'], ['E', 'f'])")
    return f'''def rigid_body_implicit():
    """casadi.Function: E(x, mass)·ẋ = f(x, forces, moments, mass), the 6-DOF equations.

    x = RIGID_BODY_STATES (ft/s, rad/s, rad, ft; body axes, z down, h altitude),
    forces = (X, Y, Z) body-axis aerodynamic and thrust force (lbf), moments = (L, M, N)
    (ft·lbf), mass = (m, Ix, Iy, Iz, Ixz, g). Gravity is included.
    """
{chr(10).join(implicit)}


def rigid_body():
    """casadi.Function: ẋ = rigid_body(x, forces, moments, mass), E·ẋ = f solved numerically."""
    implicit = rigid_body_implicit()
    x = casadi.SX.sym('x', {len(groups["x"])})
    forces = casadi.SX.sym('forces', 3)
    moments = casadi.SX.sym('moments', 3)
    mass = casadi.SX.sym('mass', {len(groups["mass"])})
    E, f = implicit(x, forces, moments, mass)
    return casadi.Function('rigid_body', [x, forces, moments, mass], [casadi.solve(E, f)],
                           ['x', 'forces', 'moments', 'mass'], ['xdot'])
'''


def _printer() -> CasadiPrinter:
    return CasadiPrinter({"fully_qualified_modules": True})


def form_function(form: Form) -> str:
    """The builder ``def <form.name>()`` of one form, as :func:`casadi_module` prints it.

    Parameters
    ----------
    form : Form
        The form to print.
    """
    return _form_function(form, _printer())


def rigid_body_functions() -> str:
    """The builders of the 6-DOF equations, as :func:`casadi_module` prints them."""
    return _rigid_body_functions(_printer())


def casadi_module(forms: tuple[Form, ...], functions: Mapping[str, str],
                  rigid_body: str) -> str:
    """The text of ``generated/casadi_models.py``, assembled from its printed pieces.

    Parameters
    ----------
    forms : tuple of Form
        Every emitted form, in order.
    functions : mapping
        The text of :func:`form_function` by form name (printed in whichever process
        derived the form).
    rigid_body : str
        The text of :func:`rigid_body_functions`.
    """
    parameters = "\n".join(f"{INDENT}{f.name!r}: {f.parameters!r}," for f in forms)
    functions_text = "\n\n".join(functions[f.name] for f in forms)
    states = tuple(q.name for q in NONLINEAR_STATES)
    return f'''"""CasADi functions: the small-perturbation forms and the 6-DOF equations."""
{banner("smallpert.derivation.emit_casadi")}
import casadi

RIGID_BODY_STATES = {states!r}

PARAMETERS = {{
{parameters}
}}


{functions_text}

{rigid_body}'''
