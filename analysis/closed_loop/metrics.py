"""Closed-loop figures of merit: poles, margins, step timing, bandwidth, errors, peaks.

Margins are read off the loop transfer function L(s) broken at one controller output with
all other loops closed (loop-at-a-time margins); every gain-margin crossing is confirmed
by the eigenvalues of the loop closed with its gain scaled just below and just above it,
so that a crossing that does not change stability (the ω → 0 asymptote of an integrating
loop, which python-control reports as a gain margin of −300 dB) is not a margin.
Steady-state errors come from two routes: the final-value theorem on the closed-loop
transfer function (its DC gain, −C·A⁻¹·B + D) and the state at the end of a long step
response by the matrix exponential. Step timing, the disturbance peak and the bandwidth
come from the closed loop's modes (:mod:`smallpert.analysis.closed_loop.modal`), evaluated until the
slowest mode has decayed, so that a peak is the true maximum, not the value at the end of
a plotting window. A figure of an unstable loop does not exist (``None``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.optimize
from numpy.typing import NDArray

from smallpert.analysis.closed_loop.modal import (
    Modes,
    decompose,
    frequency_response,
    step_response,
    transfer_polynomials,
)
from smallpert.analysis.closed_loop.system import NamedSystem

__all__ = ["LoopEvaluation", "Margins", "Peak", "StepMetrics", "bandwidth",
           "closed_loop_poles", "crossing_frequencies", "dc_gain", "evaluate_loop",
           "loop_margins", "peak_response", "simulated_final_value", "step_metrics"]

#: A gain-margin crossing beyond ±120 dB is the loop opened (or its gain made a million
#: times larger), not a margin.
GAIN_MARGIN_LIMIT_DB = 120.0


@dataclass(frozen=True)
class Margins:
    """Classical stability margins of one loop transfer function.

    Attributes
    ----------
    gain_margin_db : float
        Factor (in dB, > 0) by which the loop gain may be raised before instability;
        ``inf`` if no raise destabilises (no crossing).
    lower_gain_margin_db : float
        Factor (in dB, < 0) by which it may be lowered (open-loop unstable loops need a
        minimum gain); ``-inf`` if none.
    phase_margin_deg : float
        Smallest phase margin over all gain crossovers, deg; ``inf`` if |L| never crosses 1.
    delay_margin_s : float
        Smallest pure delay that destabilises: min over gain crossovers of PM/ω, s.
    gain_crossover_rad_s : float
        Gain-crossover frequency of the smallest phase margin, rad/s (``nan`` if none).
    phase_crossover_rad_s : float
        Phase-crossover frequency of the upward gain margin, rad/s (``nan`` if none).
    """

    gain_margin_db: float
    lower_gain_margin_db: float
    phase_margin_deg: float
    delay_margin_s: float
    gain_crossover_rad_s: float
    phase_crossover_rad_s: float


def _stable_with_gain(loop: NamedSystem, k: float) -> bool:
    """Whether 1 + k·L = 0 has all its roots in the left half plane (negative feedback)."""
    a, b, c, d = (np.asarray(m, dtype=float) for m in (loop.A, loop.B, loop.C, loop.D))
    denominator = 1.0 + k * d[0, 0]
    if denominator == 0.0:
        return False
    closed = a - k * (b @ c) / denominator
    return bool(np.all(np.linalg.eigvals(closed).real < 0.0))


def crossing_frequencies(loop: NamedSystem) -> tuple[NDArray[np.float64], ...]:
    """(gains, phase margins in deg, phase-crossover and gain-crossover frequencies in rad/s)
    of the SISO loop transfer function L = n(s)/d(s), from polynomial roots.

    L(jω) is real where Im[n(jω)·d(−jω)] = 0 and |L(jω)| = 1 where |n(jω)|² − |d(jω)|² = 0;
    the real non-negative (positive for the gain crossover) roots of these two polynomials
    in ω are the crossings. A phase crossing is kept where L(jω) ≤ 0 (on the negative real
    axis; the gain margin there is 1/|L|), and the phase margin at a gain crossing is
    ∠L − 180° (mod 360°). Every step is python-control's ``stability_margins`` (version
    0.10, polynomial method), so the figures are the same to the last digit; the tests
    compare the two.

    Parameters
    ----------
    loop : NamedSystem
        The SISO loop transfer function L (the loop broken at one point).

    Examples
    --------
    >>> a = [[-1.0, 1.0, 0.0], [0.0, -1.0, 1.0], [0.0, 0.0, -1.0]]   # L = 4/(s+1)^3
    >>> gm, pm, w_pc, w_gc = crossing_frequencies(
    ...     NamedSystem(a, [[0.0], [0.0], [4.0]], [[1.0, 0.0, 0.0]], 0,
    ...                 inputs=["u"], outputs=["y"]))
    >>> round(float(gm[0]), 6), round(float(w_pc[0]) ** 2, 9)   # |L(j√3)| = 1/2 at 180°
    (2.0, 3.0)
    """
    num, den = transfer_polynomials(np.asarray(loop.A, dtype=float),
                                    np.asarray(loop.B, dtype=float)[:, 0],
                                    np.asarray(loop.C, dtype=float)[0],
                                    float(np.asarray(loop.D, dtype=float)[0, 0]))
    num, den = np.trim_zeros(num, "f"), np.trim_zeros(den, "f")
    num, den = (p if p.size else np.zeros(1) for p in (num, den))
    num_iw = 1j ** np.arange(len(num) - 1, -1, -1) * num
    den_iw = 1j ** np.arange(len(den) - 1, -1, -1) * den

    def square(p: NDArray[np.complex128]) -> NDArray[np.float64]:
        return np.real(np.polymul(p, p.conj()))

    def at(w: NDArray[np.float64]) -> NDArray[np.complex128]:
        s = np.atleast_1d(1j * w).astype(complex)
        with np.errstate(all="ignore"):  # a pole on the axis gives inf: no margin there
            return np.polyval(num, s) / np.polyval(den, s)  # type: ignore[return-value]

    imaginary = np.polysub(np.polymul(num_iw.imag, den_iw.real),  # type: ignore[var-annotated]
                           np.polymul(num_iw.real, den_iw.imag))
    w_180 = np.roots(imaginary)
    w_180 = np.real(w_180[np.isreal(w_180)])
    w_180 = w_180[w_180 >= 0.0]
    response_180 = at(w_180)
    keep = response_180 <= 0.0  # numpy orders complex numbers by real part first
    w_180, response_180 = w_180[keep], response_180[keep]
    order = np.argsort(w_180)
    w_180, response_180 = w_180[order], response_180[order]
    w_c = np.roots(np.polysub(square(num_iw), square(den_iw)))
    w_c = np.real(w_c[np.isreal(w_c)])
    w_c = np.sort(w_c[w_c > 0.0])
    with np.errstate(all="ignore"):  # |L| = 0 gives an infinite gain margin
        gains = 1.0 / np.abs(response_180)
    phases = np.remainder(np.angle(at(w_c), deg=True), 360.0) - 180.0
    return gains, phases, w_180, w_c


def loop_margins(loop: NamedSystem) -> Margins:
    """Return the gain, phase and delay margins of a SISO loop transfer function L.

    The crossings are :func:`crossing_frequencies`' (python-control's
    ``stability_margins(loop, returnall=True)``, which the tests compare); keeps
    the gain-margin crossings that change the closed loop's stability (checked by
    eigenvalues at 0.999 and 1.001 times the crossing gain, within ±120 dB) and, among
    them, the nearest upward and downward ones; the smallest phase and delay margins.

    Parameters
    ----------
    loop : NamedSystem
        The SISO loop transfer function L (the loop broken at one point).

    Examples
    --------
    >>> import control as ct
    >>> m = loop_margins(ct.ss(ct.tf([4.0], [1.0, 3.0, 3.0, 1.0])))   # 4/(s+1)^3
    >>> round(m.gain_margin_db, 3), round(m.phase_margin_deg, 2)
    (6.021, 27.14)
    """
    gm, pm, w_pc, w_gc = crossing_frequencies(loop)
    upper, lower, phase_w = math.inf, -math.inf, math.nan
    for k, w in zip(gm, w_pc, strict=False):
        if not (math.isfinite(k) and k > 0.0):
            continue
        k_db = 20.0 * math.log10(k)
        if abs(k_db) > GAIN_MARGIN_LIMIT_DB:
            continue
        if _stable_with_gain(loop, 0.999 * k) == _stable_with_gain(loop, 1.001 * k):
            continue  # the locus touches the axis and returns: not a stability boundary
        if k_db > 0.0 and k_db < upper:
            upper, phase_w = k_db, float(w)
        elif k_db < 0.0:
            lower = max(lower, k_db)
    # Phase margin at a gain crossover: the smallest phase change, lag or lead, that puts
    # L(jω) on −1 (an open-loop unstable loop can have crossings where lead destabilises).
    # Delay margin: a delay τ only adds lag ωτ, so it needs the lag (PM mod 360°) at each
    # crossing.
    finite = np.isfinite(pm) & np.isfinite(w_gc)
    pm, w_gc = pm[finite], w_gc[finite]
    if pm.size:
        wrapped = (pm + 180.0) % 360.0 - 180.0
        i = int(np.argmin(np.abs(wrapped)))
        phase_margin, w_cross = float(abs(wrapped[i])), float(w_gc[i])
        lag = np.radians(pm % 360.0)
        delay = float(np.min(lag / w_gc)) if np.all(w_gc > 0) else 0.0
    else:
        phase_margin, w_cross, delay = math.inf, math.nan, math.inf
    return Margins(upper, lower, phase_margin, delay, w_cross, phase_w)


@dataclass(frozen=True)
class StepMetrics:
    """Timing of a step response: rise (10–90 %), settling (2 %), overshoot (%), and the
    peak's value (plant units per unit step) and time (s)."""

    rise_time_s: float
    settling_time_s: float
    overshoot_percent: float
    peak: float
    peak_time_s: float


