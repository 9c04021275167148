"""Step, impulse and initial-condition responses over horizons chosen from the modes.

Two windows per model: a short one that resolves the fast modes (short period; roll and
Dutch roll) and a long one that covers the slow ones (phugoid; spiral); and one window per
mode (:func:`mode_windows`), which is what the figures use, so that a 0.5 s roll
subsidence is not drawn in the same 60 s as a 3 s Dutch roll. Each mode's
characteristic time is max(1/|σ|, period); a root with |σ| below 1e-5 of the largest |λ|
and no oscillation is marginal and sets no horizon (the student report's 10⁶-second plots came from
a −1.3e-6 1/s root). The characteristic times are split at their largest ratio gap. A
divergent mode caps both windows at ten of its doubling times (growth ×1000): beyond that
the linear response is that mode alone (the bare F-104A's Dutch roll hides its spiral).

Responses are exact for piecewise-constant input: the model is discretized once with the
matrix exponential of the augmented matrix [[Ã, b̃], [0, 0]] (Van Loan, IEEE TAC 23, 1978).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from smallpert.analysis.linear.exponential import matrix_exponential
from smallpert.analysis.linear.modes import Mode, ModeSet
from smallpert.analysis.linear.statespace import LinearModel

__all__ = ["Horizons", "ModeWindow", "Response", "characteristic_times", "choose_horizons",
           "impulse_response", "initial_response", "mode_window_length", "mode_windows",
           "nice_ceiling", "step_response"]

FloatArray = npt.NDArray[np.float64]

MARGINAL_FRACTION = 1e-5
HORIZON_FACTOR = 4.0  # characteristic times per window: e^-4 ≈ 2% of an envelope left
MINIMUM_GAP = 5.0  # a ratio of characteristic times below this keeps one cluster
DOUBLINGS = 10  # a divergent mode may grow 2^10 ≈ 1000 times within a window
PERIODS_SHOWN = 6  # an oscillatory mode's window holds at most this many periods


@dataclass(frozen=True)
class Horizons:
    """Short and long response windows (s), the modes that set them, and any cap.

    ``limited_by`` names the divergent mode whose doubling time capped a window, if any.
    """

    short: float
    long: float
    short_modes: tuple[str, ...]
    long_modes: tuple[str, ...]
    limited_by: str | None = None


@dataclass(frozen=True)
class ModeWindow:
    """The response window (s) of one mode; ``limited_by`` names a divergent mode that capped it."""

    mode: str
    horizon: float
    limited_by: str | None = None


@dataclass(frozen=True)
class Response:
    """A simulated response: time (s), outputs by name (their units), and what drove it."""

    kind: str
    input: str | None
    time: FloatArray
    outputs: dict[str, FloatArray]


def characteristic_times(modes: ModeSet) -> list[tuple[float, str]]:
    """Return (time, mode name) for each root that is not marginal, ascending.

    Parameters
    ----------
    modes : ModeSet
        Named modes of one model (:func:`~smallpert.analysis.linear.modes.modes_of`).

    Examples
    --------
    >>> import numpy as np
    >>> from smallpert.analysis.linear.modes import identify_modes
    >>> m = identify_modes(np.eye(2), np.diag([-1.0, -0.01]), ("a", "b"), 1.0)
    >>> [round(t) for t, _ in characteristic_times(m)]
    [1, 100]
    """
    scale = max((abs(z) for mode in modes for z in mode.eigenvalues), default=1.0)
    times = []
    for mode in modes:
        for z in mode.eigenvalues:
            if z.imag < 0:
                continue
            period = 2 * math.pi / z.imag if z.imag > 0 else 0.0
            if abs(z.real) <= MARGINAL_FRACTION * scale:
                if period:
                    times.append((period, mode.name))
                continue
            times.append((max(1.0 / abs(z.real), period), mode.name))
    return sorted(times)


def nice_ceiling(x: float) -> float:
    """Round up to 1, 1.5, 2, 3, 4, 5, 6 or 8 times a power of ten.

    Parameters
    ----------
    x : float
        A positive number.

    Examples
    --------
    >>> nice_ceiling(17.3), nice_ceiling(4900.0)
    (20.0, 5000.0)
    """
    power = 10.0 ** math.floor(math.log10(x))
    for step in (1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0):
        if x <= step * power * (1 + 1e-12):
            return step * power
    return 10.0 * power


def choose_horizons(modes: ModeSet) -> Horizons:
    """Return the short and long windows for a model's modes.

    Parameters
    ----------
    modes : ModeSet
        Named modes of one model (:func:`~smallpert.analysis.linear.modes.modes_of`).

    Examples
    --------
    >>> import numpy as np
    >>> from smallpert.analysis.linear.modes import identify_modes
    >>> m = identify_modes(np.eye(3), np.diag([-2.0, -0.01, -1e-9]), ("a", "b", "c"), 1.0)
    >>> h = choose_horizons(m)
    >>> h.short, h.long
    (2.0, 400.0)
    """
    times = characteristic_times(modes)
    if not times:
        return Horizons(10.0, 100.0, (), ())
    values = [t for t, _ in times]
    ratios = [values[i + 1] / values[i] for i in range(len(values) - 1)]
    split = len(values)
    if ratios and max(ratios) >= MINIMUM_GAP:
        split = int(np.argmax(ratios)) + 1
    fast, slow = times[:split], times[split:] or times[:split]
    short = nice_ceiling(HORIZON_FACTOR * fast[-1][0])
    long = nice_ceiling(HORIZON_FACTOR * slow[-1][0])
    limited_by = None
    growth = max(((z.real, m.name) for m in modes for z in m.eigenvalues
                  if m.status == "divergent"), default=None)
    if growth is not None:
        cap = nice_ceiling(DOUBLINGS * math.log(2) / growth[0])
        if cap < long:
            limited_by = growth[1]
        short, long = min(short, cap), min(long, cap)
    return Horizons(short, long, tuple(dict.fromkeys(n for _, n in fast)),
                    tuple(dict.fromkeys(n for _, n in slow)), limited_by)


def mode_window_length(mode: Mode) -> float | None:
    """Return the uncapped window (s) that shows one mode, or None for a neutral mode.

    A real root: four time constants (e^-4 ≈ 2 % of a subsidence left, or growth e^4 ≈ 55
    of a divergence). An oscillation: four envelope time constants, but at most
    :data:`PERIODS_SHOWN` periods, so that a lightly damped or slowly divergent pair (the
    F-104A's Dutch roll, 1/σ = 14 s, period 3 s) shows its oscillation, not its growth.

    Parameters
    ----------
    mode : Mode
        One named mode.

    Examples
    --------
    >>> import numpy as np
    >>> from smallpert.analysis.linear.modes import identify_modes
    >>> roll = identify_modes(np.eye(1), -np.eye(1) * 1.86, ("p",), 1.0).modes[0]
    >>> round(mode_window_length(roll), 3)
    2.151
    """
    if mode.status == "neutral":
        return None
    sigmas = [abs(z.real) for z in mode.eigenvalues]
    if mode.period is None:
        slowest = min(sigmas)
        return HORIZON_FACTOR / slowest if slowest > 0 else None
    envelope = HORIZON_FACTOR / max(sigmas) if max(sigmas) > 0 else math.inf
    return min(envelope, PERIODS_SHOWN * mode.period)


def mode_windows(modes: ModeSet) -> tuple[ModeWindow, ...]:
    """Return one response window per mode that is not neutral, in the order of ``modes``.

    Each window is :func:`mode_window_length` rounded up by :func:`nice_ceiling`, capped at
    :data:`DOUBLINGS` doubling times of the fastest-growing divergent mode of the set (past
    that the response is that mode alone).

    Parameters
    ----------
    modes : ModeSet
        Named modes of one model (:func:`~smallpert.analysis.linear.modes.modes_of`).

    Examples
    --------
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> from smallpert.analysis.linear.modes import identify_modes
    >>> from smallpert.analysis.linear.statespace import lateral_model
    >>> lat = lateral_model(load_aircraft("f104a").condition())
    >>> for w in mode_windows(identify_modes(lat.M, lat.A, lat.states, lat.airspeed)):
    ...     print(w.mode, w.horizon, w.limited_by)
    roll 3.0 None
    dutch roll 20.0 None
    spiral 100.0 dutch roll
    """
    growth = max(((max(z.real for z in m.eigenvalues), m.name) for m in modes
                  if m.status == "divergent"), default=None)
    cap = nice_ceiling(DOUBLINGS * math.log(2) / growth[0]) if growth else math.inf
    windows = []
    for mode in modes:
        length = mode_window_length(mode)
        if length is None or not math.isfinite(length):
            continue
        horizon = nice_ceiling(length)
        if horizon > cap and growth is not None:
            windows.append(ModeWindow(mode.name, cap, growth[1]))
        else:
            windows.append(ModeWindow(mode.name, horizon))
    return tuple(windows)


def _discretize(a_tilde: FloatArray, b_tilde: FloatArray, dt: float
                ) -> tuple[FloatArray, FloatArray]:
    n, m = b_tilde.shape
    augmented = np.zeros((n + m, n + m))
    augmented[:n, :n], augmented[:n, n:] = a_tilde, b_tilde
    exponential = matrix_exponential(augmented * dt)
    return exponential[:n, :n], exponential[:n, n:]


def _simulate(model: LinearModel, x0: FloatArray, u: FloatArray, horizon: float, points: int
              ) -> tuple[FloatArray, FloatArray]:
    time = np.linspace(0.0, horizon, points)
    phi, gamma = _discretize(model.state_matrix(), model.input_matrix(), time[1] - time[0])
    x = np.empty((points, len(x0)))
    x[0] = x0
    forcing = gamma @ u
    for k in range(points - 1):
        x[k + 1] = phi @ x[k] + forcing
    return time, x


def _outputs(model: LinearModel, x: FloatArray, u: FloatArray) -> dict[str, FloatArray]:
    y = x @ model.C.T + model.D @ u
    return {name: y[:, k] for k, name in enumerate(model.outputs)}


def step_response(model: LinearModel, input_name: str, horizon: float, *, amplitude: float = 1.0,
                  points: int = 801) -> Response:
    """Return the response to a step of ``amplitude`` (input units) at t = 0 from trim.

    Parameters
    ----------
    model : LinearModel
        The implicit model M·ẋ = A·x + B·u, y = C·x + D·u.
    input_name : str
        Input that is excited (one of ``model.inputs``).
    horizon : float
        Length of the response, s.
    amplitude : float, default 1.0
        Size of the input, in the input's unit.
    points : int, default 801
        Number of time samples from 0 to ``horizon``.

    Examples
    --------
    >>> import numpy as np
    >>> from smallpert.analysis.linear.statespace import LinearModel
    >>> m = LinearModel("lag", np.eye(1), -np.eye(1), np.ones((1, 1)), np.ones((1, 1)),
    ...                 np.zeros((1, 1)), ("x",), ("u",), ("x",), {}, 1.0)
    >>> round(float(step_response(m, "u", 5.0).outputs["x"][-1]), 4)
    0.9933
    """
    u = np.zeros(len(model.inputs))
    u[model.inputs.index(input_name)] = amplitude
    time, x = _simulate(model, np.zeros(len(model.states)), u, horizon, points)
    return Response("step", input_name, time, _outputs(model, x, u))


def impulse_response(model: LinearModel, input_name: str, horizon: float, *, amplitude: float = 1.0,
                     points: int = 801) -> Response:
    """Return the response to a unit-area impulse (input units · s) at t = 0.

    Parameters
    ----------
    model : LinearModel
        The implicit model M·ẋ = A·x + B·u, y = C·x + D·u.
    input_name : str
        Input that is excited (one of ``model.inputs``).
    horizon : float
        Length of the response, s.
    amplitude : float, default 1.0
        Size of the input, in the input's unit times s (the area).
    points : int, default 801
        Number of time samples from 0 to ``horizon``.

    Examples
    --------
    >>> import numpy as np
    >>> from smallpert.analysis.linear.statespace import LinearModel
    >>> m = LinearModel("lag", np.eye(1), -np.eye(1), np.ones((1, 1)), np.ones((1, 1)),
    ...                 np.zeros((1, 1)), ("x",), ("u",), ("x",), {}, 1.0)
    >>> round(float(impulse_response(m, "u", 1.0).outputs["x"][-1]), 4)
    0.3679
    """
    j = model.inputs.index(input_name)
    x0 = amplitude * model.input_matrix()[:, j]
    zero = np.zeros(len(model.inputs))
    time, x = _simulate(model, x0, zero, horizon, points)
    return Response("impulse", input_name, time, _outputs(model, x, zero))


def initial_response(model: LinearModel, x0: dict[str, float], horizon: float, *, points: int = 801
                     ) -> Response:
    """Return the free response from initial perturbations ``x0`` (state name -> value).

    Parameters
    ----------
    model : LinearModel
        The implicit model M·ẋ = A·x + B·u, y = C·x + D·u.
    x0 : dict of str to float
        Initial perturbation per state name, in the states' units; states left out start at 0.
    horizon : float
        Length of the response, s.
    points : int, default 801
        Number of time samples from 0 to ``horizon``.

    Examples
    --------
    >>> import numpy as np
    >>> from smallpert.analysis.linear.statespace import LinearModel
    >>> m = LinearModel("lag", np.eye(1), -np.eye(1), np.ones((1, 1)), np.ones((1, 1)),
    ...                 np.zeros((1, 1)), ("x",), ("u",), ("x",), {}, 1.0)
    >>> round(float(initial_response(m, {"x": 2.0}, 1.0).outputs["x"][-1]), 4)
    0.7358
    """
    state = np.array([float(x0.get(s, 0.0)) for s in model.states])
    zero = np.zeros(len(model.inputs))
    time, x = _simulate(model, state, zero, horizon, points)
    return Response("initial", None, time, _outputs(model, x, zero))
