"""The design's criterion and requirements on assembled matrices: what one candidate costs.

A loop's closed loop is affine in the gains being designed (:class:`AffineSystem`), so a
candidate's matrices are one product away (:class:`Compact`), and one eigen-decomposition of
them (:mod:`smallpert.analysis.closed_loop.modal`) gives everything the design weighs: the ISTSE
criterion, the margins at every break point (read off the closed loop, L = −H/(1 + H)),
the step response's overshoot, the lowest |T| up to the required bandwidth and the slowest
pole (:func:`measures`). :func:`penalised_cost` turns them into the optimizer's cost, and
:func:`feasible` says whether a candidate meets its requirements. The estimates here guide
the optimizer; the reported figures come from :mod:`smallpert.analysis.closed_loop.metrics`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from smallpert.analysis.closed_loop.loops import Feedback
from smallpert.analysis.closed_loop.modal import (
    Modes,
    decompose,
    frequency_response,
    modal_ise,
    modal_response,
    modal_step,
    step_response,
    time_weighted_ise,
    transfer,
)
from smallpert.analysis.closed_loop.requirements import Requirements
from smallpert.analysis.closed_loop.system import NamedSystem

__all__ = ["BANDWIDTH_SWEEP", "DESIGN_SWEEP", "MARGIN_PENALTY", "PERFORMANCE_PENALTY",
           "STABILITY_BARRIER", "SWEEP", "UNSTABLE_COST", "AffineSystem", "Compact",
           "Measures", "Problem",
           "affine_system", "break_signals", "crossings", "feasible", "lowest_gain",
           "margin_shortfall", "measures", "penalised_cost", "shortfalls", "start_cost",
           "sweep_margins"]

STABILITY_BARRIER = -0.001  # 1/s: a design with a pole right of this is rejected outright
UNSTABLE_COST = 1e6  # the cost of such a design at least (see penalised_cost)
MARGIN_PENALTY = 1e6  # weight of a squared relative margin shortfall
PERFORMANCE_PENALTY = 1e4  # weight of a squared relative shortfall of the other requirements
SWEEP = np.logspace(-4.0, 3.0, 700)  # rad/s, for sweep_margins


def break_signals(plant_inputs: Sequence[str], f: Feedback) -> tuple[str, str]:
    """(input, output) of the closed loop whose transfer H gives f's loop gain L = −H/(1+H).

    A loop on a surface or thrust is broken at its plant input: u = act + d, so
    act/d = −L/(1+L). A loop that commands an inner loop is broken at its own measurement
    (the signal path is a series chain, so L is the same anywhere along it): the output
    disturbance d_y enters the sensor, and y/d_y = −L/(1+L). Either way the margins come
    from the closed loop's modes, without a second decomposition (Skogestad &
    Postlethwaite, *Multivariable Feedback Control*, 2005, §2.2: T = L/(1+L)).

    Parameters
    ----------
    plant_inputs : sequence of str
        The plant's input names.
    f : Feedback
        The feedback whose loop gain is wanted.
    """
    if f.drives in plant_inputs:
        return f"d_{f.drives}", f"{f.drives}_act"
    return f"d_{f.measured}", f.measured


@dataclass(frozen=True)
class AffineSystem:
    """A system whose matrices are affine in a gain vector: S(g) = S₀ + Σ gₖ·Sₖ."""

    origin: NDArray[np.float64]
    matrices: tuple[NDArray[np.float64], ...]
    slopes: tuple[tuple[NDArray[np.float64], ...], ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]

    def at(self, g: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
        """Return (A, B, C, D) at gains ``g``.

        Parameters
        ----------
        g : ndarray
            The gains.
        """
        return tuple(m + sum((gk - ok) * s[i]
                             for gk, ok, s in zip(g, self.origin, self.slopes, strict=False))
                     for i, m in enumerate(self.matrices))


def affine_system(build: Callable[[NDArray[np.float64]], NamedSystem],
                  origin: NDArray[np.float64]) -> AffineSystem:
    """Sample ``build`` at ``origin`` and at ``origin + e_k`` to get an affine model.

    Parameters
    ----------
    build : callable
        Gains (ndarray) -> the closed loop as a ``NamedSystem``; affine in the gains.
    origin : ndarray
        The gains at which the model is sampled.

    Examples
    --------
    >>> import numpy as np
    >>> aff = affine_system(lambda g: NamedSystem([[-g[0]]], [[1.0]], [[1.0]], 0, inputs=["u"],
    ...                                           outputs=["y"]), np.array([1.0]))
    >>> float(aff.at(np.array([3.0]))[0][0, 0])
    -3.0
    """
    base = build(origin)
    matrices = (base.A, base.B, base.C, base.D)
    slopes = []
    for k in range(origin.size):
        s = build(origin + np.eye(origin.size)[k])
        slopes.append(tuple(m - b for m, b in zip((s.A, s.B, s.C, s.D), matrices, strict=True)))
    return AffineSystem(origin, matrices, tuple(slopes), tuple(base.input_labels),
                        tuple(base.output_labels))


def crossings(response: NDArray[np.complex128], w: NDArray[np.float64],
               at: Callable[[NDArray[np.float64]], NDArray[np.complex128]] | None = None
               ) -> tuple[float, float, float]:
    """(upward GM dB, downward GM dB, PM deg) of L(jω) sampled on ``w``.

    Each crossing (Im L = 0 with Re L < 0; |L| = 1) is interpolated linearly in log ω
    between its two samples; with ``at`` (L at any frequencies) it is then sampled there
    once more and interpolated again inside the closer half, which makes the estimate
    accurate to a few hundredths of a dB or degree on a coarse grid.

    Parameters
    ----------
    response : complex ndarray
        L(jω) at the frequencies ``w``.
    w : ndarray
        Increasing angular frequencies, rad/s.
    at : callable, optional
        L at any frequencies (ndarray -> complex ndarray), to refine each crossing.
    """
    upper, lower, pm = math.inf, -math.inf, math.inf

    def margin_db(value: complex) -> float | None:
        # a crossing further out than 10⁶ is the ω → 0 asymptote of an integrating loop
        # (the loop opened, not a margin): see metrics.loop_margins
        return -20.0 * math.log10(-value.real) if -1e6 < value.real < 0.0 else None

    def phase_margin(value: complex) -> float:
        return abs(180.0 - abs(math.degrees(math.atan2(value.imag, value.real))))

    im = response.imag
    mag = np.log(np.abs(response))
    rough: list[tuple[float, int]] = []  # (gm dB, index), refined only if decisive
    for i in np.flatnonzero(np.sign(im[:-1]) != np.sign(im[1:])):
        f = im[i] / (im[i] - im[i + 1])
        gm = margin_db(complex(response[i] + f * (response[i + 1] - response[i])))
        if gm is not None:
            rough.append((gm, int(i)))
    ups = [gm for gm, _ in rough if gm > 0]
    downs = [gm for gm, _ in rough if gm < 0]
    # the crossings to refine: (is a phase crossing, index); value(L) is Im L for a gain
    # margin and ln|L| for a phase margin, zero at the crossing
    pending = [(False, index) for gm, index in rough
               if (gm > 0 and gm <= min(ups) + 1.0) or (gm < 0 and gm >= max(downs) - 1.0)]
    rough_pm: list[tuple[float, int]] = []
    for i in np.flatnonzero(np.sign(mag[:-1]) != np.sign(mag[1:])):
        f = mag[i] / (mag[i] - mag[i + 1])
        phase = np.angle(response[i]) + f * np.angle(response[i + 1] / response[i])
        rough_pm.append((abs(180.0 - abs(math.degrees(phase))), int(i)))
    pending += [(True, index) for value, index in rough_pm
                if value <= min(v for v, _ in rough_pm) + 2.0]
    if not pending:
        return upper, lower, pm
    log_w = _DESIGN_LOG_W if w is DESIGN_SWEEP else np.log(w)
    values = [mag if phase else im for phase, _ in pending]
    indices = np.array([index for _, index in pending])
    v0 = np.array([v[i] for v, i in zip(values, indices, strict=True)])
    v1 = np.array([v[i + 1] for v, i in zip(values, indices, strict=True)])
    fractions = v0 / (v0 - v1)
    guesses = log_w[indices] + fractions * (log_w[indices + 1] - log_w[indices])
    # every crossing sampled once more, all in one evaluation of L
    middles = at(np.exp(guesses)) if at is not None else None
    for k, (phase, n) in enumerate(pending):
        if middles is None:
            value = complex(response[n] + fractions[k] * (response[n + 1] - response[n]))
        else:
            middle = complex(middles[k])
            vm = math.log(abs(middle)) if phase else middle.imag
            # interpolate again inside the half that holds the sign change
            (y0, l0), (y1, l1) = (((v0[k], response[n]), (vm, middle))
                                  if np.sign(vm) != np.sign(v0[k]) else
                                  ((vm, middle), (v1[k], response[n + 1])))
            g = y0 / (y0 - y1) if y0 != y1 else 0.0
            value = complex(l0 + g * (l1 - l0))
        if phase:
            pm = min(pm, phase_margin(value))
        else:
            refined = margin_db(value)
            if refined is not None:
                upper, lower = ((min(upper, refined), lower) if refined > 0
                                else (upper, max(lower, refined)))
    return upper, lower, pm


def sweep_margins(a: NDArray[np.float64], b: NDArray[np.float64], c: NDArray[np.float64],
                  d: NDArray[np.float64]) -> tuple[float, float, float]:
    """Return (upward GM dB, downward GM dB, PM deg) of L = C(sI − A)⁻¹B + D on a log grid.

    A fast estimate for the optimizer's constraints (crossings interpolated linearly in
    log ω, L from the modes of A); the reported margins come from
    :func:`smallpert.analysis.closed_loop.metrics.loop_margins`.

    Parameters
    ----------
    a, b, c, d : ndarray
        State-space matrices of the SISO loop transfer function L (b one column, c one row).

    Examples
    --------
    >>> import numpy as np   # L = 4/(s+1)^3 (defective A): GM 6.02 dB, PM 27.1 deg
    >>> a = np.array([[-1.0, 1, 0], [0, -1, 1], [0, 0, -1]])
    >>> gm, lower, pm = sweep_margins(a, np.array([[0], [0], [4.0]]), np.array([[1.0, 0, 0]]),
    ...                               np.zeros((1, 1)))
    >>> round(gm, 1), lower, round(pm, 0)
    (6.0, -inf, 27.0)
    """
    response = frequency_response(decompose(a), b[:, 0], c[0], float(d[0, 0]), SWEEP)
    return crossings(response, SWEEP)


def lowest_gain(response: NDArray[np.complex128], w: NDArray[np.float64],
                 up_to: float) -> float:
    """min |T(jω)|/|T(0)| over ω ≤ ``up_to``: the bandwidth requirement ω_BW ≥ up_to holds
    exactly when this is at least 1/√2.

    A dip of |T| between two samples would pass unseen, and the optimizer would learn to
    hide one there: each local minimum of the samples is refined by the parabola through
    its three samples (in log ω).

    Parameters
    ----------
    response : complex ndarray
        T(jω) at the frequencies ``w``.
    w : ndarray
        Increasing angular frequencies, rad/s (the first one near ω = 0).
    up_to : float
        The required bandwidth, rad/s.
    """
    magnitude = np.abs(response) / abs(response[0])
    n = int(np.searchsorted(w, up_to, side="right"))
    if n < 2:
        return float(magnitude[0])
    lowest = float(np.min(magnitude[:n]))
    inner = magnitude[1:n - 1]
    for i in np.flatnonzero((inner <= magnitude[:n - 2]) & (inner <= magnitude[2:n])) + 1:
        y0, y1, y2 = np.log(magnitude[i - 1:i + 2])
        curvature = y0 - 2.0 * y1 + y2
        if curvature > 0.0:
            lowest = min(lowest, math.exp(y1 - (y0 - y2) ** 2 / (8.0 * curvature)))
    return lowest


@dataclass(frozen=True)
class Compact:
    """The closed loop restricted to the inputs and outputs the cost reads, with its
    affine slopes stacked, so that one candidate's matrices are four tensor products.

    Inputs: command, disturbance, then each break point's; outputs: error, measured, then
    each break point's.
    """

    origin: NDArray[np.float64]
    base: tuple[NDArray[np.float64], ...]
    slopes: tuple[NDArray[np.float64], ...]

    def __post_init__(self) -> None:
        # (A, B, C, D) flattened side by side: one product per candidate
        object.__setattr__(self, "_flat_base", np.concatenate([m.ravel() for m in self.base]))
        object.__setattr__(self, "_flat_slopes", np.hstack(
            [s.reshape(s.shape[0], -1) for s in self.slopes]))
        ends = np.cumsum([m.size for m in self.base]).tolist()
        object.__setattr__(self, "_parts", tuple(
            (start, end, m.shape) for start, end, m in zip([0, *ends[:-1]], ends, self.base,
                                                           strict=True)))

    def at(self, g: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
        """Return (A, B, C, D) at gains ``g``.

        Parameters
        ----------
        g : ndarray
            The gains.
        """
        step = np.asarray(g, dtype=float) - self.origin
        flat = self._flat_base + step @ self._flat_slopes  # type: ignore[attr-defined]
        return tuple(flat[start:end].reshape(shape)
                     for start, end, shape in self._parts)  # type: ignore[attr-defined]


@dataclass(frozen=True)
class Problem:
    """Everything the cost of one loop's gains needs, assembled once."""

    closed: Compact
    breaks: int
    ratio: float
    requirements: Requirements
    names: tuple[str, ...]
    times: NDArray[np.float64]


