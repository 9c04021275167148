"""The cheaper algebra of the derivation against the general route it replaces.

``smallpert derive`` takes a few targeted steps where a general one gives the same
expression: ``cancel`` where ``simplify`` was used, the Jacobian of the inverse change of
variables where a matrix was inverted by elimination, the first-order terms carried up the
expression tree where the whole derivative was built and then evaluated at ε = 0, the
coefficients of the linear equations sorted out term by term where they were
differentiated. Each test here computes both routes
and asserts that they give identical sympy expressions (structural equality, which is
what makes the emitted files byte-identical), not merely equal values.
"""

from __future__ import annotations

import pytest
import sympy as sp

from smallpert.derivation import forms as forms_module
from smallpert.derivation import wind
from smallpert.derivation.force_model import ForceModel
from smallpert.derivation.names import OUTPUTS
from smallpert.derivation.perturbation import (
    expansion,
    first_order_term,
    matrices_from_linear,
    perturbation_symbols,
)

LONGITUDINAL = ("u", "w", "q", "theta")
LONGITUDINAL_EXTENDED = ("u", "w", "q", "theta", "x_E", "h")


def _sym(name: str) -> sp.Symbol:
    return sp.Symbol(name, real=True)


def test_inverse_change_of_variables_is_the_inverse_of_its_jacobian():
    T = wind.body_from_wind()
    T_inverse = wind._wind_from_body()
    assert (T * T_inverse).applyfunc(sp.cancel) == sp.eye(2)
    assert (T_inverse * T).applyfunc(sp.cancel) == sp.eye(2)


def _blocks(states: tuple[str, ...]) -> tuple[sp.Matrix, sp.Matrix]:
    """P (body states from wind states) and Q = P⁻¹ as whole matrices: the identity but
    for the (u, w) block T = ∂(u, w)/∂(V, α) and its inverse."""
    n = len(states)
    P, Q = sp.eye(n), sp.eye(n)
    i, j = states.index("u"), states.index("w")
    T, T_inverse = wind.body_from_wind(), wind._wind_from_body()
    for a, row in enumerate((i, j)):
        for b, col in enumerate((i, j)):
            P[row, col] = T[a, b]
            Q[row, col] = T_inverse[a, b]
    return P, Q


@pytest.mark.parametrize("states", [LONGITUDINAL, LONGITUDINAL_EXTENDED])
def test_wind_blocks_equal_the_simplified_matrix_inverse(states):
    P, Q = _blocks(states)
    assert Q == P.inv().applyfunc(sp.simplify)
    assert (Q * P).applyfunc(sp.cancel) == sp.eye(len(states))


def test_body_from_wind_is_in_lowest_terms_without_simplify():
    T = wind.body_from_wind()
    assert T == T.applyfunc(sp.simplify)


@pytest.mark.parametrize("states", [LONGITUDINAL, LONGITUDINAL_EXTENDED])
def test_output_rows_equal_the_simplified_derivatives(states):
    names, C = forms_module.output_rows(states)
    u, w, theta = _sym("u"), _sym("w"), _sym("theta")
    alpha = sp.atan2(w, u)
    exact = {"alpha": alpha, "gamma": theta - alpha, "V": sp.sqrt(u**2 + w**2)}
    at_reference = {u: _sym("U0"), w: _sym("W0")}
    for output in (q.name for q in OUTPUTS):
        expected = [sp.simplify(sp.diff(exact[output], _sym(s)).subs(at_reference))
                    for s in states]
        assert list(C.row(names.index(output))) == expected, output


@pytest.mark.parametrize("states", [LONGITUDINAL, LONGITUDINAL_EXTENDED])
def test_wind_output_rows_equal_the_simplified_products(states):
    body = next(f for f in forms_module.forms() if f.states == states)
    form = wind.wind_form(body)
    P, _Q = _blocks(states)
    body_outputs = body.C * P
    for name in ("u", "w", "gamma"):
        expected = [sp.simplify(e) for e in body_outputs.row(body.outputs.index(name))]
        assert list(form.C.row(form.outputs.index(name))) == expected, name


