"""Emit each form as C99: a header and a source that fill M, A, B of M·ẋ = A·x + B·u.

For flight software and simulations in C (PX4's EKF2 ships its derivation's output as
generated C headers in the same way). Per form, ``generated/c/<form>.h`` declares

- the sizes as ``#define``\\ s (``SMALLPERT_<FORM>_N_STATES``, ``..._N_INPUTS``,
  ``..._N_PARAMETERS``);
- a parameter struct ``smallpert_<form>_parameters`` whose fields are the derivation's
  names, in the order of the Python ``PARAMETERS``, each with its unit and description;
- the names of the states, inputs and parameters as arrays of strings;
- ``smallpert_<form>_matrices(p, M, A, B)``, which fills the three row-major arrays
  (``M[i * N_STATES + j]``, ``B[i * N_INPUTS + j]``), every entry written.

``generated/c/<form>.c`` defines them: straight-line code after common-subexpression
elimination, printed by sympy's :class:`~sympy.printing.c.C99CodePrinter` from the same
expressions as the numpy module; it needs ``<math.h>`` (libm) and nothing else.
"""

from __future__ import annotations

from smallpert.derivation.codegen import C99CodePrinter, banner, eliminate_common, nonzero_entries
from smallpert.derivation.forms import Form
from smallpert.derivation.names import quantity

__all__ = ["c_header", "c_source"]

INDENT = "    "


def _comment(text: str) -> str:
    """``text`` safe inside a C comment (no comment terminator)."""
    return text.replace("*/", "* /")


def _c_banner(source_module: str) -> str:
    lines = banner(source_module, comment="").splitlines()
    return "".join(f" *{line}\n" for line in lines)


def _prefix(form: Form) -> tuple[str, str]:
    """The function prefix ``smallpert_<form>`` and the macro prefix ``SMALLPERT_<FORM>``."""
    return f"smallpert_{form.name}", f"SMALLPERT_{form.name.upper()}"


def _names(values: tuple[str, ...]) -> str:
    return "{" + ", ".join(f'"{v}"' for v in values) + "}"


def c_header(form: Form) -> str:
    """The text of ``generated/c/<form.name>.h``.

    Parameters
    ----------
    form : one emitted form (:func:`smallpert.derivation.forms.forms`).

    Examples
    --------
    >>> from smallpert.derivation.forms import forms
    >>> header = c_header(forms()[0])
    >>> "#define SMALLPERT_LONGITUDINAL_N_STATES 4" in header
    True
    """
    lower, upper = _prefix(form)
    fields = "\n".join(
        f"{INDENT}double {name}; /* {_comment(quantity(name).unit)}: "
        f"{_comment(quantity(name).description)} */" for name in form.parameters)
    return f"""/* {form.title}.
 *
 * Implicit form M*xdot = A*x + B*u; states {", ".join(form.states)};
 * inputs {", ".join(form.inputs)}. Units ft, slug, s, lbf, rad; derivatives
 * mass-normalised as NASA CR-2144 prints them. Matrices are row-major.
 *
{_c_banner("smallpert.derivation.emit_c")} */
#ifndef {upper}_H
#define {upper}_H

#define {upper}_N_STATES {len(form.states)}
#define {upper}_N_INPUTS {len(form.inputs)}
#define {upper}_N_PARAMETERS {len(form.parameters)}

/* The parameters of the equations, in the order of PARAMETERS. */
typedef struct {{
{fields}
}} {lower}_parameters;

extern const char *const {lower}_state_names[{upper}_N_STATES];
extern const char *const {lower}_input_names[{upper}_N_INPUTS];
extern const char *const {lower}_parameter_names[{upper}_N_PARAMETERS];

/* Fill M and A ({upper}_N_STATES x {upper}_N_STATES) and B
 * ({upper}_N_STATES x {upper}_N_INPUTS), row-major, for the parameters p. */
void {lower}_matrices(const {lower}_parameters *p, double *M, double *A, double *B);

#endif /* {upper}_H */
"""


def c_source(form: Form) -> str:
    """The text of ``generated/c/<form.name>.c``.

    Parameters
    ----------
    form : one emitted form (:func:`smallpert.derivation.forms.forms`).

    Examples
    --------
    >>> from smallpert.derivation.forms import forms
    >>> source = c_source(forms()[0])
    >>> "M[2 * SMALLPERT_LONGITUDINAL_N_STATES + 1] = -Mwdot;" in source
    True
    """
    lower, upper = _prefix(form)
    printer = C99CodePrinter()
    blocks = [("M", form.M), ("A", form.A), ("B", form.B)]
    entries = [(label, i, j, e) for label, m in blocks for i, j, e in nonzero_entries(m)]
    replacements, reduced = eliminate_common([e for *_, e in entries])
    columns = {"M": "N_STATES", "A": "N_STATES", "B": "N_INPUTS"}
    body = [f"{INDENT}const double {p} = p->{p};" for p in form.parameters]
    body += [f"{INDENT}const double {t} = {printer.doprint(e)};" for t, e in replacements]
    body += [f"{INDENT}int i;",
             f"{INDENT}for (i = 0; i < {upper}_N_STATES * {upper}_N_STATES; ++i) {{",
             f"{INDENT}{INDENT}M[i] = 0.0;", f"{INDENT}{INDENT}A[i] = 0.0;", f"{INDENT}}}",
             f"{INDENT}for (i = 0; i < {upper}_N_STATES * {upper}_N_INPUTS; ++i) {{",
             f"{INDENT}{INDENT}B[i] = 0.0;", f"{INDENT}}}"]
    body += [f"{INDENT}{label}[{i} * {upper}_{columns[label]} + {j}] = {printer.doprint(e)};"
             for (label, i, j, _), e in zip(entries, reduced)]
    return f"""/* {form.title}: M, A, B (see {form.name}.h).
 *
{_c_banner("smallpert.derivation.emit_c")} */
#include <math.h>

#include "{form.name}.h"

const char *const {lower}_state_names[{upper}_N_STATES] = {_names(form.states)};
const char *const {lower}_input_names[{upper}_N_INPUTS] = {_names(form.inputs)};
const char *const {lower}_parameter_names[{upper}_N_PARAMETERS] = {{
{INDENT}{_wrapped(form.parameters)}
}};

void {lower}_matrices(const {lower}_parameters *p, double *M, double *A, double *B)
{{
{chr(10).join(body)}
}}
"""


def _wrapped(values: tuple[str, ...], width: int = 88) -> str:
    """Quoted names, comma-separated, wrapped at ``width`` columns."""
    lines, line = [], ""
    for text in (f'"{v}",' for v in values):
        if line and len(INDENT) + len(line) + 1 + len(text) > width:
            lines.append(line)
            line = text
        else:
            line = f"{line} {text}" if line else text
    lines.append(line)
    return f"\n{INDENT}".join(lines)