#: Frequencies of the optimizer's margin estimates, rad/s, and (three times finer, to see a
#: shallow dip of |T| below −3 dB) of its bandwidth estimate.
DESIGN_SWEEP = np.logspace(-3.0, 2.5, 160)
BANDWIDTH_SWEEP = np.logspace(-3.0, 2.5, 481)
# jω and ln ω of the design sweep, which every candidate's margins use
_DESIGN_JW = 1j * DESIGN_SWEEP[:, None]
_DESIGN_LOG_W = np.log(DESIGN_SWEEP)


@dataclass(frozen=True)
class Measures:
    """What the requirements judge, for one candidate's closed loop (design estimates)."""

    criterion: float
    margins: tuple[tuple[float, float, float], ...]  # (upward GM dB, downward GM dB, PM deg)
    abscissa: float
    overshoot: float
    floor: float  # lowest |T|/|T(0)| up to the required bandwidth (≥ 1/√2 to meet it)
    weight: float  # set-point weight b (1 where the loop has none)


def measures(g: NDArray[np.float64], problem: Problem) -> Measures | None:
    """The candidate's criterion J and requirement figures; None if not stable enough.

    Parameters
    ----------
    g : ndarray
        The candidate gains, in the order of ``problem.names``.
    problem : Problem
        The assembled design problem
        (:func:`~smallpert.analysis.closed_loop.design.design_problem`).
    """
    found = _measure(g, problem)
    return found if isinstance(found, Measures) else None