def _grid(end: float) -> NDArray[np.float64]:
    """Times from 0 to ``end``: geometric (0.2 % steps) so fast and slow modes are resolved."""
    return np.concatenate([[0.0], np.geomspace(min(1e-3, end / 10.0), end, 8000)])


def _window(modes: Modes, horizon: float) -> float:
    """Long enough for the slowest mode to decay to e^-12 (or the horizon if longer)."""
    slowest = float(np.min(np.abs(modes.eigenvalues.real))) if modes.eigenvalues.size else 1.0
    return max(horizon, 12.0 / max(slowest, 1e-9))


def _subsystem(system: NamedSystem, input: str, output: str
               ) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
    i = list(system.input_labels).index(input)
    o = list(system.output_labels).index(output)
    return np.asarray(system.B)[:, i], np.asarray(system.C)[o], float(np.asarray(system.D)[o, i])


def _refine_maximum(f, t: NDArray[np.float64], values: NDArray[np.float64]) -> tuple[float, float]:
    """(time, value) of the maximum of the continuous f near the grid maximum."""
    i = int(np.argmax(values))
    if i == 0 or i == t.size - 1:
        return float(t[i]), float(values[i])
    found = scipy.optimize.minimize_scalar(lambda x: -float(f(np.array([x]))[0]),
                                           bounds=(t[i - 1], t[i + 1]), method="bounded",
                                           options={"xatol": 1e-9 * max(t[i], 1.0)})
    if -found.fun >= values[i]:
        return float(found.x), float(-found.fun)
    return float(t[i]), float(values[i])


