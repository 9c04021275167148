"""The longitudinal and lateral-directional forms M·ẋ = A·x + B·u that are emitted.

The coupled 12-state system of :mod:`smallpert.derivation.perturbation` is split into its
longitudinal and lateral-directional sets (the coupling blocks are exactly zero for a
symmetric aircraft about a wings-level reference; :func:`coupling_blocks` returns them for
the tests), each row is normalised (force rows by m, moment rows by Ix, Iy, Iz), and the
lateral velocity is replaced by the sideslip β = v/V0. The lateral set is given both with
the unprimed derivatives, the product of inertia Ixz kept in M, and in CR-2144's primed
derivatives, where the roll and yaw rows are solved for ṗ and ṙ; the priming relations
L' = G·(L + (Ixz/Ix)·N), N' = G·(N + (Ixz/Iz)·L), G = 1/(1 − Ixz²/(Ix·Iz)) are derived
here from that solve (Heffley & Jewell 1972, Appendix A; Etkin & Reid 1996, Eq. 4.9,19),
not typed in.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import sympy as sp

from smallpert.derivation import model
from smallpert.derivation.force_model import ForceModel
from smallpert.derivation.names import (
    CONTROLS,
    LATERAL_EXTRA_STATES,
    LATERAL_INPUTS,
    LATERAL_STATES,
    LONGITUDINAL_DERIVATIVES,
    LONGITUDINAL_EXTRA_STATES,
    LONGITUDINAL_INPUTS,
    LONGITUDINAL_STATES,
    NONLINEAR_STATES,
    OUTPUTS,
    PRIMED_ROLL_YAW_DERIVATIVES,
    SIDE_FORCE_DERIVATIVES,
    UNPRIMED_ROLL_YAW_DERIVATIVES,
)
from smallpert.derivation.perturbation import full_linear_system

# Index of each nonlinear state (and of its equation row) in rigid_body.residuals.
_INDEX = {q.name: i for i, q in enumerate(NONLINEAR_STATES)}
_CONTROL_INDEX = {q.name: i for i, q in enumerate(CONTROLS)}
LONGITUDINAL_SET = ("u", "w", "q", "theta", "x_E", "h")
LATERAL_SET = ("v", "p", "r", "phi", "psi", "y_E")
REFERENCE_PARAMETERS = ("U0", "W0", "theta0", "g")
LATERAL_INERTIAS = ("Ix", "Iz", "Ixz")
_ROW_DIVISOR = {"u": "m", "v": "m", "w": "m", "p": "Ix", "q": "Iy", "r": "Iz"}


@dataclass(frozen=True)
class Form:
    """One emitted model: M·ẋ = A·x + B·u, y = C·x, with named signals and parameters.

    ``outputs`` are the states followed by the derived outputs of :func:`output_rows`;
    ``C`` depends on the reference velocity only.
    """

    name: str
    title: str
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    parameters: tuple[str, ...]
    M: sp.Matrix
    A: sp.Matrix
    B: sp.Matrix
    outputs: tuple[str, ...] = ()
    C: sp.Matrix = field(default_factory=lambda: sp.zeros(0, 0))


def _sym(name: str) -> sp.Symbol:
    return sp.Symbol(name, real=True)


def expand_cancel(matrix: sp.Matrix) -> sp.Matrix:
    """Each entry of ``matrix`` in lowest terms (:func:`sympy.cancel`), then expanded.

    The forms share many entries (an extended form contains its short form; the primed
    and wind forms are built from the same blocks): each distinct expression is brought
    to lowest terms once per process, and every matrix gets the same result for it.
    """
    return matrix.applyfunc(_expand_cancel)


@lru_cache(maxsize=4096)
def _expand_cancel(expression: sp.Expr) -> sp.Expr:
    return sp.expand(lowest_terms(expression))


@lru_cache(maxsize=4096)
def lowest_terms(expression: sp.Expr) -> sp.Expr:
    """``expression`` in lowest terms (:func:`sympy.cancel`), once per distinct expression."""
    return sp.cancel(expression)


def _normalised_full(force_model: ForceModel) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """The 12-state system with each dynamic row divided by its mass or inertia."""
    return tuple(m.copy() for m in _normalised_full_cached(force_model))


@lru_cache(maxsize=8)
def _normalised_full_cached(force_model: ForceModel) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    E, A, B = full_linear_system(force_model)
    for state, divisor in _ROW_DIVISOR.items():
        i = _INDEX[state]
        scale = 1 / _sym(divisor)
        E[i, :] = (E[i, :] * scale).applyfunc(sp.expand)
        A[i, :] = (A[i, :] * scale).applyfunc(sp.expand)
        B[i, :] = (B[i, :] * scale).applyfunc(sp.expand)
    return E, A, B


def _block(matrix: sp.Matrix, rows: tuple[str, ...], cols: tuple[str, ...],
           col_index: dict[str, int] = _INDEX) -> sp.Matrix:
    return sp.Matrix([[matrix[_INDEX[r], col_index[c]] for c in cols] for r in rows])


def coupling_blocks(force_model: ForceModel | None = None) -> dict[str, sp.Matrix]:
    """The blocks linking the longitudinal and lateral sets; all are exactly zero."""
    E, A, B = _normalised_full(force_model or ForceModel())
    lon, lat = LONGITUDINAL_SET, LATERAL_SET
    return {
        "M lon<-lat": _block(E, lon, lat), "M lat<-lon": _block(E, lat, lon),
        "A lon<-lat": _block(A, lon, lat), "A lat<-lon": _block(A, lat, lon),
        "B lon<-lat inputs": _block(B, lon, LATERAL_INPUTS, _CONTROL_INDEX),
        "B lat<-lon inputs": _block(B, lat, LONGITUDINAL_INPUTS, _CONTROL_INDEX),
    }


def _parameters(matrices: tuple[sp.Matrix, ...], ordered: tuple[str, ...]) -> tuple[str, ...]:
    present = set().union(*(m.free_symbols for m in matrices))
    names = {s.name for s in present}
    unknown = names - set(ordered)
    if unknown:
        raise ValueError(f"undocumented symbols in a form: {sorted(unknown)}")
    return tuple(n for n in ordered if n in names)


def _longitudinal(force_model: ForceModel, extended: bool) -> Form:
    E, A, B = _normalised_full(force_model)
    states = LONGITUDINAL_STATES + (LONGITUDINAL_EXTRA_STATES if extended else ())
    M_, A_, B_ = (_block(E, states, states), _block(A, states, states),
                  _block(B, states, LONGITUDINAL_INPUTS, _CONTROL_INDEX))
    order = tuple(q.name for q in LONGITUDINAL_DERIVATIVES) + REFERENCE_PARAMETERS
    name = "longitudinal_extended" if extended else "longitudinal"
    title = "Longitudinal small-perturbation equations, body axes" + \
        (", with forward position and altitude" if extended else "")
    outputs, C = output_rows(states)
    return Form(name, title, states, LONGITUDINAL_INPUTS, _parameters((M_, A_, B_), order),
                M_, A_, B_, outputs, C)


def output_rows(states: tuple[str, ...]) -> tuple[tuple[str, ...], sp.Matrix]:
    """Outputs (the states, then α, γ, V for a longitudinal set) and their matrix C.

    The derived outputs are the exact linearisations about the reference velocity
    (U0, 0, W0) of α = atan2(w, u), γ = θ − α (wings level, no sideslip) and
    V = √(u² + v² + w²): Δα = (U0·Δw − W0·Δu)/V0², ΔV = (U0·Δu + W0·Δw)/V0.
    The rows depend on the states alone: each entry is derived once per output and state
    (the forms of several force models, and a set and its extended set, share them), each
    caller given its own matrix.
    """
    names, C = _output_rows(states)
    return names, C.copy()


@lru_cache(maxsize=16)
def _output_rows(states: tuple[str, ...]) -> tuple[tuple[str, ...], sp.Matrix]:
    rows = [[sp.Integer(1) if i == j else sp.Integer(0) for j in range(len(states))]
            for i in range(len(states))]
    names = list(states)
    if "w" in states:
        for output in (q.name for q in OUTPUTS):
            rows.append([_output_entry(output, s) for s in states])
            names.append(output)
    return tuple(names), sp.Matrix(rows)


@lru_cache(maxsize=64)
def _output_entry(output: str, state: str) -> sp.Expr:
    """∂(output)/∂(state) at the reference; once per pair (the extended set repeats the short)."""
    u, w, theta = (_sym(n) for n in ("u", "w", "theta"))
    alpha = sp.atan2(w, u)
    exact = {"alpha": alpha, "gamma": theta - alpha, "V": sp.sqrt(u**2 + w**2)}
    # The partial derivatives are rational in U0, W0 and √(U0² + W0²): cancel brings them
    # to lowest terms (the test compares it with sympy.simplify).
    return lowest_terms(sp.diff(exact[output], _sym(state)).subs({u: _sym("U0"), w: _sym("W0")}))


def _lateral_unprimed(force_model: ForceModel, extended: bool) -> tuple[sp.Matrix, ...]:
    """Lateral set in β (v = V0·β), unprimed derivatives, Ixz coupling kept in M."""
    E, A, B = _normalised_full(force_model)
    full_states = LATERAL_SET if extended else LATERAL_SET[:4]
    M_ = _block(E, full_states, full_states)
    A_ = _block(A, full_states, full_states)
    B_ = _block(B, full_states, LATERAL_INPUTS, _CONTROL_INDEX)
    V0 = sp.sqrt(_sym("U0") ** 2 + _sym("W0") ** 2)
    # Column change v = V0·β, then the side-force row divided by V0.
    M_[:, 0] = M_[:, 0] * V0
    A_[:, 0] = A_[:, 0] * V0
    for matrix in (M_, A_, B_):
        matrix[0, :] = matrix[0, :] / V0
    return tuple(m.applyfunc(sp.expand) for m in (M_, A_, B_))


def priming_relations() -> tuple[sp.Matrix, sp.Matrix, dict[str, sp.Symbol]]:
    """Derive the primed derivatives from the roll-yaw block of the unprimed lateral M.

    Returns ``(prime, unprime, symbols)``: 2×1 matrices giving (L', N') in terms of generic
    unprimed (L, N) and the inverse, with the inertia symbols used.
    """
    prime, unprime, symbols = _priming_relations()
    return prime.copy(), unprime.copy(), dict(symbols)


@lru_cache(maxsize=1)
def _priming_relations() -> tuple[sp.Matrix, sp.Matrix, dict[str, sp.Symbol]]:
    Ix, Iz, Ixz = (_sym(n) for n in LATERAL_INERTIAS)
    L, N, Lp, Np = (_sym(n) for n in ("L", "N", "L_primed", "N_primed"))
    # Rows p and r of the unprimed lateral M, from the rigid-body equations divided by Ix, Iz.
    M_, _A, _B = _lateral_unprimed(ForceModel(), extended=False)
    coupling = M_[1:3, 1:3]
    # Solving the coupled rows for ṗ and ṙ multiplies the moments by coupling⁻¹.
    prime = (coupling.LUsolve(sp.Matrix([L, N]))).applyfunc(sp.factor)
    unprime = (coupling * sp.Matrix([Lp, Np])).applyfunc(sp.expand)
    return prime, unprime, {"Ix": Ix, "Iz": Iz, "Ixz": Ixz, "L": L, "N": N,
                            "L_primed": Lp, "N_primed": Np}


def _lateral(force_model: ForceModel, extended: bool, primed: bool) -> Form:
    M_, A_, B_ = _lateral_unprimed(force_model, extended)
    states = LATERAL_STATES + (LATERAL_EXTRA_STATES if extended else ())
    derivatives = SIDE_FORCE_DERIVATIVES + UNPRIMED_ROLL_YAW_DERIVATIVES
    extra: tuple[str, ...] = LATERAL_INERTIAS
    if primed:
        coupling = M_[1:3, 1:3]
        for matrix in (A_, B_):
            matrix[1:3, :] = coupling.LUsolve(matrix[1:3, :])
        M_[1:3, :] = coupling.LUsolve(M_[1:3, :])
        _prime, unprime, sym = priming_relations()
        # Express the solved rows in primed derivatives: substitute L = L' − (Ixz/Ix)·N', ...
        # for each variable's pair; a derivative excluded from the model is zero in both.
        pairs: dict[sp.Symbol, sp.Expr] = {}
        for variable in model.derivative_variables("L"):
            l_primed, n_primed = _sym(f"L{variable}"), _sym(f"N{variable}")
            relation = {sym["L_primed"]: l_primed, sym["N_primed"]: n_primed}
            pairs[_sym(f"L{variable}_unprimed")] = unprime[0].xreplace(relation)
            pairs[_sym(f"N{variable}_unprimed")] = unprime[1].xreplace(relation)
        excluded = {_sym(n): sp.Integer(0) for n in force_model.excluded}
        M_, A_, B_ = (expand_cancel(m.xreplace(pairs).xreplace(excluded))
                      for m in (M_, A_, B_))
        derivatives = SIDE_FORCE_DERIVATIVES + PRIMED_ROLL_YAW_DERIVATIVES
        extra = ()
    order = tuple(q.name for q in derivatives) + REFERENCE_PARAMETERS + extra
    name = "lateral" + ("_extended" if extended else "") + ("" if primed else "_unprimed")
    title = "Lateral-directional small-perturbation equations, body axes, " + \
        ("primed derivatives" if primed else "unprimed derivatives with Ixz in M") + \
        (", with heading and lateral position" if extended else "")
    outputs, C = output_rows(states)
    return Form(name, title, states, LATERAL_INPUTS, _parameters((M_, A_, B_), order),
                M_, A_, B_, outputs, C)


#: The emitted forms, in the order of :func:`forms`.
FORM_NAMES = ("longitudinal", "longitudinal_extended", "lateral", "lateral_extended",
              "lateral_unprimed", "longitudinal_wind", "longitudinal_wind_extended")


def shared_derivation(force_model: ForceModel) -> None:
    """Derive, once per process, what every form is built from: the normalised 12-state system.

    It is cached, so that processes forked afterwards
    (:mod:`smallpert.derivation.parallel`) inherit it.

    Parameters
    ----------
    force_model : ForceModel
        The model to derive.
    """
    _normalised_full_cached(force_model)


def forms(force_model: ForceModel | None = None,
          names: tuple[str, ...] = FORM_NAMES) -> tuple[Form, ...]:
    """Every emitted form, in a fixed order; or the forms named, in the order given.

    Parameters
    ----------
    force_model : ForceModel, optional
        The model to derive; the default model when omitted.
    names : tuple of str
        Names from :data:`FORM_NAMES`.
    """
    from smallpert.derivation.wind import wind_form  # it builds on this module's Form

    force_model = force_model or ForceModel()
    unknown = [name for name in names if name not in FORM_NAMES]
    if unknown:
        raise ValueError(f"no form named {', '.join(unknown)}: expected one of {FORM_NAMES}")
    built: dict[str, Form] = {}

    def build(name: str) -> Form:
        if name not in built:
            if name.startswith("longitudinal_wind"):
                built[name] = wind_form(build(name.replace("_wind", "")))
            elif name.startswith("longitudinal"):
                built[name] = _longitudinal(force_model, extended=name.endswith("_extended"))
            else:
                built[name] = _lateral(force_model, extended="_extended" in name,
                                       primed=not name.endswith("_unprimed"))
        return built[name]

    return tuple(build(name) for name in names)