def _measure(g: NDArray[np.float64], problem: Problem) -> Measures | float:
    """:func:`measures`, or the spectral abscissa (1/s) of a candidate not stable enough
    (what the barrier of :func:`penalised_cost` needs, without a second decomposition)."""
    a, b, c, d = problem.closed.at(g)
    modes = decompose(a)
    abscissa = modes.abscissa
    if not abscissa < STABILITY_BARRIER:
        return abscissa if math.isfinite(abscissa) else 1e6
    # inputs 0 command, 1 disturbance; outputs 0 error, 1 measured (see Compact)
    x_ss = np.asarray(-np.linalg.solve(a, b[:, :2]), dtype=np.float64)
    # ISTSE is finite only if both errors vanish in steady state; a loop that leaves one
    # (an outer gain of zero) gets an infinite criterion, which the optimizer then avoids
    residual = float(np.max(np.abs(c[0] @ x_ss + d[0, :2])))
    final = float(c[1] @ x_ss[:, 0] + d[1, 0])
    final = final if abs(final) > 1e-12 else 1.0
    required = problem.requirements.bandwidth_rad_s
    sweep = BANDWIDTH_SWEEP[:int(np.searchsorted(BANDWIDTH_SWEEP, required, side="right")) + 1]
    if modes.reliable:
        criterion, margins, step, command = _modal_responses(modes, b, c, d, x_ss, residual,
                                                             problem, sweep)
    else:
        criterion, margins, step, command = _general_responses(modes, b, c, d, residual,
                                                               problem, sweep)
    overshoot = max(0.0, 100.0 * (float(np.max(step)) / final - 1.0))
    floor = (lowest_gain(command, sweep, required) if abs(command[0]) > 0.0 else 0.0)
    weight = 1.0
    if "kb" in problem.names:
        kp, kb = g[0], g[problem.names.index("kb")]
        weight = kb / kp if kp != 0.0 else 1.0
    return Measures(criterion, tuple(margins), abscissa, overshoot, floor, weight)


