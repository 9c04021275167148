"""Closed-loop interconnections: PID, washout, actuator, sensor and disturbances around a plant.

Every block is a :class:`~smallpert.analysis.closed_loop.system.NamedSystem` (python-control's
``StateSpace`` attributes, without importing python-control) with named signals, and :func:`connect`
joins them by name (what :func:`control.interconnect` does for linear blocks, in closed
form: the design builds loops by the hundred, and python-control's general route, which
linearizes the interconnected system numerically, costs some forty times as much a loop;
``benchmarks/closed_loop.py`` prints both).
Signal names, for a plant input ``delta_a`` and a measured plant output ``phi``:

================  ==========================================================================
``phi_ref``       command to the loop that holds ``phi`` (rad); an external input unless an
                  outer loop drives it
``phi_meas``      sensor output (first-order lag on ``phi`` plus the output disturbance)
``d_phi``         disturbance added to the plant output before the sensor (rad)
``phi_error``     true tracking error ``phi_ref - phi`` (rad)
``delta_a_cmd``   controller output = actuator command (rad)
``delta_a_act``   actuator output (first-order lag of the command)
``d_delta_a``     disturbance added at the plant input (rad, or lbf for thrust)
``delta_a``       plant input = actuator output + input disturbance
================  ==========================================================================

Units are the plant's: rad, rad/s, ft/s, lbf, s.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from smallpert.analysis.closed_loop.system import NamedSystem, summing_junction

__all__ = ["Feedback", "Gains", "Interconnection", "build_loop", "connect",
           "drop_free_integrators", "first_order_lag", "loop_blocks", "pid_controller",
           "select_states", "washout_controller"]


@dataclass(frozen=True)
class Gains:
    """Gains of one feedback law.

    For ``law="pid"``: ``u = sign·(kp·(b·y_ref − y) + ki·∫e dt − kd·s/(tf·s + 1)·y)`` with
    ``e = y_ref − y``: derivative on the measurement, so a step command gives no kick, and
    the proportional term on a set-point weight b ≤ 1 of the command (a two-degree-of-
    freedom PID: Åström & Hägglund, *PID Controllers: Theory, Design, and Tuning*, 1995,
    §4.4). b shapes the command response only: the loop transfer function, the margins,
    the closed-loop poles and the disturbance response do not depend on it, and with
    integral action the steady state is exact for any b.
    For ``law="washout"``: ``u = sign·kp·tw·s/(tw·s + 1)·y`` (``ki``, ``kd``, ``b`` unused).
    Units: controller output unit per measured-signal unit (and per second for ``ki``,
    times second for ``kd``); ``tf`` and ``tw`` in s; ``b`` dimensionless.
    """

    kp: float
    ki: float = 0.0
    kd: float = 0.0
    tf: float = 0.1
    tw: float = 1.0
    b: float = 1.0


@dataclass(frozen=True)
class Feedback:
    """One feedback path of a channel.

    Parameters
    ----------
    name : str
        Short identifier, e.g. ``"roll"`` or ``"yaw_damper"``.
    measured : str
        Plant output that the sensor measures, e.g. ``"phi"``.
    drives : str
        Plant input it commands through an actuator (``"delta_a"``), or the measured signal
        of an inner loop whose command it sets (``"phi"`` makes it drive ``phi_ref``).
    sign : float
        +1 or −1, the convention that positive controller gains raise ``measured`` (see
        :mod:`smallpert.analysis.closed_loop.channels` for the physical reason of each sign).
    law : str
        ``"pid"`` (tracks ``measured_ref``; PI where a derivative is of no use),
        ``"p"`` (proportional only, for an outer loop whose path integrates) or
        ``"washout"`` (rate damper, no command).
    sensor_lag : float
        Sensor time constant in s.
    role : str
        What the loop holds, which sets its requirements: ``"attitude"``, ``"thrust"`` or
        ``"heading"`` (:data:`smallpert.analysis.closed_loop.requirements.ROLES`).
    """

    name: str
    measured: str
    drives: str
    sign: float
    law: str = "pid"
    sensor_lag: float = 0.02
    role: str = "attitude"


def first_order_lag(tau: float, *, input: str, output: str, name: str) -> NamedSystem:
    """Return the unity-gain lag 1/(tau·s + 1) as a named one-state system.

    Parameters
    ----------
    tau : float
        Time constant, s.
    input, output : str
        Signal names.
    name : str
        Name of the system.

    Examples
    --------
    >>> lag = first_order_lag(0.05, input="delta_e_cmd", output="delta_e_act", name="act")
    >>> float(lag.dcgain())
    1.0
    """
    return NamedSystem([[-1.0 / tau]], [[1.0 / tau]], [[1.0]], [[0.0]],
                       inputs=[input], outputs=[output], states=[f"{name}_x"], name=name)


def pid_controller(gains: Gains, sign: float, *, measured: str, output: str,
                   name: str) -> NamedSystem:
    """Return a PID law with derivative filter on the measurement, as a named system.

    Inputs ``{measured}_ref`` and ``{measured}_meas``; output ``output``. States: the error
    integral (only if ``ki != 0``) and the derivative filter (only if ``kd != 0``), so a law
    without integral action has no pole at the origin.

    Parameters
    ----------
    gains : Gains
        The law's gains.
    sign : float
        +1 or −1: the sign that makes the feedback stabilising for this plant and surface.
    measured : str
        The measured signal (inputs ``{measured}_ref`` and ``{measured}_meas``).
    output : str
        Name of the output (the actuator command).
    name : str
        Name of the system.

    Examples
    --------
    >>> pi = pid_controller(Gains(kp=2.0, ki=0.5), 1.0, measured="phi", output="delta_a_cmd",
    ...                     name="roll")
    >>> pi.input_labels, pi.nstates
    (['phi_ref', 'phi_meas'], 1)
    """
    a_rows, b_rows, c_cols, states = [], [], [], []
    if gains.ki != 0.0:
        # integral of e = ref − meas
        a_rows.append(0.0)
        b_rows.append([1.0, -1.0])
        c_cols.append(gains.ki)
        states.append(f"{name}_integral")
    if gains.kd != 0.0:
        # kd·s/(tf·s+1)·y = (kd/tf)·(y − x_d) with tf·ẋ_d = y − x_d
        a_rows.append(-1.0 / gains.tf)
        b_rows.append([0.0, 1.0 / gains.tf])
        c_cols.append(gains.kd / gains.tf)
        states.append(f"{name}_derivative")
    d = [[sign * gains.kp * gains.b, -sign * (gains.kp + gains.kd / gains.tf)]]
    inputs = [f"{measured}_ref", f"{measured}_meas"]
    if not states:
        return NamedSystem(np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((1, 0)), d,
                           inputs=inputs, outputs=[output], name=name)
    return NamedSystem(np.diag(a_rows), np.array(b_rows), sign * np.array([c_cols]), d,
                       inputs=inputs, outputs=[output], states=states, name=name)


def washout_controller(gains: Gains, sign: float, *, measured: str, output: str,
                       name: str) -> NamedSystem:
    """Return the washed-out rate feedback sign·kp·tw·s/(tw·s + 1) as a named system.

    The washout passes the Dutch-roll frequencies and blocks the steady yaw rate of a turn
    (the classic yaw damper, e.g. Stevens & Lewis, *Aircraft Control and Simulation*, §4.4).

    Parameters
    ----------
    gains : Gains
        The law's gains.
    sign : float
        +1 or −1: the sign that makes the feedback stabilising for this plant and surface.
    measured : str
        The measured signal (inputs ``{measured}_ref`` and ``{measured}_meas``).
    output : str
        Name of the output (the actuator command).
    name : str
        Name of the system.

    Examples
    --------
    >>> yd = washout_controller(Gains(kp=1.0, tw=1.0), 1.0, measured="r",
    ...                         output="delta_r_cmd", name="yaw_damper")
    >>> abs(float(yd.dcgain())) < 1e-12
    True
    """
    k = sign * gains.kp
    return NamedSystem([[-1.0 / gains.tw]], [[1.0 / gains.tw]], [[-k]], [[k]],
                       inputs=[f"{measured}_meas"], outputs=[output],
                       states=[f"{name}_washout"], name=name)


def select_states(plant: NamedSystem, keep: Sequence[str]) -> NamedSystem:
    """Return the plant restricted to the states ``keep`` (pure integrators that feed nothing).

    Dropping e.g. ``y_E`` or ``psi`` removes an unobservable pole at the origin from a loop
    that does not use it; the dropped states must not feed any kept state.

    Parameters
    ----------
    plant : NamedSystem
        The aircraft's linear model with named signals.
    keep : sequence of str
        State names to keep.

    Examples
    --------
    >>> g = NamedSystem([[-1.0, 0.0], [1.0, 0.0]], [[1.0], [0.0]], [[1.0, 0.0], [0.0, 1.0]], 0,
    ...                 states=["a", "b"], outputs=["a", "b"], inputs=["u"])
    >>> select_states(g, ["a"]).state_labels
    ['a']
    """
    labels = list(plant.state_labels)
    index = [labels.index(s) for s in keep]
    dropped = [i for i in range(plant.nstates) if i not in index]
    if dropped and np.any(plant.A[np.ix_(index, dropped)] != 0.0):
        raise ValueError(f"dropped states {[labels[i] for i in dropped]} feed kept states")
    outputs = [i for i, name in enumerate(plant.output_labels)
               if not dropped or np.all(plant.C[i, dropped] == 0.0)]
    return NamedSystem(plant.A[np.ix_(index, index)], plant.B[index, :],
                       plant.C[np.ix_(outputs, index)], plant.D[outputs, :],
                       states=[labels[i] for i in index], inputs=list(plant.input_labels),
                       outputs=[plant.output_labels[i] for i in outputs], name="plant")


def drop_free_integrators(plant: NamedSystem, measured: Sequence[str]) -> NamedSystem:
    """Return the plant without the states that no state depends on and no loop measures.

    Parameters
    ----------
    plant : NamedSystem
        The aircraft's linear model with named signals.
    measured : sequence of str
        Signals the loops measure (their states are kept).

    Examples
    --------
    >>> g = NamedSystem([[-1.0, 0.0], [1.0, 0.0]], [[1.0], [0.0]], [[1.0, 0.0], [0.0, 1.0]], 0,
    ...                 states=["r", "psi"], outputs=["r", "psi"], inputs=["u"])
    >>> drop_free_integrators(g, ["r"]).state_labels
    ['r']
    """
    free = {name for i, name in enumerate(plant.state_labels)
            if not np.any(plant.A[:, i]) and name not in measured}
    return select_states(plant, [s for s in plant.state_labels if s not in free])


@dataclass(frozen=True)
class Interconnection:
    """Blocks and the external signals of a loop: the arguments of :func:`connect` (and
    of :func:`control.interconnect`, as ``inplist``/``outlist``, for the tests' second
    route)."""

    blocks: list[NamedSystem]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    name: str


def _block_diagonal(matrices: Sequence[np.ndarray]) -> np.ndarray:
    """The matrices on the diagonal of one (empty ones, 0×n or n×0, included)."""
    rows, cols = sum(m.shape[0] for m in matrices), sum(m.shape[1] for m in matrices)
    out = np.zeros((rows, cols))
    i = j = 0
    for m in matrices:
        out[i:i + m.shape[0], j:j + m.shape[1]] = m
        i, j = i + m.shape[0], j + m.shape[1]
    return out


def connect(loop: Interconnection) -> NamedSystem:
    """Join the loop's linear blocks by signal name, with its named external inputs and
    outputs.

    A block input is driven by the block output of the same name, else by the external
    input of that name, else by nothing (zero). With the blocks stacked (x, u, y of all
    blocks: ẋ = A·x + B·u, y = C·x + D·u) and the connections u = K·y + E·w, the algebraic
    loop y = (I − D·K)⁻¹·(C·x + D·E·w) is solved once (Zhou, Doyle & Glover, *Robust and
    Optimal Control*, 1996, §10.1, the star product of a feedback interconnection). State
    names are ``{block}_{state}``, as python-control names them.

    Parameters
    ----------
    loop : Interconnection
        The blocks and the loop's external inputs and outputs.

    Examples
    --------
    >>> g = NamedSystem([[-1.0]], [[1.0]], [[1.0]], 0, inputs=["u"], outputs=["y"], name="g")
    >>> e = summing_junction(["r", "-y"], "u", name="e")   # u = r − y: 1/(s + 2)
    >>> cl = connect(Interconnection([g, e], ("r",), ("y",), "cl"))
    >>> float(cl.A[0, 0]), cl.state_labels
    (-2.0, ['g_x[0]'])
    """
    blocks, inputs, outputs = loop.blocks, loop.inputs, loop.outputs
    u_labels = [label for blk in blocks for label in blk.input_labels]
    y_labels = [label for blk in blocks for label in blk.output_labels]
    producer: dict[str, int] = {}
    for j, label in enumerate(y_labels):
        if label in producer:
            raise ValueError(f"signal {label!r} is the output of two blocks")
        producer[label] = j
    for label in inputs:
        if label in producer:
            raise ValueError(f"external input {label!r} is also a block output")
    missing = [label for label in outputs if label not in producer]
    if missing:
        raise ValueError(f"no block has the output(s) {missing}")
    a, b, c, d = (_block_diagonal([np.asarray(getattr(blk, m), dtype=float) for blk in blocks])
                  for m in "ABCD")
    k = np.zeros((len(u_labels), len(y_labels)))
    e = np.zeros((len(u_labels), len(inputs)))
    column = {label: j for j, label in enumerate(inputs)}
    for i, label in enumerate(u_labels):
        if label in producer:
            k[i, producer[label]] = 1.0
        elif label in column:
            e[i, column[label]] = 1.0
    algebraic = np.eye(len(y_labels)) - d @ k
    cy = np.linalg.solve(algebraic, c)  # y = cy·x + dy·w
    dy = np.linalg.solve(algebraic, d @ e)
    rows = [producer[label] for label in outputs]
    states = [f"{blk.name}_{s}" for blk in blocks for s in blk.state_labels]
    return NamedSystem(a + b @ k @ cy, b @ (k @ dy + e), cy[rows, :], dy[rows, :],
                       inputs=list(inputs), outputs=list(outputs), states=states, name=loop.name)


def build_loop(plant: NamedSystem, feedbacks: Sequence[Feedback],
               gains: Mapping[str, Gains], actuator_lags: Mapping[str, float], *,
               break_at: str | None = None) -> NamedSystem:
    """Return the closed loop (or the loop broken at one actuator command) as a NamedSystem.

    The blocks and signals are :func:`loop_blocks`'s, joined by :func:`connect`.

    Parameters
    ----------
    plant : NamedSystem
        Named plant (inputs such as ``delta_a``; outputs including every ``measured``).
    feedbacks : sequence of Feedback
        The channel's feedback paths.
    gains : mapping
        Feedback name -> :class:`Gains`.
    actuator_lags : mapping
        Plant input name -> actuator time constant in s.
    break_at : str, optional
        A feedback name. Its controller output is then disconnected from what it drives:
        the system's only input is the signal it drives (``delta_a_cmd`` or ``phi_ref``)
        and its only output is the controller output renamed ``{name}_out``. The loop
        transfer function at that point is ``L = −G`` (all other loops closed).

    Returns
    -------
    NamedSystem
        Closed loop: inputs are the external commands ``{measured}_ref``, the input
        disturbances ``d_{input}`` and the output disturbances ``d_{measured}``; outputs are
        the plant outputs, the errors ``{measured}_error``, and actuator commands and
        positions.

    Examples
    --------
    >>> g = NamedSystem([[-1.0]], [[1.0]], [[1.0]], 0, states=["theta"], inputs=["delta_e"],
    ...                 outputs=["theta"], name="plant")
    >>> fb = [Feedback("pitch", "theta", "delta_e", 1.0)]
    >>> cl = build_loop(g, fb, {"pitch": Gains(kp=1.0, ki=1.0)}, {"delta_e": 0.05})
    >>> round(float(cl.dcgain()[list(cl.output_labels).index("theta"), 0]), 9)
    1.0
    """
    return connect(loop_blocks(plant, feedbacks, gains, actuator_lags, break_at=break_at))


def loop_blocks(plant: NamedSystem, feedbacks: Sequence[Feedback],
                gains: Mapping[str, Gains], actuator_lags: Mapping[str, float], *,
                break_at: str | None = None) -> Interconnection:
    """The blocks of :func:`build_loop`'s loop and its external inputs and outputs.

    Parameters
    ----------
    plant : NamedSystem
        The aircraft's linear model with named signals.
    feedbacks : sequence of Feedback
        The loop's feedbacks, inner first.
    gains : mapping of str to Gains
        Gains by feedback name.
    actuator_lags : mapping of str to float
        Actuator time constant (s) by plant input.
    break_at : str, optional
        Name of a feedback (or, for the LQR, a plant input) at which the loop is opened;
        default the closed loop.
    """
    blocks: list[NamedSystem] = [plant]
    driven_by_loop = {f.drives for f in feedbacks}
    inputs, outputs = [], list(plant.output_labels)
    broken = None
    for f in feedbacks:
        target = f"{f.drives}_cmd" if f.drives in plant.input_labels else f"{f.drives}_ref"
        out = f"{f.name}_out" if f.name == break_at else target
        if f.name == break_at:
            broken = (target, out)
        if f.law in ("pid", "p"):
            blocks.append(pid_controller(gains[f.name], f.sign, measured=f.measured,
                                         output=out, name=f.name))
            if f.measured not in driven_by_loop:
                inputs.append(f"{f.measured}_ref")
            blocks.append(summing_junction([f"{f.measured}_ref", f"-{f.measured}"],
                                           f"{f.measured}_error",
                                           name=f"{f.name}_error"))
            outputs.append(f"{f.measured}_error")
        else:
            blocks.append(washout_controller(gains[f.name], f.sign, measured=f.measured,
                                             output=out, name=f.name))
        # sensor sees the plant output plus the output disturbance d_{measured}
        blocks.append(summing_junction([f.measured, f"d_{f.measured}"],
                                       f"{f.measured}_disturbed",
                                       name=f"{f.name}_output_sum"))
        blocks.append(first_order_lag(f.sensor_lag, input=f"{f.measured}_disturbed",
                                      output=f"{f.measured}_meas", name=f"{f.name}_sensor"))
        inputs.append(f"d_{f.measured}")
    for u in plant.input_labels:
        # the input disturbance d_u enters every plant input, driven or not
        blocks.append(summing_junction([f"{u}_act", f"d_{u}"], u, name=f"{u}_sum"))
        inputs.append(f"d_{u}")
        if u in driven_by_loop:
            blocks.append(first_order_lag(actuator_lags[u], input=f"{u}_cmd",
                                          output=f"{u}_act", name=f"{u}_actuator"))
            outputs += [f"{u}_cmd", f"{u}_act"]
    if broken is not None:
        return Interconnection(blocks, (broken[0],), (broken[1],), f"open_{break_at}")
    return Interconnection(blocks, tuple(inputs), tuple(outputs), "closed_loop")