MODELS = [ForceModel(), ForceModel(frozenset({"Mwdot", "Xq"}))]


@pytest.mark.parametrize("force_model", MODELS, ids=["default", "without Mwdot and Xq"])
def test_wind_forms_equal_the_products_of_whole_matrices(force_model):
    # wind_form changes only the (u, w) rows and columns; route 2: Q·M·P, Q·A·P and Q·B
    # multiplied out as whole sympy matrices, each entry brought to lowest terms alike.
    for body in forms_module.forms(force_model, ("longitudinal", "longitudinal_extended")):
        form = wind.wind_form(body)
        P, Q = _blocks(body.states)
        for name, product in (("M", Q * body.M * P), ("A", Q * body.A * P), ("B", Q * body.B)):
            assert getattr(form, name) == forms_module.expand_cancel(product), (body.name, name)
        outputs = body.C * P
        for row in ("u", "w", "gamma"):
            assert list(form.C.row(form.outputs.index(row))) == [
                forms_module.lowest_terms(e) for e in outputs.row(body.outputs.index(row))]


@pytest.mark.parametrize("force_model", MODELS, ids=["default", "without Mwdot and Xq"])
def test_first_order_terms_equal_the_derivative_at_zero(force_model):
    _setting, steps = expansion(force_model)
    eps = steps.epsilon
    by_derivative = steps.substituted.diff(eps).xreplace({eps: 0}).applyfunc(sp.expand)
    assert steps.first_order == by_derivative


def test_first_order_term_of_a_quotient_and_a_power_of_epsilon():
    # 1/(1 + ε·a) = 1 − ε·a + ...; (c + ε·b)^ε = 1 + ε·log c + ... (a node for sympy's diff)
    eps, a, b, c = sp.symbols("epsilon a b c", positive=True)
    assert first_order_term(1 / (1 + eps * a), eps) == -a
    assert sp.simplify(first_order_term((c + eps * b) ** eps, eps) - sp.log(c)) == 0


@pytest.mark.parametrize("expression", [
    "Abs(x + epsilon)",            # |x|' = sign(x): needs the argument's realness
    "f(a*cos(theta) + epsilon)",   # an unknown function: f' at a point, a Subs
    "atan(x + a*epsilon)",
    "exp(a*epsilon)*tan(theta + epsilon)",
    "sin(a*epsilon)",              # the argument is 0 at ε = 0
], ids=["Abs", "undefined f", "atan", "exp tan", "sin at 0"])
def test_first_order_term_of_any_function_is_sympys_derivative_at_zero(expression):
    # Second route: sympy's own d/dε at ε = 0 (real symbols, as the derivation's are).
    eps, x, a, theta = sp.symbols("epsilon x a theta", real=True)
    expr = sp.sympify(expression, locals={"epsilon": eps, "x": x, "a": a, "theta": theta,
                                          "f": sp.Function("f")})
    ours = first_order_term(expr, eps)
    reference = sp.diff(expr, eps).subs(eps, 0)
    assert not ours.has(eps)
    # no derivative left unevaluated where sympy evaluates it (|x|' was sign(x)·dx/dx)
    assert ours.has(sp.Derivative) == reference.has(sp.Derivative)
    assert sp.simplify((ours - reference).doit()) == 0


@pytest.mark.parametrize("force_model", MODELS, ids=["default", "without Mwdot and Xq"])
def test_coefficient_matrices_equal_the_jacobians_of_the_linear_equations(force_model):
    setting, steps = expansion(force_model)
    dx, dxdot, du = perturbation_symbols(setting)
    E, A, B = matrices_from_linear(setting, steps.linear)
    assert E == steps.linear.jacobian(dxdot)
    assert A == -steps.linear.jacobian(dx)
    assert B == -steps.linear.jacobian(du)