Responses = tuple[float, list[tuple[float, float, float]], NDArray[np.float64],
                  NDArray[np.complex128]]


def _modal_responses(modes: Modes, b: NDArray[np.float64], c: NDArray[np.float64],
                     d: NDArray[np.float64], x_ss: NDArray[np.float64], residual: float,
                     problem: Problem, sweep: NDArray[np.float64]) -> Responses:
    """Criterion, margins, step and command frequency response from one decomposition:
    the residues of every input and output the cost reads are two matrix products
    (C·V and V⁻¹·[x_ss, B]), and each response a sum over them (see modal)."""
    lam = modes.eigenvalues
    cv = c @ modes.vectors  # row k: c_k·V
    wx = modes.inverse @ x_ss  # V⁻¹·x_ss of the command and the disturbance
    wb = modes.inverse @ b  # V⁻¹·b of every input
    criterion = math.inf
    if residual <= 1e-6:
        # the error after each step: e(t) = Σ r_k e^{λ_k t}, r = −(c_err·V)∘(V⁻¹·x_ss)
        r = -(cv[0][:, None] * wx)
        criterion = modal_ise(r[:, 0], lam) + problem.ratio**2 * modal_ise(r[:, 1], lam)
    resolvent = 1.0 / (_DESIGN_JW - lam)
    margins = []
    for k in range(2, 2 + problem.breaks):
        residues = cv[k] * wb[:, k]
        dk = float(d[k, k])

        def loop_gain(w: NDArray[np.float64], h: NDArray[np.complex128] = residues,
                      dk: float = dk) -> NDArray[np.complex128]:
            t = modal_response(h, lam, dk, w)
            return np.asarray(-t / (1.0 + t))

        # the grid's responses by one product with the resolvent, computed once
        t = (resolvent * residues).sum(axis=1) + dk
        margins.append(crossings(-t / (1.0 + t), DESIGN_SWEEP, loop_gain))
    y_ss = float(c[1] @ x_ss[:, 0]) + float(d[1, 0])
    step = modal_step(y_ss, cv[1] * wx[:, 0], lam, problem.times)
    command = modal_response(cv[1] * wb[:, 0], lam, float(d[1, 0]), sweep)
    return criterion, margins, np.asarray(step), np.asarray(command)


