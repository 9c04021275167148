"""Small-perturbation theory about steady, wings-level, rectilinear flight.

Two independent routes produce the same linear implicit system E·Δẋ = A·Δx + B·Δu:

(a) :func:`expand_first_order`: substitute x = x0 + ε·Δx into the nonlinear equations and
    keep the terms of first order in ε, the textbook derivation (Etkin & Reid 1996, §4.7;
    Nelson 1998, §3.5). Its intermediate steps are returned for handouts.
(b) :func:`jacobian_linearization`: the Jacobians of the nonlinear residual with respect
    to the rates, the state and the controls at the reference condition.

The reference condition (Etkin & Reid 1996, §4.7) is body-axis velocity (U0, 0, W0), so
α0 = atan(W0/U0) need not be zero, attitude φ0 = 0, θ0 = α0 + γ0, ψ0 = 0 (heading is
arbitrary in a flat-earth model), and P0 = Q0 = R0 = 0. Its zeroth-order terms are the trim
equations X0 = m·g·sin θ0, Z0 = −m·g·cos θ0, Y0 = L0 = M0 = N0 = 0.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from smallpert.derivation.force_model import ForceModel, perturbation_forces
from smallpert.derivation.names import CONTROLS, NONLINEAR_STATES
from smallpert.derivation.rigid_body import RigidBodySymbols, residuals, rigid_body_symbols

REFERENCE_FORCE_NAMES: tuple[str, ...] = ("X0", "Y0", "Z0", "L0", "M0", "N0")
# Reference rates of the navigation states, found from the zeroth-order equations.
REFERENCE_RATE_NAMES: tuple[str, ...] = ("x_Edot0", "y_Edot0", "hdot0")


@dataclass(frozen=True)
class Setting:
    """Everything the perturbation derivation works with, as sympy objects."""

    rigid: RigidBodySymbols
    controls: sp.Matrix
    reference: dict[str, sp.Symbol]
    reference_state: dict[sp.Symbol, sp.Expr]
    reference_rate: dict[sp.Symbol, sp.Expr]
    residual: sp.Matrix  # nonlinear residual with the perturbation force model


def setting(model: ForceModel | None = None) -> Setting:
    """The nonlinear equations with the perturbation force model, and the reference point."""
    model = model or ForceModel()
    rigid = rigid_body_symbols()
    controls = sp.Matrix([sp.Symbol(c.name, real=True) for c in CONTROLS])
    reference = {name: sp.Symbol(name, real=True)
                 for name in ("U0", "W0", "theta0") + REFERENCE_FORCE_NAMES
                 + REFERENCE_RATE_NAMES}
    forces, moments = perturbation_forces(
        model, rigid.state, rigid.state_rate,
        {c.name: c for c in controls}, rigid.mass, reference)
    # The forces and moments are symbols: a structural replacement is what subs would do.
    nonlinear = residuals(rigid).xreplace(
        dict(zip(list(rigid.forces) + list(rigid.moments), list(forces) + list(moments))))

    u, v, w, p, q, r, phi, theta, psi, x_E, y_E, h = rigid.state
    reference_state = {u: reference["U0"], v: 0, w: reference["W0"], p: 0, q: 0, r: 0,
                       phi: 0, theta: reference["theta0"], psi: 0,
                       x_E: x_E, y_E: y_E, h: h}  # positions: any reference value
    rates = list(rigid.state_rate)
    reference_rate = {s: 0 for s in rates[:9]}
    reference_rate.update({rates[9]: reference["x_Edot0"], rates[10]: reference["y_Edot0"],
                           rates[11]: reference["hdot0"]})
    return Setting(rigid, controls, reference, reference_state, reference_rate, nonlinear)


def perturbation_symbols(s: Setting) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """Perturbation symbols Δx, Δẋ and Δu, named ``Delta_<name>``."""
    dx = sp.Matrix([sp.Symbol(f"Delta_{q.name}", real=True) for q in NONLINEAR_STATES])
    dxdot = sp.Matrix([sp.Symbol(f"Delta_{q.name}dot", real=True) for q in NONLINEAR_STATES])
    du = sp.Matrix([sp.Symbol(f"Delta_{c.name}", real=True) for c in CONTROLS])
    return dx, dxdot, du


@dataclass(frozen=True)
class ExpansionSteps:
    """Intermediate results of route (a), each a 12×1 matrix (rows as in rigid_body)."""

    epsilon: sp.Symbol
    substituted: sp.Matrix     # nonlinear equations with x = x0 + ε·Δx
    zeroth_order: sp.Matrix    # the ε⁰ terms: the trim (reference) equations
    trim_solution: dict[sp.Symbol, sp.Expr]  # reference forces and rates they determine
    first_order: sp.Matrix     # the ε¹ terms, before the trim solution is used
    linear: sp.Matrix          # the ε¹ terms with the trim solution substituted


def first_order_term(expression: sp.Expr, epsilon: sp.Symbol) -> sp.Expr:
    """The coefficient of ε¹ in ``expression``: d/dε at ε = 0, without the derivative at ε.

    The value and the ε-derivative at ε = 0 of every subexpression are carried up the tree
    together (forward differentiation with dual numbers): the sum and product rules, the
    power rule for constant exponents, the chain rule for functions of one argument.
    Differentiating at a general ε and then setting ε = 0 builds every product-rule term
    in full first, only to drop most of them; this builds the surviving ones alone. A
    node of another kind is differentiated by sympy and then evaluated at ε = 0.

    Parameters
    ----------
    expression : sympy.Expr
        An expression in ``epsilon`` and other symbols.
    epsilon : sympy.Symbol
        The perturbation parameter.

    Examples
    --------
    >>> import sympy as sp
    >>> e, a, t = sp.symbols("epsilon a theta")
    >>> first_order_term(sp.sin(t + e * a) * (1 + e), e)
    a*cos(theta) + sin(theta)
    """
    zero = sp.Integer(0)
    seen: dict[sp.Expr, tuple[sp.Expr, sp.Expr]] = {}

    def dual(node: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
        if node in seen:
            return seen[node]
        if node == epsilon:
            result = (zero, sp.Integer(1))
        elif node.is_Atom:
            result = (node, zero)
        elif node.is_Add:
            parts = [dual(a) for a in node.args]
            result = (sp.Add(*(v for v, _ in parts)), sp.Add(*(d for _, d in parts)))
        elif node.is_Mul:
            parts = [dual(a) for a in node.args]
            values = [v for v, _ in parts]
            terms = [sp.Mul(*values[:i], d, *values[i + 1:])
                     for i, (_, d) in enumerate(parts) if d != 0]
            result = (sp.Mul(*values), sp.Add(*terms))
        elif node.is_Pow and not node.exp.has(epsilon):
            base, rate = dual(node.base)
            result = (base**node.exp, node.exp * base**(node.exp - 1) * rate)
        elif isinstance(node, sp.Function) and len(node.args) == 1:
            argument, rate = dual(node.args[0])
            if rate == 0:
                result = (node.func(argument), zero)
            else:
                # f′ at the argument: f's own derivative (fdiff) of a stand-in that has the
                # argument's assumptions (|x|′ = sign(x) needs x real), then the argument
                # put in (by subs where f′ is unknown: a derivative at a point is a Subs)
                variable = sp.Dummy("x", **node.args[0].assumptions0)
                slope = node.func(variable).fdiff(1)
                slope = (slope.subs(variable, argument) if slope.has(sp.Derivative)
                         else slope.xreplace({variable: argument}))
                result = (node.func(argument), slope * rate)
        else:
            result = (node.xreplace({epsilon: zero}),
                      sp.diff(node, epsilon).xreplace({epsilon: zero}))
        seen[node] = result
        return result

    return dual(expression)[1]


def solve_trim(equations: list[sp.Expr], unknowns: list[sp.Symbol]) -> dict[sp.Symbol, sp.Expr]:
    """The unique solution of the zeroth-order (trim) equations, in the order of ``unknowns``.

    Each trim equation holds one reference force or rate, with coefficient ±1 (X0 = m·g·sin θ0,
    ẋ_E0 = U0·cos θ0 + W0·sin θ0, ...): each is then solved for its unknown directly, as
    :func:`sympy.solve` solves it (the tests compare the two), at a small part of the cost.
    Equations of another shape are given to :func:`sympy.solve`.

    Parameters
    ----------
    equations : list of sympy.Expr
        The expanded equations, each read ``= 0``.
    unknowns : list of sympy.Symbol
        The quantities they determine.

    Examples
    --------
    >>> import sympy as sp
    >>> X0, m, g, t = sp.symbols("X0 m g theta0")
    >>> solve_trim([-X0 + g * m * sp.sin(t), sp.Integer(0)], [X0])
    {X0: g*m*sin(theta0)}
    """
    trim = _solve_one_by_one(equations, unknowns)
    if trim is not None:
        return trim
    solution = sp.solve(equations, unknowns, dict=True)
    if len(solution) != 1:
        raise ValueError("the zeroth-order (trim) equations do not have a unique solution")
    return {k: solution[0][k] for k in unknowns}


def _solve_one_by_one(equations: list[sp.Expr], unknowns: list[sp.Symbol]
                      ) -> dict[sp.Symbol, sp.Expr] | None:
    """Each equation solved for the one unknown it holds; None if they are of another shape."""
    trim: dict[sp.Symbol, sp.Expr] = {}
    for equation in equations:
        held = [k for k in unknowns if equation.has(k)]
        if not held:
            if equation != 0:
                return None  # inconsistent, or of another shape: sympy.solve decides
            continue
        if len(held) > 1 or held[0] in trim:
            return None
        (unknown,) = held
        coefficient = equation.coeff(unknown)
        rest = sp.expand(equation - coefficient * unknown)
        if coefficient not in (1, -1) or rest.has(unknown):
            return None
        trim[unknown] = sp.expand(-rest / coefficient)
    if len(trim) != len(unknowns):
        return None
    return {k: trim[k] for k in unknowns}


def expand_first_order(s: Setting) -> ExpansionSteps:
    """Route (a): substitute x = x0 + ε·Δx and keep the terms of first order in ε.

    The zeroth-order equations are solved for the reference forces and moments and the
    reference navigation rates (the trim equations), which are then substituted.
    """
    eps = sp.Symbol("epsilon", positive=True)
    dx, dxdot, du = perturbation_symbols(s)
    substitution = {}
    for i, state in enumerate(s.rigid.state):
        substitution[state] = s.reference_state[state] + eps * dx[i] \
            if s.reference_state[state] != state else state + eps * dx[i]
    for i, rate in enumerate(s.rigid.state_rate):
        substitution[rate] = s.reference_rate[rate] + eps * dxdot[i]
    for i, control in enumerate(s.controls):
        substitution[control] = eps * du[i]
    substituted = s.residual.xreplace(substitution)

    zeroth = substituted.xreplace({eps: sp.Integer(0)}).applyfunc(sp.expand)
    unknowns = [s.reference[n] for n in REFERENCE_FORCE_NAMES + REFERENCE_RATE_NAMES]
    trim = solve_trim(list(zeroth), unknowns)

    first = substituted.applyfunc(lambda e: sp.expand(first_order_term(e, eps)))
    # The trim unknowns are symbols: replacing them structurally is what subs would do.
    linear = first.xreplace(trim).applyfunc(sp.expand)
    return ExpansionSteps(eps, substituted, zeroth, trim, first, linear)


def matrices_from_linear(s: Setting, linear: sp.Matrix) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """Coefficient matrices of equations ``linear = 0`` that read E·Δẋ − A·Δx − B·Δu = 0.

    The coefficients of ``linear``'s terms sorted by their perturbation
    (:func:`sympy.linear_eq_to_matrix`), which are its Jacobians with respect to Δẋ, Δx and
    Δu (the tests compute them so, the other route). A term with no perturbation, or with
    a product or power of them, is not linear.
    """
    dx, dxdot, du = perturbation_symbols(s)
    try:
        coefficients, constant = sp.linear_eq_to_matrix(list(linear), [*dx, *dxdot, *du])
    except ValueError:  # sympy's NonlinearError: a product or power of perturbations
        coefficients, constant = None, None
    if coefficients is None or any(entry != 0 for entry in constant):
        raise ValueError("the first-order equations are not linear in the perturbations")
    n, k = len(dx), len(dxdot)
    return coefficients[:, n:n + k], -coefficients[:, :n], -coefficients[:, n + k:]


def jacobian_linearization(s: Setting) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """Route (b): Jacobians of the nonlinear residual at the reference condition."""
    at_reference = {**s.reference_state, **s.reference_rate,
                    **{c: 0 for c in s.controls}}
    at_reference = {k: v for k, v in at_reference.items() if k != v}
    trim_residual = s.residual.subs(at_reference)
    unknowns = [s.reference[n] for n in REFERENCE_FORCE_NAMES + REFERENCE_RATE_NAMES]
    trim = sp.solve(list(trim_residual), unknowns, dict=True)[0]

    def at_trim(matrix: sp.Matrix) -> sp.Matrix:
        return matrix.subs(at_reference).subs(trim).applyfunc(sp.expand)

    E = at_trim(s.residual.jacobian(s.rigid.state_rate))
    A = at_trim(-s.residual.jacobian(s.rigid.state))
    B = at_trim(-s.residual.jacobian(s.controls))
    return E, A, B


@lru_cache(maxsize=8)
def expansion(model: ForceModel) -> tuple[Setting, ExpansionSteps]:
    """The setting of ``model`` and its route-(a) expansion, computed once per model.

    Callers must not modify the returned matrices.
    """
    s = setting(model)
    return s, expand_first_order(s)


def full_linear_system(model: ForceModel | None = None) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """The coupled 12-state linear system (route (a)), rows as in :func:`residuals`."""
    s, steps = expansion(model or ForceModel())
    return matrices_from_linear(s, steps.linear)
