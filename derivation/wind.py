"""The flight-path (wind-axis) form of the longitudinal set: states ΔV, Δα, q, θ.

The body-axis longitudinal form M·ẋ = A·x + B·u of :mod:`smallpert.derivation.forms` is
rewritten in airspeed and angle of attack by the change of variables

    u = V·cos α,   w = V·sin α,   V = V0 + ΔV,   α = α0 + Δα,

with V0 = √(U0² + W0²) and α0 = atan2(W0, U0), linearised here symbolically: the body
perturbations are Δ(u, w) = T·Δ(V, α), T the Jacobian of (u, w) with respect to (V, α) at
the reference. The force rows are then solved for the airspeed and angle-of-attack rates,
i.e. premultiplied by T⁻¹: the V row is the force along the reference velocity, the α row
the force normal to it divided by V0. This is the form of Stevens & Lewis (Aircraft
Control and Simulation, 2nd ed. 2003, §2.6, the longitudinal small-perturbation state
equations in (v_T, α, θ, q)): the θ column carries −g·cos γ0 in the V row and
−g·sin γ0/V0 in the α row (γ0 = θ0 − α0), the q column 1 + Zq/V0 in the α row, and the
α̇ coefficient of the α row is 1 − Zα̇/V0 with Zα̇ = V0·Zẇ in stability axes.

The lateral set needs no separate form: it is already written in sideslip β = v/V0, the
linearisation of β = asin(v/V) about v = 0.
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp

from smallpert.derivation.forms import Form, expand_cancel, lowest_terms

__all__ = ["WIND_STATES", "body_from_wind", "wind_form"]

#: The wind-axis states replacing (u, w); the other states are unchanged.
WIND_STATES: dict[str, str] = {"u": "V", "w": "alpha"}
#: The body-axis outputs the wind form adds after its states (γ = θ − α is still derived).
_EXTRA_OUTPUTS = ("u", "w", "gamma")


def _sym(name: str) -> sp.Symbol:
    return sp.Symbol(name, real=True)


def body_from_wind() -> sp.Matrix:
    """T = ∂(u, w)/∂(V, α) at the reference, in U0 and W0: Δ(u, w) = T·Δ(V, α).

    Examples
    --------
    >>> body_from_wind()
    Matrix([
    [U0/sqrt(U0**2 + W0**2), -W0],
    [W0/sqrt(U0**2 + W0**2),  U0]])
    """
    return _body_from_wind().copy()


@lru_cache(maxsize=1)
def _body_from_wind() -> sp.Matrix:
    U0, W0, V, alpha = _sym("U0"), _sym("W0"), _sym("V"), _sym("alpha")
    V0, alpha0 = sp.sqrt(U0**2 + W0**2), sp.atan2(W0, U0)
    body = sp.Matrix([V * sp.cos(alpha), V * sp.sin(alpha)])
    reference = {V: V0, alpha: alpha0}
    # sympy evaluates cos(atan2(W0, U0)) = U0/V0 and sin(atan2(W0, U0)) = W0/V0 on
    # construction, so the reference and the Jacobian come out in lowest terms.
    if body.xreplace(reference) != sp.Matrix([U0, W0]):
        raise ValueError("the change of variables does not pass through (U0, W0)")
    return body.jacobian([V, alpha]).xreplace(reference)


@lru_cache(maxsize=1)
def _wind_from_body() -> sp.Matrix:
    """T⁻¹ = ∂(V, α)/∂(u, w) at the reference, from V = √(u² + w²), α = atan2(w, u).

    By the inverse-function theorem this Jacobian of the inverse change of variables is
    the inverse of :func:`body_from_wind` (the tests check T·T⁻¹ = I); differentiating is
    far cheaper than sympy's elimination with its zero tests on the pivots.
    """
    U0, W0, u, w = _sym("U0"), _sym("W0"), _sym("u"), _sym("w")
    wind = sp.Matrix([sp.sqrt(u**2 + w**2), sp.atan2(w, u)])
    return wind.jacobian([u, w]).xreplace({u: U0, w: W0})


def _changed(matrix: sp.Matrix, block: tuple[int, int], rows: sp.Matrix | None,
             columns: sp.Matrix | None) -> sp.Matrix:
    """Q·matrix·P with Q and P the identity but for the 2×2 ``rows`` and ``columns`` on
    the ``block`` indices (None: the identity).

    Only the two rows and two columns change, so they are the only ones computed: the
    products of whole sympy matrices multiply every entry (a sixth of the wind forms'
    time). The tests compare the two.
    """
    result = matrix.copy()
    i, j = block
    if rows is not None:
        for col in range(result.cols):
            a, b = result[i, col], result[j, col]
            result[i, col] = rows[0, 0] * a + rows[0, 1] * b
            result[j, col] = rows[1, 0] * a + rows[1, 1] * b
    if columns is not None:
        for row in range(result.rows):
            a, b = result[row, i], result[row, j]
            result[row, i] = a * columns[0, 0] + b * columns[1, 0]
            result[row, j] = a * columns[0, 1] + b * columns[1, 1]
    return result


def wind_form(body: Form) -> Form:
    """The flight-path form of a body-axis longitudinal form (same parameters and inputs).

    M_w = Q·M·P, A_w = Q·A·P, B_w = Q·B, C_w = C·P, with P the change of variables of
    :func:`body_from_wind` on the (u, w) states and Q = P⁻¹ on the (u, w) rows.

    Parameters
    ----------
    body : Form
        A longitudinal form with states u and w (``longitudinal`` or its extended form).

    Examples
    --------
    >>> from smallpert.derivation.forms import forms
    >>> wind_form(forms()[0]).states
    ('V', 'alpha', 'q', 'theta')
    """
    block = body.states.index("u"), body.states.index("w")
    T, T_inverse = _body_from_wind(), _wind_from_body()
    M_ = expand_cancel(_changed(body.M, block, T_inverse, T))
    A_ = expand_cancel(_changed(body.A, block, T_inverse, T))
    B_ = expand_cancel(_changed(body.B, block, T_inverse, None))
    states = tuple(WIND_STATES.get(s, s) for s in body.states)
    body_outputs = _changed(body.C, block, None, T)
    rows = [list(sp.eye(len(states)).row(k)) for k in range(len(states))]
    for name in _EXTRA_OUTPUTS:
        rows.append([lowest_terms(e) for e in body_outputs.row(body.outputs.index(name))])
    name = body.name.replace("longitudinal", "longitudinal_wind")
    title = body.title.replace("body axes", "flight-path (wind) axes, states V and alpha")
    return Form(name, title, states, body.inputs, body.parameters, M_, A_, B_,
                states + _EXTRA_OUTPUTS, sp.Matrix(rows))