def _general_responses(modes: Modes, b: NDArray[np.float64], c: NDArray[np.float64],
                       d: NDArray[np.float64], residual: float, problem: Problem,
                       sweep: NDArray[np.float64]) -> Responses:
    """:func:`_modal_responses` where the eigenvectors are not trusted: the functions of
    modal, each falling back to polynomials, the matrix exponential and Lyapunov equations."""
    a = modes.a
    criterion = math.inf
    if residual <= 1e-6:
        criterion = (time_weighted_ise(a, b[:, [0]], c[[0], :], d[[0], [0]], modes=modes)
                     + problem.ratio**2 * time_weighted_ise(a, b[:, [1]], c[[0], :],
                                                            d[[0], [1]], modes=modes))
    margins = []
    for k in range(2, 2 + problem.breaks):
        closed_transfer = transfer(modes, b[:, k], c[k], float(d[k, k]))

        def loop_gain(w: NDArray[np.float64], h: Any = closed_transfer
                      ) -> NDArray[np.complex128]:
            t = h(w)
            return np.asarray(-t / (1.0 + t))

        margins.append(crossings(loop_gain(DESIGN_SWEEP), DESIGN_SWEEP, loop_gain))
    step = step_response(modes, b[:, 0], c[1], float(d[1, 0]), problem.times)
    command = frequency_response(modes, b[:, 0], c[1], float(d[1, 0]), sweep)
    return criterion, margins, step, command