def test_a_product_of_perturbations_is_refused():
    setting, steps = expansion(ForceModel())
    dx, _dxdot, _du = perturbation_symbols(setting)
    quadratic = steps.linear.copy()
    quadratic[0] += dx[0] * dx[1]
    with pytest.raises(ValueError, match="not linear"):
        matrices_from_linear(setting, quadratic)


def test_a_constant_term_is_refused_and_an_unexpanded_sum_is_linear():
    setting, steps = expansion(ForceModel())
    dx, _dxdot, du = perturbation_symbols(setting)
    constant = steps.linear.copy()
    constant[1] += sp.Symbol("X0")  # a trim force left in the first-order equations
    with pytest.raises(ValueError, match="not linear"):
        matrices_from_linear(setting, constant)
    # a·(Δx₀ + Δu₀), not expanded: still linear, a in both columns (the Jacobians say so)
    a = sp.Symbol("a")
    grouped = steps.linear.copy()
    grouped[2] += a * (dx[0] + du[0])
    E, A, B = matrices_from_linear(setting, grouped)
    assert A == -grouped.jacobian(dx) and B == -grouped.jacobian(du)


def test_printers_sharing_the_order_of_terms_print_what_sympys_print():
    # Each entry printed twice by the printers of codegen (the second time from the shared
    # order) and once by sympy's own: the same text, in every language the emitters write.
    from sympy.printing.c import C99CodePrinter
    from sympy.printing.numpy import NumPyPrinter
    from sympy.printing.pycode import PythonCodePrinter

    from smallpert.derivation import codegen

    settings = {"fully_qualified_modules": True}
    pairs = [
        (codegen.sstr, sp.sstr),
        (codegen.latex, sp.latex),
        (codegen.jscode, sp.jscode),
        (codegen.octave_code, sp.octave_code),
        (codegen.C99CodePrinter().doprint, C99CodePrinter().doprint),
        (codegen.NumPyPrinter(settings).doprint, NumPyPrinter(settings).doprint),
        (codegen.PythonCodePrinter(settings).doprint, PythonCodePrinter(settings).doprint),
    ]
    sums = 0
    for form in forms_module.forms(ForceModel(frozenset({"Mwdot"}))):
        for matrix in (form.M, form.A, form.B, form.C):
            for entry in (e for e in matrix if e != 0):
                sums += entry.is_Add
                for ours, theirs in pairs:
                    assert ours(entry) == ours(entry) == theirs(entry), entry
    assert sums > 50  # sums of several terms, the case the shared order is for


@pytest.mark.parametrize("force_model", MODELS, ids=["default", "without Mwdot and Xq"])
def test_trim_solution_equals_sympys_solve(force_model):
    from smallpert.derivation.perturbation import REFERENCE_FORCE_NAMES, REFERENCE_RATE_NAMES

    setting, steps = expansion(force_model)
    unknowns = [setting.reference[n] for n in REFERENCE_FORCE_NAMES + REFERENCE_RATE_NAMES]
    (solution,) = sp.solve(list(steps.zeroth_order), unknowns, dict=True)
    assert list(steps.trim_solution) == unknowns
    assert steps.trim_solution == {k: solution[k] for k in unknowns}


def test_trim_equations_of_another_shape_go_to_sympys_solve():
    from smallpert.derivation.perturbation import solve_trim

    x, y, a = sp.symbols("x y a")
    coupled = [x + y - a, x - y]  # each unknown in two equations
    assert solve_trim(coupled, [x, y]) == {x: a / 2, y: a / 2}
    assert solve_trim([2 * x - a], [x]) == {x: a / 2}  # a coefficient other than ±1
    free = [x - a, a - 1, sp.Integer(0)]  # an equation without an unknown that is not 0
    (solution,) = sp.solve(free, [x], dict=True)
    assert solve_trim(free, [x]) == {x: solution[x]}
    with pytest.raises(ValueError, match="unique solution"):
        solve_trim([x - a, x - 2 * a], [x])