def step_metrics(closed_loop: NamedSystem, command: str, output: str,
                 horizon: float, modes: Modes | None = None) -> StepMetrics | None:
    """Rise and settling time, overshoot and peak of ``output`` after a unit step in
    ``command``; None for an unstable loop (or one whose output does not move).

    Rise and settling times are interpolated between samples of a geometric time grid
    (0.2 % steps) that runs until the slowest mode has decayed; the peak is refined on the
    continuous response.

    Parameters
    ----------
    closed_loop : NamedSystem
        The closed loop with named signals.
    command : str
        The command input (a unit step).
    output : str
        The commanded output.
    horizon : float
        Shortest window, s (extended until the slowest mode has decayed).
    modes : Modes, optional
        The eigen-decomposition of ``closed_loop.A``, when the caller has it already.

    Examples
    --------
    >>> import control as ct
    >>> g = ct.ss(ct.tf([1.0], [1.0, 1.0], inputs="r", outputs="y"))
    >>> m = step_metrics(g, "r", "y", 20.0)
    >>> round(m.rise_time_s, 3), m.overshoot_percent
    (2.197, 0.0)
    """
    modes = decompose(closed_loop.A) if modes is None else modes
    if not modes.abscissa < 0.0:
        return None
    b, c, d = _subsystem(closed_loop, command, output)
    final = float(c @ -np.linalg.solve(modes.a, b) + d)
    if final == 0.0 or not math.isfinite(final):
        return None
    t = _grid(_window(modes, horizon))
    y = step_response(modes, b, c, d, t) / final  # normalised: 1 in steady state

    def response(x: NDArray[np.float64]) -> NDArray[np.float64]:
        return step_response(modes, b, c, d, x) / final

    def first_crossing(level: float) -> float:
        above = np.flatnonzero(y >= level)
        if not above.size:
            return math.nan
        i = int(above[0])
        if i == 0:
            return 0.0
        return float(t[i - 1] + (level - y[i - 1]) / (y[i] - y[i - 1]) * (t[i] - t[i - 1]))

    rise = first_crossing(0.9) - first_crossing(0.1)
    outside = np.flatnonzero(np.abs(y - 1.0) > 0.02)
    if not outside.size:
        settling = 0.0
    else:
        i = int(outside[-1])
        if i == t.size - 1:
            settling = math.nan
        else:
            excess0, excess1 = abs(y[i] - 1.0) - 0.02, abs(y[i + 1] - 1.0) - 0.02
            settling = float(t[i] + excess0 / (excess0 - excess1) * (t[i + 1] - t[i]))
    peak_time, peak = _refine_maximum(response, t, y)
    return StepMetrics(rise, settling, max(0.0, 100.0 * (peak - 1.0)), peak * final, peak_time)