def shortfalls(m: Measures, req: Requirements, headroom: bool
                ) -> tuple[list[float], list[float]]:
    """Relative shortfalls (0 where met) of the margins and of the other requirements.

    With ``headroom`` the optimizer aims slightly beyond each requirement: at this loop's
    own break point 0.2 dB and 1° (the loops closed around it later take some), at the
    inner loops' breaks 0.05 dB and 0.1° (the grid's interpolation error), 2 % on the
    others.

    Parameters
    ----------
    m : Measures
        The candidate's criterion and requirement figures (:func:`measures`).
    req : Requirements
        The requirements of the loop's role.
    headroom : bool
        Aim slightly beyond each requirement (the optimizer's targets).
    """
    margins = []
    for k, (upper, lower, pm) in enumerate(m.margins):
        gm_aim, pm_aim = ((0.2, 1.0) if k == 0 else (0.05, 0.1)) if headroom else (0.0, 0.0)
        gm = req.gain_margin_db
        margins += [max(0.0, gm + gm_aim - upper) / gm, max(0.0, gm + gm_aim + lower) / gm,
                    max(0.0, req.phase_margin_deg + pm_aim - pm) / req.phase_margin_deg]
    # the set-point weight b within [0, 1] is a bound, weighted like the margins; the
    # design's b is clipped into it (_partial_gains), so a rounding-size excess is no miss
    slack = 0.0 if headroom else 1e-3
    margins.append(max(0.0, -m.weight - slack) + max(0.0, m.weight - 1.0 - slack))
    aim = 0.98 if headroom else 1.0
    performance = [
        max(0.0, m.abscissa * aim * req.slowest_time_constant_s + 1.0)
        if math.isfinite(req.slowest_time_constant_s) else 0.0,
        max(0.0, m.overshoot - aim * req.overshoot_percent) / req.overshoot_percent
        if math.isfinite(req.overshoot_percent) else 0.0,
        max(0.0, math.log(math.sqrt(0.5) / (aim * max(m.floor, 1e-12)))),
    ]
    return margins, performance


