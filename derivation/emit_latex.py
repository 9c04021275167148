"""Emit LaTeX for handouts: the nonlinear equations, the perturbation steps, the matrices.

Each file is a fragment to ``\\input`` into a document with amsmath; symbols are typeset
with the documented LaTeX names of :mod:`smallpert.derivation.names`.
"""

from __future__ import annotations

import sympy as sp

from smallpert.derivation import model
from smallpert.derivation.codegen import banner, latex, latex_names
from smallpert.derivation.forms import Form
from smallpert.derivation.perturbation import (
    ExpansionSteps,
    Setting,
    matrices_from_linear,
    perturbation_symbols,
)
from smallpert.derivation.rigid_body import nonlinear_implicit

ROW_TITLES = (
    "x-force", "y-force", "z-force", "rolling moment", "pitching moment", "yawing moment",
    "bank-angle kinematics", "pitch-attitude kinematics", "heading kinematics",
    "north position", "east position", "altitude",
)


def _listed(names: list[str]) -> str:
    """``a``, ``a and b``, ``a, b and c``."""
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


def _header(source: str, title: str) -> str:
    return banner(source, comment="%") + f"% {title}\n"


def _equation_rows(lhs: sp.Matrix, rhs: sp.Matrix, names: dict) -> str:
    """One aligned row per equation; a row that reads 0 = 0 identically is left out."""
    rows = []
    for title, left, right in zip(ROW_TITLES, lhs, rhs):
        if left == 0 and right == 0:
            continue
        rows.append(f"  % {title}\n  {latex(left, symbol_names=names)} &= "
                    f"{latex(right, symbol_names=names)}")
    return "\\begin{align}\n" + " \\\\\n".join(rows) + "\n\\end{align}\n"


def nonlinear_tex() -> str:
    """The twelve nonlinear equations as E(x)·ẋ = f(x, F, G), one row each."""
    s, E, f = nonlinear_implicit()
    lhs = (E * s.state_rate).applyfunc(sp.expand)
    names = latex_names(lhs, f)
    return (_header("smallpert.derivation.rigid_body", "Nonlinear rigid-body equations, body axes")
            + _equation_rows(lhs, f, names))


def perturbation_tex(setting: Setting, steps: ExpansionSteps) -> str:
    """The expansion's steps: reference condition, trim equations, first-order equations.

    These are the steps of route (a) of :mod:`smallpert.derivation.perturbation`; the
    handout shows only this route, so the fragment is not named after it.
    """
    dx, dxdot, du = perturbation_symbols(setting)
    E, A, B = matrices_from_linear(setting, steps.linear)
    zero = sp.zeros(12, 1)
    names = latex_names(steps.zeroth_order, steps.first_order, steps.linear, dx, dxdot, du)
    names[steps.epsilon] = r"\varepsilon"
    reference = ", ".join(
        f"{latex(k, symbol_names=latex_names(sp.Matrix([k])))} = "
        f"{latex(v, symbol_names=latex_names(sp.Matrix([v])))}"
        for k, v in setting.reference_state.items() if k != v)

    def tex(expression: sp.Expr) -> str:
        return latex(expression, symbol_names=names | latex_names(sp.Matrix([expression])))

    # One aligned row per trim quantity that is not zero, and the zero ones in one row, so
    # that the solution is typeset at the size of the text rather than as one long line.
    zeros = [tex(k) for k, v in steps.trim_solution.items() if v == 0]
    trim_rows = [f"  {tex(k)} &= {tex(v)}" for k, v in steps.trim_solution.items() if v != 0]
    if zeros:
        trim_rows.append(f"  {' = '.join(zeros)} &= 0")
    trim = "\\begin{align}\n" + " \\\\\n".join(trim_rows) + "\n\\end{align}\n"
    vanishing = [title for title, left in zip(ROW_TITLES, steps.zeroth_order) if left == 0]
    left_out = (f" (the rows of the {_listed(vanishing)} read $0 = 0$ and are left out)"
                if vanishing else "")
    return (
        _header("smallpert.derivation.perturbation", "Small-perturbation expansion")
        + "% Reference condition: steady, wings-level, rectilinear flight.\n"
        + f"\\[ {reference} \\]\n"
        + "% Substituting $x = x_0 + \\varepsilon\\,\\Delta x$, the terms of order "
          "$\\varepsilon^{0}$"
        + left_out + ":\n"
        + _equation_rows(steps.zeroth_order, zero, names)
        + "% whose solution (the trim equations) is\n"
        + trim
        + "% The terms of order $\\varepsilon^{1}$, trim equations substituted, rates on the "
          "left:\n"
        + _equation_rows((E * dxdot).applyfunc(sp.expand), (A * dx + B * du).applyfunc(sp.expand),
                         names)
    )


def form_tex(form: Form) -> str:
    """M·ẋ = A·x + B·u of one form as a matrix equation."""
    states = sp.Matrix([sp.Symbol(s, real=True) for s in form.states])
    inputs = sp.Matrix([sp.Symbol(u, real=True) for u in form.inputs])
    names = latex_names(form.M, form.A, form.B, states, inputs)
    rates = sp.Matrix([sp.Symbol(s + "dot", real=True) for s in form.states])
    names |= latex_names(rates)

    def tex(m: sp.Matrix) -> str:
        return latex(m, symbol_names=names, mat_delim="[")

    return (_header("smallpert.derivation.forms", form.title)
            + "\\begin{equation}\n"
            + f"{tex(form.M)} {tex(rates)} = {tex(form.A)} {tex(states)} + "
            + f"{tex(form.B)} {tex(inputs)}\n\\end{{equation}}\n")


