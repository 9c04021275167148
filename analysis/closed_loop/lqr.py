"""MIMO LQR with integral action for the longitudinal and lateral sets.

The design model is the plant, its first-order actuators and one integrator of each tracking
error, ξ̇ = y − y_ref; the control law is u_cmd = −K·[x; x_act; ξ] with K from
:func:`control.lqr`. Weights follow Bryson's rule (Bryson & Ho, *Applied Optimal Control*,
1969, §5.4): Q_ii = 1/(largest acceptable x_i)², R_jj = 1/(largest acceptable u_j)². Because
the actuator positions are fed back, the law is full-state feedback at the actuator commands
and keeps the LQR guarantee of ≥ 60° phase margin and [−6 dB, ∞) gain margin in each input
channel, loop at a time (Safonov & Athans, IEEE TAC 22(2), 1977).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from smallpert.analysis.closed_loop.channels import (
    ACTUATOR_LAGS,
    DEG,
    LATERAL_HEADING_STATES,
    LONGITUDINAL_STATES,
)
from smallpert.analysis.closed_loop.loops import (
    Interconnection,
    connect,
    first_order_lag,
    select_states,
)
from smallpert.analysis.closed_loop.system import NamedSystem, summing_junction

__all__ = ["LQR_LOOPS", "LQR_SETS", "LqrLoop", "LqrSet", "build_lqr_loop", "design_lqr",
           "design_model", "get_lqr_set", "lqr_blocks"]


@dataclass(frozen=True)
class LqrSet:
    """One MIMO LQR design problem.

    Parameters
    ----------
    name : str
        Identifier (``smallpert control --channel``).
    title : str
        Human description.
    model : str
        ``"longitudinal"`` or ``"lateral"``.
    states : tuple of str
        Plant states kept.
    inputs : tuple of str
        Plant inputs driven (each through its actuator).
    tracked : tuple of str
        Plant outputs with integral action (each gets ``{name}_ref``).
    max_state : mapping
        Bryson's-rule scale of each plant state, actuator (``{input}_act``) and error
        integral (``{tracked}_integral``), plant units (rad, ft/s, lbf; integrals × s).
    max_input : mapping
        Bryson's-rule scale of each actuator command.
    compare_with : tuple of str
        Single-loop channels the report puts beside it.
    """

    name: str
    title: str
    model: str
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    tracked: tuple[str, ...]
    max_state: Mapping[str, float]
    max_input: Mapping[str, float]
    compare_with: tuple[str, ...]


LQR_SETS: tuple[LqrSet, ...] = (
    LqrSet("lqr_longitudinal", "longitudinal LQR: θ and u tracked, elevator and thrust",
           "longitudinal", LONGITUDINAL_STATES, ("delta_e", "delta_T"), ("theta", "u"),
           {"u": 5.0, "w": 5.0, "q": 5.0 * DEG, "theta": 2.0 * DEG,
            # the θ-integral scale sets the attitude command's bandwidth: 0.7°·s gives
            # 1.3 rad/s, above the attitude loops' 1 rad/s (1°·s gave 0.95)
            "delta_e_act": 5.0 * DEG, "delta_T_act": 2000.0,
            "theta_integral": 0.7 * DEG, "u_integral": 2.0},
           {"delta_e": 5.0 * DEG, "delta_T": 2000.0}, ("pitch_hold", "speed_hold")),
    LqrSet("lqr_lateral", "lateral LQR: ψ and β tracked, aileron and rudder",
           "lateral", LATERAL_HEADING_STATES, ("delta_a", "delta_r"),
           ("psi", "beta"),
           {"beta": 1.0 * DEG, "p": 10.0 * DEG, "r": 5.0 * DEG, "phi": 10.0 * DEG,
            "psi": 5.0 * DEG, "delta_a_act": 10.0 * DEG, "delta_r_act": 10.0 * DEG,
            "psi_integral": 5.0 * DEG, "beta_integral": 1.0 * DEG},
           {"delta_a": 10.0 * DEG, "delta_r": 10.0 * DEG}, ("heading_hold",)),
)


def design_model(plant: NamedSystem, lqr_set: LqrSet) -> NamedSystem:
    """Return the LQR design model: plant, actuators and error integrators, inputs = commands.

    Parameters
    ----------
    plant : NamedSystem
        The aircraft's linear model with named signals.
    lqr_set : LqrSet
        What the LQR tracks, with which inputs and weights (:func:`get_lqr_set`).

    Examples
    --------
    >>> g = NamedSystem([[-1.0]], [[1.0]], [[1.0]], 0, states=["theta"], inputs=["delta_e"],
    ...                 outputs=["theta"])
    >>> s = LqrSet("x", "x", "longitudinal", ("theta",), ("delta_e",), ("theta",),
    ...            {"theta": 1.0, "delta_e_act": 1.0, "theta_integral": 1.0},
    ...            {"delta_e": 1.0}, ())
    >>> design_model(g, s).state_labels
    ['theta', 'delta_e_act', 'theta_integral']
    """
    plant = select_states(plant, lqr_set.states)
    n, m, k = plant.nstates, len(lqr_set.inputs), len(lqr_set.tracked)
    cols = [list(plant.input_labels).index(u) for u in lqr_set.inputs]
    rows = [list(plant.output_labels).index(y) for y in lqr_set.tracked]
    lags = np.array([ACTUATOR_LAGS[u] for u in lqr_set.inputs])
    a = np.zeros((n + m + k, n + m + k))
    a[:n, :n] = plant.A
    a[:n, n:n + m] = plant.B[:, cols]
    a[n:n + m, n:n + m] = np.diag(-1.0 / lags)
    a[n + m:, :n] = plant.C[rows, :]  # ξ̇ = y (the reference enters outside the design)
    b = np.zeros((n + m + k, m))
    b[n:n + m, :] = np.diag(1.0 / lags)
    states = (list(plant.state_labels) + [f"{u}_act" for u in lqr_set.inputs]
              + [f"{y}_integral" for y in lqr_set.tracked])
    return NamedSystem(a, b, np.eye(n + m + k), 0, states=states, outputs=states,
                       inputs=[f"{u}_cmd" for u in lqr_set.inputs], name="lqr_design")


def design_lqr(plant: NamedSystem, lqr_set: LqrSet) -> NDArray[np.float64]:
    """Return the LQR gain K (inputs × design states) with Bryson's-rule weights.

    Parameters
    ----------
    plant : NamedSystem
        The aircraft's linear model with named signals.
    lqr_set : LqrSet
        What the LQR tracks, with which inputs and weights (:func:`get_lqr_set`).

    Examples
    --------
    >>> g = NamedSystem([[-1.0]], [[1.0]], [[1.0]], 0, states=["theta"], inputs=["delta_e"],
    ...                 outputs=["theta"])
    >>> s = LqrSet("x", "x", "longitudinal", ("theta",), ("delta_e",), ("theta",),
    ...            {"theta": 1.0, "delta_e_act": 1.0, "theta_integral": 1.0},
    ...            {"delta_e": 1.0}, ())
    >>> design_lqr(g, s).shape
    (1, 3)
    """
    model = design_model(plant, lqr_set)
    q = np.diag([1.0 / lqr_set.max_state[s] ** 2 for s in model.state_labels])
    r = np.diag([1.0 / lqr_set.max_input[u] ** 2 for u in lqr_set.inputs])
    # u = −K·x minimises ∫(xᵀQx + uᵀRu)dt: K = R⁻¹BᵀX, X the stabilising solution of the
    # algebraic Riccati equation AᵀX + XA − XBR⁻¹BᵀX + Q = 0 (Anderson & Moore, *Optimal
    # Control: Linear Quadratic Methods*, 1990); python-control's lqr solves the same
    # equation the same way (the tests compare)
    x = scipy.linalg.solve_continuous_are(model.A, model.B, q, r)
    return np.linalg.solve(r, model.B.T @ x)


def build_lqr_loop(plant: NamedSystem, lqr_set: LqrSet, gain: NDArray[np.float64], *,
                   break_at: str | None = None) -> NamedSystem:
    """Return the LQR closed loop with named signals, or the loop broken at one input.

    Signal names follow :mod:`smallpert.analysis.closed_loop.loops`: commands ``{y}_ref``,
    disturbances
    ``d_{u}`` at the plant inputs, errors ``{y}_error``, actuator ``{u}_cmd``/``{u}_act``.
    With ``break_at="delta_e"`` the only input is ``delta_e_cmd`` and the only output the
    controller's ``delta_e_out``; the loop transfer function is ``L = −G``.

    Parameters
    ----------
    plant : NamedSystem
        The aircraft's linear model with named signals.
    lqr_set : LqrSet
        What the LQR tracks, with which inputs and weights (:func:`get_lqr_set`).
    gain : ndarray
        The LQR gain K (inputs × design states, :func:`design_lqr`).
    break_at : str, optional
        Name of a feedback (or, for the LQR, a plant input) at which the loop is opened;
        default the closed loop.

    Examples
    --------
    >>> g = NamedSystem([[-1.0]], [[1.0]], [[1.0]], 0, states=["theta"], inputs=["delta_e"],
    ...                 outputs=["theta"], name="plant")
    >>> s = LqrSet("x", "x", "longitudinal", ("theta",), ("delta_e",), ("theta",),
    ...            {"theta": 1.0, "delta_e_act": 1.0, "theta_integral": 1.0},
    ...            {"delta_e": 1.0}, ())
    >>> cl = build_lqr_loop(g, s, design_lqr(g, s))
    >>> round(float(cl["theta", "theta_ref"].dcgain()), 9)
    1.0
    """
    return connect(lqr_blocks(plant, lqr_set, gain, break_at=break_at))


def lqr_blocks(plant: NamedSystem, lqr_set: LqrSet, gain: NDArray[np.float64], *,
               break_at: str | None = None) -> Interconnection:
    """The blocks of :func:`build_lqr_loop`'s loop and its external inputs and outputs.

    Parameters
    ----------
    plant : NamedSystem
        The aircraft's linear model with named signals.
    lqr_set : LqrSet
        What the LQR tracks, with which inputs and weights (:func:`get_lqr_set`).
    gain : ndarray
        The LQR gain K (inputs × design states, :func:`design_lqr`).
    break_at : str, optional
        Name of a feedback (or, for the LQR, a plant input) at which the loop is opened;
        default the closed loop.
    """
    plant = select_states(plant, lqr_set.states)
    n, m, k = plant.nstates, len(lqr_set.inputs), len(lqr_set.tracked)
    outs = [f"{u}_out" if u == break_at else f"{u}_cmd" for u in lqr_set.inputs]
    # controller: ξ̇ = y − y_ref, u_cmd = −K_x·x − K_a·x_act − K_ξ·ξ (full-state measurement)
    measured = list(lqr_set.states) + [f"{u}_act" for u in lqr_set.inputs]
    refs = [f"{y}_ref" for y in lqr_set.tracked]
    rows = [measured.index(y) for y in lqr_set.tracked]
    b_ctrl = np.zeros((k, n + m + k))
    b_ctrl[np.arange(k), rows] = 1.0
    b_ctrl[:, n + m:] = -np.eye(k)
    d_ctrl = np.hstack([-gain[:, :n + m], np.zeros((m, k))])
    controller = NamedSystem(np.zeros((k, k)), b_ctrl, -gain[:, n + m:], d_ctrl,
                             inputs=measured + refs, outputs=outs,
                             states=[f"{y}_integral" for y in lqr_set.tracked], name="lqr")
    blocks = [plant, controller]
    inputs, outputs = list(refs), list(plant.output_labels)
    for y in lqr_set.tracked:
        blocks.append(summing_junction([f"{y}_ref", f"-{y}"], f"{y}_error",
                                       name=f"{y}_error"))
        outputs.append(f"{y}_error")
    for u in plant.input_labels:
        blocks.append(summing_junction([f"{u}_act", f"d_{u}"], u, name=f"{u}_sum"))
        inputs.append(f"d_{u}")
        if u in lqr_set.inputs:
            blocks.append(first_order_lag(ACTUATOR_LAGS[u], input=f"{u}_cmd",
                                          output=f"{u}_act", name=f"{u}_actuator"))
            outputs += [f"{u}_cmd", f"{u}_act"]
    if break_at is not None:
        return Interconnection(blocks, (f"{break_at}_cmd",), (f"{break_at}_out",),
                               f"open_{break_at}")
    return Interconnection(blocks, tuple(inputs), tuple(outputs), "lqr_closed_loop")


@dataclass(frozen=True)
class LqrLoop:
    """One excitation of an LQR set, reported like a single loop; ``role`` names its
    requirements (:data:`smallpert.analysis.closed_loop.requirements.ROLES`)."""

    name: str
    lqr_set: str
    tracked: str
    disturbance: str
    command_step: float
    disturbance_step: float
    horizon: float
    compare_with: str
    role: str = "attitude"


LQR_LOOPS: tuple[LqrLoop, ...] = (
    LqrLoop("lqr_pitch", "lqr_longitudinal", "theta", "delta_e", 1.0 * DEG, 1.0 * DEG, 60.0,
            "pitch_hold"),
    LqrLoop("lqr_speed", "lqr_longitudinal", "u", "delta_T", 1.0, 100.0, 60.0, "speed_hold",
            role="thrust"),
    LqrLoop("lqr_heading", "lqr_lateral", "psi", "delta_a", 1.0 * DEG, 1.0 * DEG, 60.0,
            "heading_hold", role="heading"),
)


def get_lqr_set(name: str) -> LqrSet:
    """Return the LQR set called ``name``.

    Parameters
    ----------
    name : str
        An LQR set name (``"lqr_pitch"``, ``"lqr_lateral"``, ...).

    Examples
    --------
    >>> get_lqr_set("lqr_lateral").tracked
    ('psi', 'beta')
    """
    return next(s for s in LQR_SETS if s.name == name)