@dataclass(frozen=True)
class Peak:
    """The largest |y| of a response (plant units) and when it occurs (s)."""

    value: float
    time_s: float


def peak_response(closed_loop: NamedSystem, input: str, output: str, step: float,
                  horizon: float, modes: Modes | None = None) -> Peak | None:
    """The true peak of |output| after a step of size ``step`` in ``input``, over the
    whole response (until the slowest mode has decayed); None for an unstable loop.

    Parameters
    ----------
    closed_loop : NamedSystem
        The closed loop with named signals.
    input, output : str
        The channel's signal names.
    step : float
        Size of the step, in the input's unit.
    horizon : float
        Shortest window searched, s (extended until the slowest mode has decayed).
    modes : Modes, optional
        The eigen-decomposition of ``closed_loop.A``, when the caller has it already.

    Examples
    --------
    >>> import control as ct   # y = 2(e^-t - e^-2t): peak 0.5 at t = ln 2
    >>> g = ct.ss(ct.tf([2.0, 0.0], [1.0, 3.0, 2.0], inputs="d", outputs="y"))
    >>> p = peak_response(g, "d", "y", 1.0, 10.0)
    >>> round(p.value, 9), round(p.time_s, 6)
    (0.5, 0.693147)
    """
    modes = decompose(closed_loop.A) if modes is None else modes
    if not modes.abscissa < 0.0:
        return None
    b, c, d = _subsystem(closed_loop, input, output)
    t = _grid(_window(modes, horizon))
    y = np.abs(step * step_response(modes, b, c, d, t))

    def response(x: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.abs(step * step_response(modes, b, c, d, x))

    time, value = _refine_maximum(response, t, y)
    return Peak(value, time)


def bandwidth(closed_loop: NamedSystem, command: str, output: str,
              modes: Modes | None = None) -> float | None:
    """The −3 dB bandwidth of command → output: the lowest frequency where |T(jω)| falls
    to |T(0)|/√2 (rad/s); None for an unstable loop or one with T(0) = 0, inf if it never
    falls that far below 1000 rad/s.

    Parameters
    ----------
    closed_loop : NamedSystem
        The closed loop with named signals.
    command : str
        The command input.
    output : str
        The commanded output.
    modes : Modes, optional
        The eigen-decomposition of ``closed_loop.A``, when the caller has it already.

    Examples
    --------
    >>> import control as ct
    >>> round(bandwidth(ct.ss(ct.tf([2.0], [1.0, 2.0], inputs="r", outputs="y")), "r", "y"), 9)
    2.0
    """
    modes = decompose(closed_loop.A) if modes is None else modes
    if not modes.abscissa < 0.0:
        return None
    b, c, d = _subsystem(closed_loop, command, output)
    level = abs(float(c @ -np.linalg.solve(modes.a, b) + d)) / math.sqrt(2.0)
    if level == 0.0 or not math.isfinite(level):
        return None
    w = np.logspace(-5.0, 3.0, 2001)
    magnitude = np.abs(frequency_response(modes, b, c, d, w))
    below = np.flatnonzero(magnitude < level)
    if not below.size:
        return math.inf
    i = int(below[0])
    if i == 0:
        return float(w[0])

    def gap(log_w: float) -> float:
        return float(np.abs(frequency_response(modes, b, c, d, np.array([math.exp(log_w)]))[0])
                     - level)

    return float(math.exp(scipy.optimize.brentq(gap, math.log(w[i - 1]), math.log(w[i]),
                                                xtol=1e-12)))


def dc_gain(system: NamedSystem, input: str, output: str) -> float:
    """Return the DC gain −C·A⁻¹·B + D from ``input`` to ``output`` (final-value theorem).

    Parameters
    ----------
    system : NamedSystem
        A system with named signals.
    input, output : str
        The channel's signal names.

    Examples
    --------
    >>> import control as ct
    >>> dc_gain(ct.ss(ct.tf([2.0], [1.0, 4.0], inputs="u", outputs="y")), "u", "y")
    0.5
    """
    b, c, d = _subsystem(system, input, output)
    return float(c @ -np.linalg.solve(np.asarray(system.A, dtype=float), b) + d)


def simulated_final_value(system: NamedSystem, input: str, output: str,
                          horizon: float) -> float:
    """Return ``output`` at t = ``horizon`` after a unit step in ``input`` from rest.

    The state is propagated exactly by the matrix exponential of the augmented system
    [[A, b], [0, 0]] (Van Loan, IEEE TAC 23(3), 1978), independently of the DC gain.

    Parameters
    ----------
    system : NamedSystem
        A system with named signals.
    input, output : str
        The channel's signal names.
    horizon : float
        Time of the value, s.

    Examples
    --------
    >>> import control as ct
    >>> round(simulated_final_value(ct.ss(ct.tf([2.0], [1.0, 4.0], inputs="u", outputs="y")),
    ...                             "u", "y", 10.0), 6)
    0.5
    """
    b, c, d = _subsystem(system, input, output)
    a = np.asarray(system.A, dtype=float)
    n = a.shape[0]
    augmented = np.zeros((n + 1, n + 1))
    augmented[:n, :n], augmented[:n, n] = a, b
    state = scipy.linalg.expm(augmented * horizon)[:n, n]
    return float(c @ state + d)


def closed_loop_poles(system: NamedSystem) -> NDArray[np.complex128]:
    """Return the closed-loop poles sorted by real part, rightmost last.

    Parameters
    ----------
    system : NamedSystem
        A system with named signals.

    Examples
    --------
    >>> import control as ct
    >>> closed_loop_poles(ct.ss([[-1.0, 0.0], [0.0, -2.0]], [[1.0], [1.0]], [[1.0, 1.0]], 0))
    array([-2.+0.j, -1.+0.j])
    """
    poles = np.linalg.eigvals(np.asarray(system.A, dtype=float)).astype(complex)
    return poles[np.lexsort((poles.imag, poles.real))]


@dataclass(frozen=True)
class LoopEvaluation:
    """Every figure of merit of one closed loop for one command and one disturbance.

    Steady-state errors are in plant units for the given step sizes: the command error is
    ``step − y(∞)`` after a command step, the disturbance error is ``y(∞)`` after a step at
    the plant input with no command; ``*_fvt`` from the DC gain (final-value theorem),
    ``*_simulated`` from the matrix exponential at the end of the response window (16
    time constants of the slowest pole, or the horizon if longer). The disturbance peak is
    the largest |y| after the disturbance step (plant units). For an unstable loop every
    figure but the poles and ``stable`` is None, and so are the margins.
    """

    poles: NDArray[np.complex128]
    stable: bool
    slowest_time_constant_s: float | None
    margins: dict[str, Margins]
    step: StepMetrics | None
    bandwidth_rad_s: float | None
    steady_state_error_command_fvt: float | None
    steady_state_error_command_simulated: float | None
    steady_state_error_disturbance_fvt: float | None
    steady_state_error_disturbance_simulated: float | None
    disturbance_peak: Peak | None


def evaluate_loop(closed_loop: NamedSystem, opened: dict[str, NamedSystem], *,
                  command: str, output: str, disturbance: str, command_step: float,
                  disturbance_step: float, horizon: float) -> LoopEvaluation:
    """Return poles, loop-at-a-time margins, step timing, bandwidth, errors and peak.

    Parameters
    ----------
    closed_loop : NamedSystem
        Closed loop with named inputs ``command`` and ``disturbance`` and output ``output``.
    opened : dict
        Break point name -> G with L = −G (see
        :func:`smallpert.analysis.closed_loop.loops.build_loop`).
    command, output, disturbance : str
        Signal names.
    command_step, disturbance_step : float
        Step sizes in plant units.
    horizon : float
        Shortest response window, s.

    Examples
    --------
    >>> import control as ct
    >>> from smallpert.analysis.closed_loop.loops import Feedback, Gains, build_loop
    >>> g = ct.ss([[-1.0]], [[1.0]], [[1.0]], 0, states=["theta"], inputs=["delta_e"],
    ...           outputs=["theta"], name="plant")
    >>> fb = [Feedback("pitch", "theta", "delta_e", 1.0)]
    >>> gains, lags = {"pitch": Gains(kp=1.0, ki=1.0)}, {"delta_e": 0.05}
    >>> ev = evaluate_loop(build_loop(g, fb, gains, lags),
    ...                    {"pitch": build_loop(g, fb, gains, lags, break_at="pitch")},
    ...                    command="theta_ref", output="theta", disturbance="d_delta_e",
    ...                    command_step=1.0, disturbance_step=1.0, horizon=30.0)
    >>> ev.stable, abs(ev.steady_state_error_command_fvt) < 1e-12
    (True, True)
    """
    poles = closed_loop_poles(closed_loop)
    stable = bool(poles.size and np.all(np.isfinite(poles)) and np.all(poles.real < 0.0))
    if not stable:
        return LoopEvaluation(poles, False, None, {}, None, None, None, None, None, None, None)
    modes = decompose(closed_loop.A)
    slowest = 1.0 / float(np.min(np.abs(poles.real)))
    margins = {name: loop_margins(-g) for name, g in opened.items()}
    t_end = max(horizon, 16.0 * slowest)
    return LoopEvaluation(
        poles, True, slowest, margins,
        step_metrics(closed_loop, command, output, horizon, modes),
        bandwidth(closed_loop, command, output, modes),
        command_step * (1.0 - dc_gain(closed_loop, command, output)),
        command_step * (1.0 - simulated_final_value(closed_loop, command, output, t_end)),
        disturbance_step * dc_gain(closed_loop, disturbance, output),
        disturbance_step * simulated_final_value(closed_loop, disturbance, output, t_end),
        peak_response(closed_loop, disturbance, output, disturbance_step, horizon, modes),
    )
