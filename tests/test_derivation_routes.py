"""The cheaper algebra of the derivation against the general route it replaces.

``smallpert derive`` takes a few targeted steps where a general one gives the same
expression: ``cancel`` where ``simplify`` was used, the Jacobian of the inverse change of
variables where a matrix was inverted by elimination. Each test here computes both routes
and asserts that they give identical sympy expressions (structural equality, which is
what makes the emitted files byte-identical), not merely equal values.
"""

from __future__ import annotations

import pytest
import sympy as sp

from smallpert.derivation import forms as forms_module
from smallpert.derivation import wind
from smallpert.derivation.names import OUTPUTS

LONGITUDINAL = ("u", "w", "q", "theta")
LONGITUDINAL_EXTENDED = ("u", "w", "q", "theta", "x_E", "h")


def _sym(name: str) -> sp.Symbol:
    return sp.Symbol(name, real=True)


def test_inverse_change_of_variables_is_the_inverse_of_its_jacobian():
    T = wind.body_from_wind()
    T_inverse = wind._wind_from_body()
    assert (T * T_inverse).applyfunc(sp.cancel) == sp.eye(2)
    assert (T_inverse * T).applyfunc(sp.cancel) == sp.eye(2)


@pytest.mark.parametrize("states", [LONGITUDINAL, LONGITUDINAL_EXTENDED])
def test_wind_blocks_equal_the_simplified_matrix_inverse(states):
    P, Q = wind._blocks(states)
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
    P, _Q = wind._blocks(states)
    body_outputs = body.C * P
    for name in ("u", "w", "gamma"):
        expected = [sp.simplify(e) for e in body_outputs.row(body.outputs.index(name))]
        assert list(form.C.row(form.outputs.index(name))) == expected, name