def _used_variables() -> set[str]:
    return {v for force in model.FORCES for v in model.derivative_variables(force)}


def assumptions_tex() -> str:
    """The modelling assumptions of the derivation, as an itemised list with citations."""
    body = "".join(f"  \\item {item}\n" for item in assumption_items())
    return (_header("smallpert.derivation.emit_latex", "Modelling assumptions")
            + "\\begin{itemize}\n" + body + "\\end{itemize}\n")


def assumption_items() -> list[str]:
    """The modelling assumptions, one LaTeX sentence each (also the model card's list).

    The list of neglected rate derivatives follows from :mod:`smallpert.derivation.model`: the rate
    variables that no force or moment of the model depends on.
    """
    used = _used_variables()
    rates = [v for v in model.VARIABLES if v.name.endswith("dot") and v.name not in used]
    neglected = ", ".join(f"${v.latex}$" for v in rates) or "none"
    kept = [v for v in model.VARIABLES if v.name.endswith("dot") and v.name in used]
    kept_text = ", ".join(f"${v.latex}$" for v in kept) or "none"
    items = [
        r"Flat, non-rotating earth; gravity uniform (Stevens \& Lewis 2016, \S 1.7; "
        r"Etkin \& Reid 1996, \S 4.5).",
        r"Rigid aircraft of constant mass and inertia, symmetric about its $x$-$z$ plane: "
        r"$I_{xy} = I_{yz} = 0$, and the longitudinal forces and moment do not depend on the "
        r"lateral perturbations nor the lateral ones on the longitudinal perturbations "
        r"(Etkin \& Reid 1996, \S 4.9; Nelson 1998, \S 3.5).",
        r"Body axes: $x$ forward, $y$ right wing, $z$ down; Euler angles 3-2-1 "
        r"($\psi, \theta, \phi$); altitude $h = -z_E$.",
        r"Reference flight steady, wings level and rectilinear: body velocity $(U_0, 0, W_0)$, "
        r"$\theta_0 = \alpha_0 + \gamma_0$, $P_0 = Q_0 = R_0 = \Phi_0 = 0$; perturbations to "
        r"first order (Etkin \& Reid 1996, \S 4.7).",
        r"Forces and moments linear in the perturbations through dimensional stability and "
        r"control derivatives, mass-normalised as NASA CR-2144 prints them ($X/m$, $Z/m$, "
        r"$Y/m$, $M/I_y$, $L/I_x$, $N/I_z$).",
        rf"Rate derivatives with respect to {kept_text} kept; with respect to {neglected} "
        r"neglected, as is customary (Etkin \& Reid 1996, \S 4.9).",
        r"Unsteady aerodynamics through $\dot\alpha$ only: in body axes "
        r"$\dot\alpha = (U_0\dot w - W_0\dot u)/V_0^2$, so the $\dot w$ derivatives come with "
        r"$\dot u$ derivatives $X_{\dot u} = -\tan\alpha_0\,X_{\dot w}$ (likewise $Z$, $M$) when "
        r"$\alpha_0 \neq 0$; they vanish in stability axes.",
        r"Product of inertia $I_{xz} = \int x z\,\mathrm{d}m$, positive as CR-2144 prints it "
        r"(Etkin \& Reid 1996, Eq. 4.5,5).",
        r"Primed lateral derivatives, the product of inertia folded in: "
        r"$L' = G\,(L + (I_{xz}/I_x)N)$, $N' = G\,(N + (I_{xz}/I_z)L)$, "
        r"$G = 1/(1 - I_{xz}^2/(I_x I_z))$, with $L = (1/I_x)\,\partial L/\partial x$ and "
        r"$N = (1/I_z)\,\partial N/\partial x$ (NASA CR-2144, Appendix A; Etkin \& Reid 1996, "
        r"Eq. 4.9,19); derived here by solving the roll-yaw inertia coupling.",
        r"Sideslip $\beta = v/V_0$ to first order, so $L_\beta = V_0 L_v$.",
    ]
    return items


def handout_tex(forms: tuple[Form, ...]) -> str:
    """A standalone document that inputs every fragment, in the order of the derivation."""
    sections = [
        ("Assumptions", "assumptions"),
        ("Nonlinear rigid-body equations", "nonlinear"),
        ("Small-perturbation expansion about steady rectilinear flight", "perturbation"),
    ] + [(form.title, form.name) for form in forms]
    body = "".join(f"\\section{{{title}}}\n\\input{{{name}}}\n\n" for title, name in sections)
    return (_header("smallpert.derivation.emit_latex",
                    "Standalone handout: pdflatex derivation.tex")
            + "\\documentclass[10pt]{article}\n"
            + "\\usepackage[margin=15mm,landscape]{geometry}\n"
            + "\\usepackage{amsmath}\n"
            + "\\allowdisplaybreaks\n"
            + "\\setcounter{MaxMatrixCols}{20}\n"
            + "\\title{Small-perturbation equations of a rigid aircraft}\n"
            + "\\date{}\n"
            + "\\begin{document}\n\\maketitle\n\n"
            + body
            + "\\end{document}\n")
