"""Gain design: integral-error criterion under the loop's requirements.

Method (deterministic, no random starts):

1. Loops are closed one at a time in the channel's design order, inner loops first; each
   PID loop is designed with the loops before it closed and the loops after it absent.
2. A loop's gains (kp, ki, kd and the set-point weight b of a two-degree-of-freedom PID
   on a surface; kp, ki, b on thrust and on a loop that commands an inner loop; kp alone
   for an outer loop whose path already integrates, heading by bank: ψ̇ ≈ (g/V)·φ)
   minimise the ISTSE criterion
   J = ∫ t²·e(t)² dt (Zhuang & Atherton, "Automatic tuning of optimum PID controllers",
   IEE Proc. D 140(3), 1993) summed over two responses: the error after a 1° (1 ft/s) step
   command and the output after a 1° (100 lbf) step disturbance at the loop's plant input.
   The t² weight and the disturbance term punish slow tails, which matter here because the
   spiral and integrator poles sit near the origin. J is exact, from the closed loop's
   modes (:func:`smallpert.analysis.closed_loop.modal.time_weighted_ise`).
   The requirements of the loop's role (:mod:`smallpert.analysis.closed_loop.requirements`) are
   quadratic penalties: gain margin ≥ 6 dB (and ≤ −6 dB downward, for open-loop unstable
   loops) and phase margin ≥ 45° at this loop's break point and at every inner loop's (with
   this loop closed), weighted 100 times more than the others; the slowest closed-loop
   time constant, the command's overshoot and its −3 dB bandwidth. Every closed-loop pole
   must lie left of −0.001 1/s (a barrier). Nelder–Mead on gains scaled by its start, the
   best of a fixed grid of classical PID starts (crossover ω_c on 7 points from 0.01 to
   10 rad/s, |kp| = 1/|G(jω_c)|, |ki| = |kp|·ω_c·{1/4, 1}, |kd| = |kp|·{1/2, 2}/ω_c, b = 1,
   every sign pattern), at most 250 iterations, stopping when the simplex spans less than
   0.1 % of the start's gains and 1e-4 of the cost (ln J: 0.01 % of the criterion), and a
   restart of half as many if that ends stable enough but short of a requirement; if it
   still does, a seeded differential evolution over signed log-gains, whose result is
   polished by a second Nelder–Mead if it beats the local search (or if that found nothing
   stable enough), and the better design is kept. A loop whose requirements no gains meet
   keeps its best compromise, margins first (for a stable design that misses a margin, a
   last polish with the other requirements weighted a hundred times less is kept if it
   misses the margins by less), and its evaluation says which requirement it misses. States
   that no loop feeds back (ψ while only the inner loops exist) are left out of that
   loop's design model.
3. A washout yaw damper's gain is the smallest that puts the Dutch-roll pair at damping
   ratio 0.3 (dominant-pole placement on ζ), found by bisection; washout time 1 s.

The closed loop is affine in one loop's gains kp, ki, kd and kp·b (the plant, sensors and
actuators are strictly proper), so each loop's interconnection is built a few times and
every optimizer step is pure numpy on the assembled matrices: one eigen-decomposition of
the closed loop gives every response and margin the cost weighs
(:mod:`smallpert.analysis.closed_loop.criterion`).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Mapping, MutableMapping, Sequence
from dataclasses import replace
from typing import Any

import numpy as np
import scipy.optimize
from numpy.typing import NDArray

from smallpert.analysis.closed_loop.channels import ACTUATOR_LAGS, DEG, Channel
from smallpert.analysis.closed_loop.criterion import (
    MARGIN_PENALTY,
    PERFORMANCE_PENALTY,
    STABILITY_BARRIER,
    AffineSystem,
    Compact,
    Problem,
    affine_system,
    break_signals,
    feasible,
    margin_shortfall,
    measures,
    penalised_cost,
    start_cost,
)
from smallpert.analysis.closed_loop.loops import (
    Feedback,
    Gains,
    build_loop,
    drop_free_integrators,
    select_states,
)
from smallpert.analysis.closed_loop.modal import decompose, frequency_response
from smallpert.analysis.closed_loop.requirements import ROLES
from smallpert.analysis.closed_loop.system import NamedSystem

__all__ = ["DERIVATIVE_FILTER", "DESIGN_STEPS", "DUTCH_ROLL_DAMPING", "GLOBAL_GENERATIONS",
           "MAX_ITERATIONS", "WASHOUT_TIME", "DesignError", "design_channel", "design_problem",
           "design_settings", "gain_names"]

DUTCH_ROLL_DAMPING = 0.3
WASHOUT_TIME = 1.0  # s
DERIVATIVE_FILTER = 0.05  # s, the derivative filter time constant tf
MAX_ITERATIONS = 250
X_TOLERANCE = 1e-3  # Nelder–Mead's step on the scaled gains (0.1 % of the start's gain)
F_TOLERANCE = 1e-4  # and on the cost, whose criterion term is ln J (0.01 % of J)
GLOBAL_GENERATIONS = 15  # differential-evolution generations of the fallback stage
GLOBAL_POPULATION = 5  # per gain
#: Step sizes of the design criterion (plant units), the same as the report's steps.
DESIGN_STEPS: Mapping[str, float] = {
    "theta": DEG, "phi": DEG, "psi": DEG, "beta": DEG, "p": DEG, "r": DEG, "u": 1.0,
    "delta_e": DEG, "delta_a": DEG, "delta_r": DEG, "delta_T": 100.0,
}


class DesignError(ValueError):
    """No design of this loop exists (for example no yaw-damper gain reaches ζ = 0.3)."""


def design_settings() -> dict[str, Any]:
    """The settings of the method above, for the report's generated method text.

    Examples
    --------
    >>> design_settings()["dutch_roll_damping"]
    0.3
    """
    return {"criterion": "ISTSE ∫t²e²dt of a step command plus a step disturbance at the "
                         "plant input (exact, from the closed loop's modes)",
            "derivative_filter_s": DERIVATIVE_FILTER, "washout_s": WASHOUT_TIME,
            "dutch_roll_damping": DUTCH_ROLL_DAMPING, "max_iterations": MAX_ITERATIONS,
            "gain_tolerance": X_TOLERANCE, "cost_tolerance": F_TOLERANCE,
            "global_generations": GLOBAL_GENERATIONS,
            "stability_barrier_per_s": STABILITY_BARRIER,
            "margin_penalty": MARGIN_PENALTY, "performance_penalty": PERFORMANCE_PENALTY,
            "steps": dict(DESIGN_STEPS)}


def gain_names(f: Feedback, plant: NamedSystem) -> tuple[str, ...]:
    """Gains designed for a feedback: kb = kp·b is the set-point-weighted gain.

    PID with b on a surface; PI with b on thrust (the engine lag makes a derivative term
    useless) and on a loop that commands an inner loop; proportional alone where the
    feedback says so (``law="p"``: an outer loop whose path already integrates).

    Parameters
    ----------
    f : Feedback
        The feedback.
    plant : NamedSystem
        The aircraft's linear model with named signals.
    """
    if f.law == "p":
        return ("kp",)
    if f.drives in ("delta_e", "delta_a", "delta_r"):
        return ("kp", "ki", "kd", "kb")
    return ("kp", "ki", "kb")


def _partial_gains(channel: Channel, index: int, designed: Mapping[str, Gains],
                   names: tuple[str, ...], g: NDArray[np.float64], *,
                   clip_weight: bool = False) -> dict[str, Gains]:
    """The designed gains with feedback ``index``'s from the vector ``g`` (b = kb/kp;
    clipped into [0, 1] for a final design, free while the closed loop is sampled)."""
    f = channel.feedbacks[index]
    gains = dict(designed)
    values = {n: float(v) for n, v in zip(names, g, strict=False)}
    kb = values.pop("kb", None)
    base = Gains(kp=0.0, tf=DERIVATIVE_FILTER, tw=WASHOUT_TIME)
    gain = replace(base, **values)
    if kb is not None:
        gain = replace(gain, b=kb / gain.kp if gain.kp != 0.0 else 1.0)
        if clip_weight and not 0.0 <= gain.b <= 1.0:
            gain = replace(gain, b=min(max(gain.b, 0.0), 1.0))
    gains[f.name] = gain
    return gains


def _design_plant(plant: NamedSystem, channel: Channel, index: int) -> NamedSystem:
    return drop_free_integrators(plant, [f.measured for f in channel.feedbacks[:index + 1]])


def _loop_models(plant: NamedSystem, channel: Channel, index: int,
                 designed: Mapping[str, Gains], names: tuple[str, ...], *,
                 opened: bool = True) -> tuple[AffineSystem, list[AffineSystem]]:
    """Affine closed loop and affine opened loops at every break point closed so far.

    The designed loop's own break point comes first. With ``kb`` among the gains, b is
    kb/kp: the command enters through sign·kp·b = sign·kb, affine in kb.
    """
    feedbacks = channel.feedbacks[:index + 1]
    plant = _design_plant(plant, channel, index)
    origin = np.ones(len(names))

    def builder(break_at: str | None) -> Callable[[NDArray[np.float64]], NamedSystem]:
        def build(g: NDArray[np.float64]) -> NamedSystem:
            gains = _partial_gains(channel, index, designed, names, g)
            return build_loop(plant, feedbacks, gains, ACTUATOR_LAGS, break_at=break_at)
        return build

    breaks = [feedbacks[-1].name] + [f.name for f in feedbacks[:-1]] if opened else []
    return (affine_system(builder(None), origin),
            [affine_system(builder(name), origin) for name in breaks])


def _unit_loop(plant: NamedSystem, channel: Channel, index: int,
               designed: Mapping[str, Gains]) -> NamedSystem:
    """The loop of feedback ``index`` opened at its own break point with kp = 1 alone."""
    gains = dict(designed)
    gains[channel.feedbacks[index].name] = Gains(kp=1.0, tf=DERIVATIVE_FILTER, tw=WASHOUT_TIME)
    return build_loop(_design_plant(plant, channel, index), channel.feedbacks[:index + 1],
                      gains, ACTUATOR_LAGS, break_at=channel.feedbacks[index].name)


def _disturbance(plant: NamedSystem, channel: Channel, index: int) -> str:
    """The plant input whose step disturbance the design of loop ``index`` rejects."""
    f = channel.feedbacks[index]
    return f.drives if f.drives in plant.input_labels else channel.disturbance


def design_problem(plant: NamedSystem, channel: Channel, index: int,
                   designed: Mapping[str, Gains], names: tuple[str, ...]) -> Problem:
    """What the cost of feedback ``index``'s gains ``names`` needs, assembled once: the
    affine closed loop restricted to the command, the disturbance and every break point,
    the requirements of the loop's role and the time grid of its step response.

    Parameters
    ----------
    plant : NamedSystem
        The aircraft's linear model with named signals.
    channel : Channel
        The channel whose feedback is designed.
    index : int
        Position of the feedback in ``channel.feedbacks`` (the inner ones come first).
    designed : mapping of str to Gains
        Gains of the feedbacks designed already, by feedback name.
    names : tuple of str
        Names of the gains being designed (:func:`gain_names`).
    """
    f = channel.feedbacks[index]
    closed, _ = _loop_models(plant, channel, index, designed, names, opened=False)
    disturbance = _disturbance(plant, channel, index)
    requirements = ROLES[f.role]
    # long enough to see the slowest allowed mode settle; geometric, so that a fast peak
    # is resolved too
    times = np.concatenate([[0.0], np.geomspace(
        1e-2, 10.0 * min(requirements.slowest_time_constant_s, 100.0), 200)])
    feedbacks = channel.feedbacks[:index + 1]
    ordered = [feedbacks[-1]] + list(feedbacks[:-1])  # this loop's own break point first
    inputs = [f"{f.measured}_ref", f"d_{disturbance}"]
    outputs = [f"{f.measured}_error", f.measured]
    for g in ordered:
        inp, out = break_signals(plant.input_labels, g)
        inputs.append(inp)
        outputs.append(out)
    cols = [closed.inputs.index(name) for name in inputs]
    rows = [closed.outputs.index(name) for name in outputs]

    def restrict(matrices: Sequence[NDArray[np.float64]]) -> tuple[NDArray[np.float64], ...]:
        a, b, c, d = matrices
        return a, b[:, cols], c[rows, :], d[np.ix_(rows, cols)]

    base = restrict(closed.matrices)
    slopes = [restrict(s) for s in closed.slopes]
    compact = Compact(closed.origin, base,
                       tuple(np.stack([s[i] for s in slopes]) for i in range(4)))
    return Problem(compact, len(ordered),
                    DESIGN_STEPS[disturbance] / DESIGN_STEPS[f.measured], requirements,
                    names, times)


def _grid_starts(problem: Problem, opened: NamedSystem) -> list[NDArray[np.float64]]:
    """Classical PID starting points, every sign pattern of kp, ki, kd (b = 1).

    For a crossover ω_c on a log grid: |kp| = 1/|L_unit(jω_c)|, |ki| = |kp|·ω_c·{1/4, 1},
    |kd| = |kp|·{1/2, 2}/ω_c. Mixed signs are kept because a loop through a
    non-minimum-phase path (φ by rudder) can need a derivative term of the opposite sign.
    """
    names = problem.names
    a, b, c, d = (np.asarray(m, dtype=float) for m in (opened.A, opened.B, opened.C, opened.D))
    modes = decompose(a)
    feedback = [n for n in names if n != "kb"]
    starts = []
    for wc in np.logspace(-2.0, 1.0, 7):
        resp = -complex(frequency_response(modes, b[:, 0], c[0], float(d[0, 0]),
                                           np.array([wc]))[0])
        kp = 1.0 / max(abs(resp), 1e-300)
        for integral, derivative in itertools.product((0.25, 1.0), (0.5, 2.0)):
            magnitude = np.array([kp, kp * wc * integral,
                                  kp * derivative / wc])[:len(feedback)]
            for signs in itertools.product((1.0, -1.0), repeat=len(feedback)):
                g = magnitude * np.array(signs)
                starts.append(np.append(g, g[0]) if "kb" in names else g)
            if len(feedback) < 3:
                break  # no derivative term: one integral ratio is enough
    return starts


def _nelder_mead(cost: Callable[[NDArray[np.float64]], float], x0: NDArray[np.float64],
                 iterations: int, simplex: NDArray[np.float64] | None = None
                 ) -> scipy.optimize.OptimizeResult:
    """Nelder–Mead on gains scaled by the start (so that one tolerance fits every gain)."""
    options: dict[str, Any] = {"maxiter": iterations, "xatol": X_TOLERANCE,
                               "fatol": F_TOLERANCE}
    if simplex is not None:
        options["initial_simplex"] = simplex
    return scipy.optimize.minimize(cost, x0, method="Nelder-Mead", options=options)


def _design_pid(plant: NamedSystem, channel: Channel, index: int,
                designed: Mapping[str, Gains]) -> Gains:
    """Return the optimal gains of PID feedback ``index`` of ``channel`` (module docstring)."""
    f = channel.feedbacks[index]
    names = gain_names(f, plant)
    problem = design_problem(plant, channel, index, designed, names)
    opened = _unit_loop(plant, channel, index, designed)
    # the start is the classical design with the best criterion within the margins; the
    # other requirements join in the local search (at a poor start they would only point
    # to a poor basin)
    start = min(_grid_starts(problem, opened), key=lambda g: start_cost(g, problem))
    scale = np.where(np.abs(start) > 0.0, np.abs(start), 1.0)

    def cost(z: NDArray[np.float64]) -> float:
        return penalised_cost(z * scale, problem)

    z0 = np.sign(start)
    simplex = np.vstack([z0] + [z0 + 0.5 * e for e in np.eye(len(names))])
    result = _nelder_mead(cost, z0, MAX_ITERATIONS, simplex)
    best, best_cost = result.x * scale, float(result.fun)
    if measures(best, problem) is not None and not feasible(best, problem):
        # a restart from where the search stopped (a fresh simplex) often finishes the job;
        # where the search found nothing stable enough, only the global stage can
        restart = _nelder_mead(cost, result.x, MAX_ITERATIONS // 2)
        if restart.fun < best_cost:
            best, best_cost = restart.x * scale, float(restart.fun)
    if not feasible(best, problem):
        # Global stage, only when the local search ends short of a requirement:
        # differential evolution (seeded, hence deterministic) over signed log-gains
        # |g_k| ∈ scale_k·[1e-3, 1e3], then the same Nelder–Mead polish.
        def signed(z: NDArray[np.float64]) -> NDArray[np.float64]:
            return np.sign(z) * 10.0 ** (np.abs(z) - 3.0)

        found = scipy.optimize.differential_evolution(
            lambda z: cost(signed(z)), [(-6.0, 6.0)] * len(names), seed=0,
            maxiter=GLOBAL_GENERATIONS, popsize=GLOBAL_POPULATION, tol=1e-8, polish=False)
        # polished if it lies in a basin better than the local search's, or if the local
        # search found nothing stable enough (any such point is then as good a start)
        if found.fun < best_cost or measures(best, problem) is None:
            polished = _nelder_mead(cost, signed(found.x), MAX_ITERATIONS)
            if polished.fun < best_cost:
                best = polished.x * scale
    if 0.0 < margin_shortfall(best, problem) < math.inf:
        # No design meets every requirement, and this one, stable, misses a margin: margins
        # first. A last polish with the other requirements weighted 100 times less is kept
        # if it is closer to the margins. (A design not stable enough has no margins to
        # get closer to; on such candidates this cost is the one already minimised.)
        def safe_cost(z: NDArray[np.float64]) -> float:
            return penalised_cost(z * scale, problem,
                                   performance_weight=PERFORMANCE_PENALTY / 100.0)

        safer = _nelder_mead(safe_cost, best / scale, MAX_ITERATIONS)
        if margin_shortfall(safer.x * scale, problem) < margin_shortfall(best, problem):
            best = safer.x * scale
    return _partial_gains(channel, index, designed, names, best, clip_weight=True)[f.name]


def _dutch_roll_damping(a: NDArray[np.float64], frequency: float) -> float:
    """Damping ratio of the complex pole pair nearest ``frequency`` in imaginary part."""
    poles = np.linalg.eigvals(a)
    complex_poles = poles[poles.imag > 1e-6]
    pole = complex_poles[np.argmin(np.abs(complex_poles.imag - frequency))]
    return float(-pole.real / abs(pole))


def _design_washout(plant: NamedSystem, channel: Channel, index: int,
                    designed: Mapping[str, Gains]) -> Gains:
    """Return the smallest washout gain that gives the Dutch roll damping ratio 0.3."""
    names = ("kp",)
    closed, _ = _loop_models(plant, channel, index, designed, names, opened=False)
    bare = np.linalg.eigvals(plant.A)
    oscillatory = bare[bare.imag > 1e-6]
    if not oscillatory.size or not np.all(np.isfinite(bare)):
        raise DesignError(f"{channel.name}: the bare airframe has no Dutch-roll pair for the "
                          "yaw damper to damp")
    frequency = float(np.max(np.abs(oscillatory)))

    def damping_gap(kp: float) -> float:
        return _dutch_roll_damping(closed.at(np.array([kp]))[0], frequency) - DUTCH_ROLL_DAMPING

    if damping_gap(0.0) >= 0.0:
        return Gains(kp=0.0, tf=DERIVATIVE_FILTER, tw=WASHOUT_TIME)
    upper = 0.01
    while damping_gap(upper) < 0.0:
        upper *= 2.0
        if upper > 1e3:
            raise DesignError(f"{channel.name}: no yaw-damper gain up to 1000 reaches "
                              f"ζ = {DUTCH_ROLL_DAMPING}")
    kp = scipy.optimize.brentq(damping_gap, 0.0, upper, xtol=1e-10)
    return Gains(kp=float(kp), tf=DERIVATIVE_FILTER, tw=WASHOUT_TIME)


def design_channel(plant: NamedSystem, channel: Channel,
                   cache: MutableMapping[Any, Gains] | None = None) -> dict[str, Gains]:
    """Return the designed gains of every feedback of ``channel`` on ``plant``.

    Parameters
    ----------
    plant : NamedSystem
        The channel's linear model (``longitudinal_statespace`` or ``lateral_statespace(...,
        extended=True)``); states not in ``channel.states`` are dropped.
    channel : Channel
        The channel to design.
    cache : mutable mapping, optional
        Designs of inner loops already done for other channels on the same plant: a loop
        whose inner loops, design model and requirements are the same is not designed twice
        (the key holds the design model's states and the feedback paths so far).

    Returns
    -------
    dict
        Feedback name -> :class:`~smallpert.analysis.closed_loop.loops.Gains`, the same on every
        run.

    Raises
    ------
    DesignError
        If a loop has no design at all (a yaw damper that cannot reach ζ = 0.3).

    Examples
    --------
    >>> from smallpert.analysis.closed_loop.channels import Channel
    >>> from smallpert.analysis.closed_loop.loops import Feedback
    >>> g = NamedSystem([[-1.0]], [[2.0]], [[1.0]], 0, states=["theta"], inputs=["delta_T"],
    ...                 outputs=["theta"], name="plant")
    >>> ch = Channel("demo", "demo", "longitudinal", ("theta",),
    ...              (Feedback("pitch", "theta", "delta_T", 1.0, role="thrust"),), "theta",
    ...              "delta_T")
    >>> design_channel(g, ch)["pitch"].ki > 0
    True
    """
    plant = select_states(plant, channel.states)
    cache = {} if cache is None else cache
    designed: dict[str, Gains] = {}
    for index, f in enumerate(channel.feedbacks):
        reduced = _design_plant(plant, channel, index)
        key = (tuple(reduced.state_labels), reduced.A.tobytes(), reduced.B.tobytes(),
               channel.feedbacks[:index + 1], _disturbance(plant, channel, index))
        if key not in cache:
            design = _design_washout if f.law == "washout" else _design_pid
            cache[key] = design(plant, channel, index, designed)
        designed[f.name] = cache[key]
    return designed