def penalised_cost(g: NDArray[np.float64], problem: Problem, *,
                    performance_weight: float = PERFORMANCE_PENALTY) -> float:
    """The optimizer's cost: log of the criterion plus the penalised requirement shortfalls.

    Unstable gains cost more than any stable ones, growing with the spectral abscissa,
    so that the optimizer is led back towards stability.

    Parameters
    ----------
    g : ndarray
        The candidate gains, in the order of ``problem.names``.
    problem : Problem
        The assembled design problem
        (:func:`~smallpert.analysis.closed_loop.design.design_problem`).
    performance_weight : float, default 1e4
        Weight of the requirement shortfalls against the integral-error criterion.
    """
    m = _measure(g, problem)
    if not isinstance(m, Measures):
        return UNSTABLE_COST + 1e3 * min(m - STABILITY_BARRIER, 1e3)
    margins, performance = shortfalls(m, problem.requirements, headroom=True)
    criterion = math.log(max(m.criterion, 1e-300)) if math.isfinite(m.criterion) else 1e4
    # quadratic far from the requirement, linear near it (so that the optimum does not sit
    # a little past the boundary to gain criterion)
    return float(criterion + MARGIN_PENALTY * sum(x * x + 0.01 * x for x in margins)
                 + performance_weight * sum(x * x + 0.01 * x for x in performance))


def start_cost(g: NDArray[np.float64], problem: Problem) -> float:
    """The criterion with the margin penalties alone (for ranking the grid's starts).

    Parameters
    ----------
    g : ndarray
        The candidate gains, in the order of ``problem.names``.
    problem : Problem
        The assembled design problem
        (:func:`~smallpert.analysis.closed_loop.design.design_problem`).
    """
    a, b, c, d = problem.closed.at(g)
    modes = decompose(a)
    if not modes.abscissa < STABILITY_BARRIER:
        return UNSTABLE_COST + 1e3 * min(modes.abscissa - STABILITY_BARRIER, 1e3)
    x_ss = -np.linalg.solve(a, b[:, :2])
    if float(np.max(np.abs(c[0] @ x_ss + d[0, :2]))) > 1e-6:
        return 1e5
    criterion = (time_weighted_ise(a, b[:, [0]], c[[0], :], d[[0], [0]], modes=modes)
                 + problem.ratio**2 * time_weighted_ise(a, b[:, [1]], c[[0], :],
                                                        d[[0], [1]], modes=modes))
    margins = []
    for k in range(2, 2 + problem.breaks):
        t = frequency_response(modes, b[:, k], c[k], float(d[k, k]), DESIGN_SWEEP)
        margins.append(crossings(-t / (1.0 + t), DESIGN_SWEEP))
    m = Measures(criterion, tuple(margins), modes.abscissa, 0.0, 1.0, 1.0)
    shortfall = shortfalls(m, problem.requirements, headroom=True)[0]
    return float(math.log(max(criterion, 1e-300))
                 + MARGIN_PENALTY * sum(x * x + 0.01 * x for x in shortfall))


def feasible(g: NDArray[np.float64], problem: Problem) -> bool:
    """Whether gains ``g`` meet every requirement of the loop (no headroom).

    Parameters
    ----------
    g : ndarray
        The candidate gains, in the order of ``problem.names``.
    problem : Problem
        The assembled design problem
        (:func:`~smallpert.analysis.closed_loop.design.design_problem`).
    """
    m = measures(g, problem)
    if m is None:
        return False
    margins, performance = shortfalls(m, problem.requirements, headroom=False)
    return not any(margins) and not any(performance)


def margin_shortfall(g: NDArray[np.float64], problem: Problem) -> float:
    """Sum of the relative margin shortfalls (inf if not stable enough).

    Parameters
    ----------
    g : ndarray
        The candidate gains, in the order of ``problem.names``.
    problem : Problem
        The assembled design problem
        (:func:`~smallpert.analysis.closed_loop.design.design_problem`).
    """
    m = measures(g, problem)
    if m is None:
        return math.inf
    return float(sum(shortfalls(m, problem.requirements, headroom=False)[0]))
