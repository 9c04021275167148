"""Design and evaluate every loop of a condition; the JSON record of each.

Loops that share inner loops (``theta_elevator``, ``pitch_hold`` and ``speed_hold`` share
the pitch loop) form one group, designed once in one process; the groups run in parallel
processes, one per core, and the result does not depend on how many (each group's design
is deterministic and independent of the others). The report around these records is
:mod:`smallpert.analysis.reports.control_report`; the figures (the student report's Figures 2–4
redone) are :mod:`smallpert.analysis.reports.control_figures`.
"""

from __future__ import annotations

import math
import multiprocessing
import time
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from threadpoolctl import threadpool_limits

from smallpert.analysis.closed_loop.channels import ACTUATOR_LAGS, CHANNELS, Channel, get_channel
from smallpert.analysis.closed_loop.design import DUTCH_ROLL_DAMPING, DesignError, design_channel
from smallpert.analysis.closed_loop.loops import Feedback, Gains, build_loop, select_states
from smallpert.analysis.closed_loop.lqr import (
    LQR_LOOPS,
    LqrLoop,
    build_lqr_loop,
    design_lqr,
    get_lqr_set,
)
from smallpert.analysis.closed_loop.metrics import LoopEvaluation, evaluate_loop
from smallpert.analysis.closed_loop.requirements import ROLES, assess
from smallpert.analysis.closed_loop.system import NamedSystem, named_system
from smallpert.analysis.cores import usable_cores
from smallpert.analysis.linear.transfer import transmission_zeros
from smallpert.generated import metadata

__all__ = ["LOOP_NAMES", "DesignedLoop", "design_loops", "lateral_stabilization",
           "loop_family", "loop_inputs", "loop_record", "stabilization_statement"]

LOOP_NAMES: tuple[str, ...] = tuple(c.name for c in CHANNELS) + tuple(s.name for s in LQR_LOOPS)
SPIRAL_REGION = 0.1  # rad/s: poles this close to the origin are the spiral's neighbourhood
#: What a design on extreme data can raise besides DesignError: reported in the loop's row.
_NUMERIC_FAILURES = (DesignError, np.linalg.LinAlgError, ValueError, ArithmeticError)
Progress = Callable[[str, int, int, float], None]


@dataclass
class DesignedLoop:
    """A designed closed loop, ready to evaluate and plot (``closed`` is None, and
    ``design_error`` says why, if no design exists)."""

    name: str
    title: str
    family: str
    model: str
    closed: NamedSystem | None
    opened: dict[str, NamedSystem]
    output: str
    disturbance: str
    command_step: float
    disturbance_step: float
    horizon: float
    gains: dict[str, Any]
    role: str = "attitude"
    compare_with: str = ""
    alternative_to: str = ""
    limitation: str = ""
    plant_zeros_rhp: list[complex] = field(default_factory=list)
    design: Any = field(default=None, repr=False)
    evaluation: LoopEvaluation | None = field(default=None, repr=False)
    design_error: str | None = None
    seconds: float = 0.0

    @property
    def command(self) -> str:
        """Name of the command input."""
        return f"{self.output}_ref"


def _lqr_spec(name: str) -> LqrLoop | None:
    return next((spec for spec in LQR_LOOPS if spec.name == name), None)


def loop_family(name: str) -> str:
    """``"longitudinal"`` or ``"lateral"``: the linear model a loop needs.

    Parameters
    ----------
    name : str
        A loop name (a channel or LQR set).

    Examples
    --------
    >>> loop_family("lqr_heading"), loop_family("pitch_hold")
    ('lateral', 'longitudinal')
    """
    spec = _lqr_spec(name)
    return get_lqr_set(spec.lqr_set).model if spec else get_channel(name).model


def loop_inputs(name: str) -> tuple[str, ...]:
    """The plant inputs a loop drives (what the condition must give derivatives of).

    Parameters
    ----------
    name : str
        A loop name (a channel or LQR set).

    Examples
    --------
    >>> loop_inputs("heading_hold"), loop_inputs("lqr_pitch")
    (('delta_r', 'delta_a'), ('delta_e', 'delta_T'))
    """
    spec = _lqr_spec(name)
    if spec:
        return tuple(get_lqr_set(spec.lqr_set).inputs)
    # an outer loop drives an inner loop's command (phi, r), not a plant input
    return tuple(dict.fromkeys(f.drives for f in get_channel(name).feedbacks
                               if f.drives in metadata.CONTROLS))


def _group_key(name: str) -> Any:
    """Loops whose designs share an inner loop have the same key."""
    if _lqr_spec(name):
        return ("lqr",)
    channel = get_channel(name)
    return (channel.model, channel.feedbacks[0])


def _gains_dict(g: Gains, law: str) -> dict[str, float]:
    if law == "washout":
        return {"kp": g.kp, "tw": g.tw}
    if law == "p":
        return {"kp": g.kp}
    return {"kp": g.kp, "ki": g.ki, "kd": g.kd, "tf": g.tf, "b": g.b}


def _channel_loop(models: Mapping[str, NamedSystem], channel: Channel,
                  cache: dict[Any, Gains]) -> DesignedLoop:
    common: dict[str, Any] = dict(name=channel.name, title=channel.title, family=channel.family,
                  model=channel.model, output=channel.command,
                  disturbance=f"d_{channel.disturbance}", command_step=channel.command_step,
                  disturbance_step=channel.disturbance_step, horizon=channel.horizon,
                  role=channel.role, alternative_to=channel.alternative_to,
                  limitation=channel.limitation)
    plant = select_states(models[channel.model], channel.states)
    common["plant_zeros_rhp"] = _right_half_plane_zeros(plant, channel)
    try:
        gains = design_channel(models[channel.model], channel, cache)
        loop = DesignedLoop(
            closed=build_loop(plant, channel.feedbacks, gains, ACTUATOR_LAGS),
            opened={f.name: build_loop(plant, channel.feedbacks, gains, ACTUATOR_LAGS,
                                       break_at=f.name) for f in channel.feedbacks},
            gains={k: _gains_dict(g, channel.feedback(k).law) for k, g in gains.items()},
            design=gains, **common)
    except _NUMERIC_FAILURES as error:
        return DesignedLoop(closed=None, opened={}, gains={},
                            design_error=f"design failed: {error}", **common)
    return loop


def _right_half_plane_zeros(plant: NamedSystem, channel: Channel) -> list[complex]:
    """Zeros with positive real part of the plant path from the surface (or thrust) the
    channel ends on to its commanded output: what limits any loop on that path (an inner
    loop on the same input cannot move them)."""
    drives = channel.command
    while drives not in plant.input_labels:
        drives = next(f.drives for f in channel.feedbacks if f.measured == drives)
    path = plant[channel.command, drives]
    if not path.nstates:
        return []
    try:
        # the zero dynamics (linear.transfer): no infinite generalized eigenvalue of the
        # Rosenbrock pencil can pass for a huge zero, as QZ's can on a full plant (3e17)
        zeros = transmission_zeros(np.eye(path.nstates), path.A, path.B[:, 0], path.C[0],
                                   float(path.D[0, 0]))
    except np.linalg.LinAlgError:
        return []
    return sorted((complex(z) for z in zeros if z.real > 1e-9), key=lambda z: (abs(z), z.imag))


def _lqr_loop(models: Mapping[str, NamedSystem], spec: LqrLoop,
              cache: dict[Any, Any]) -> DesignedLoop:
    lqr_set = get_lqr_set(spec.lqr_set)
    plant = models[lqr_set.model]
    common: dict[str, Any] = dict(name=spec.name, title=f"{lqr_set.title}: {spec.tracked} step",
                                  family="lqr",
                  model=lqr_set.model, output=spec.tracked,
                  disturbance=f"d_{spec.disturbance}", command_step=spec.command_step,
                  disturbance_step=spec.disturbance_step, horizon=spec.horizon,
                  role=spec.role, compare_with=spec.compare_with)
    try:
        if spec.lqr_set not in cache:
            cache[spec.lqr_set] = design_lqr(plant, lqr_set)
        k = cache[spec.lqr_set]
        return DesignedLoop(
            closed=build_lqr_loop(plant, lqr_set, k),
            opened={u: build_lqr_loop(plant, lqr_set, k, break_at=u) for u in lqr_set.inputs},
            gains={"K": k.tolist(), "inputs": list(lqr_set.inputs),
                   "states": list(_lqr_state_names(lqr_set))}, **common)
    except _NUMERIC_FAILURES as error:
        return DesignedLoop(closed=None, opened={}, gains={},
                            design_error=f"design failed: {error}", **common)


def _design_group(models: Mapping[str, NamedSystem], names: Sequence[str]
                  ) -> list[DesignedLoop]:
    """Design, build and evaluate the loops of one group (in a worker process)."""
    cache: dict[Any, Any] = {}
    loops = []
    # one BLAS thread: every matrix here is small, and OpenBLAS threads left spinning after
    # a threaded product take the core of the other worker process (measured: all loops on
    # two cores 1.7 s, median of 12 runs, against 2.2 s with the default threads)
    with threadpool_limits(limits=1, user_api="blas"):
        for name in names:
            start = time.perf_counter()
            spec = _lqr_spec(name)
            loop = (_lqr_loop(models, spec, cache) if spec
                    else _channel_loop(models, get_channel(name), cache))
            if loop.closed is not None:
                try:
                    loop.evaluation = evaluate_loop(
                        loop.closed, loop.opened, command=loop.command, output=loop.output,
                        disturbance=loop.disturbance, command_step=loop.command_step,
                        disturbance_step=loop.disturbance_step, horizon=loop.horizon)
                except _NUMERIC_FAILURES as error:
                    loop.design_error = f"evaluation failed: {error}"
            loop.seconds = time.perf_counter() - start
            loops.append(loop)
    return loops


def _workers(requested: int | None, groups: int) -> int:
    if requested is not None:
        return max(1, min(requested, groups))
    return max(1, min(usable_cores(), groups))


def design_loops(models: Mapping[str, NamedSystem], names: Sequence[str] | None = None, *,
                 workers: int | None = None, progress: Progress | None = None
                 ) -> list[DesignedLoop]:
    """Design, build and evaluate the named loops (default: all) on the given plants.

    ``models`` maps ``"longitudinal"`` and ``"lateral"`` (extended) to NamedSystem plants;
    a missing family makes its loops unavailable (KeyError). Loops that share inner loops
    are designed together once; the groups run in ``workers`` processes (default: one per
    available core). ``progress(name, done, total, seconds)`` is called as each loop is
    finished. A loop that has no design is returned with ``closed`` None and its reason.

    Parameters
    ----------
    models : mapping of str to NamedSystem
        ``"longitudinal"`` and ``"lateral"`` (extended) plants; either may be missing.
    names : sequence of str, optional
        Loops to design (default all).
    workers : int, optional
        Number of processes (default one per available core).
    progress : callable, optional
        Called as ``progress(name, done, total, seconds)`` when each loop is finished.

    Examples
    --------
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> from smallpert.analysis.linear.statespace import longitudinal_statespace
    >>> models = {"longitudinal": longitudinal_statespace(load_aircraft("f104a").condition("FC1"))}
    >>> [loop.name for loop in design_loops(models, ["theta_elevator"])]
    ['theta_elevator']
    """
    names = list(LOOP_NAMES if names is None else names)
    for name in names:
        models[loop_family(name)]  # KeyError for a family without data
    plants = {k: named_system(v) for k, v in models.items()}
    groups: dict[Any, list[str]] = {}
    for name in names:
        groups.setdefault(_group_key(name), []).append(name)
    # longest first, so that the pool does not end waiting for one late big group: first
    # the groups with a loop whose structure is known to miss a requirement (its design
    # runs the global stage, the costliest: a quarter of the command's design time for
    # phi_rudder alone), then by the number of feedbacks to design
    ordered = sorted(groups.values(), key=lambda g: (
        not any(get_channel(n).limitation for n in g if not _lqr_spec(n)),
        -sum(len(get_channel(n).feedbacks) if not _lqr_spec(n) else 0.5 for n in g)))
    count = _workers(workers, len(ordered))
    done: dict[str, DesignedLoop] = {}

    def finished(loops: list[DesignedLoop]) -> None:
        for loop in loops:
            done[loop.name] = loop
            if progress is not None:
                progress(loop.name, len(done), len(names), loop.seconds)

    if count == 1:
        for group in ordered:
            finished(_design_group(plants, group))
    else:
        context = multiprocessing.get_context(
            "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn")
        with ProcessPoolExecutor(max_workers=count, mp_context=context) as pool:
            futures = [pool.submit(_design_group, plants, group) for group in ordered]
            for future in as_completed(futures):
                finished(future.result())
    return [done[name] for name in names]


def _lqr_state_names(lqr_set: Any) -> list[str]:
    return (list(lqr_set.states) + [f"{u}_act" for u in lqr_set.inputs]
            + [f"{y}_integral" for y in lqr_set.tracked])


def _finite(x: float | None) -> float | None:
    return float(x) if x is not None and math.isfinite(x) else None


def _unit(signal: str) -> str:
    return metadata.SIGNALS[signal].unit if signal in metadata.SIGNALS else ""


def loop_record(loop: DesignedLoop) -> dict[str, Any]:
    """Return the JSON record of one loop: plant units, strict JSON (``null`` where a value
    does not exist: a margin with no crossing, any figure of an unstable or undesigned
    loop), and the verdict against its requirements computed from these same numbers.

    Parameters
    ----------
    loop : DesignedLoop
        A designed (or undesignable) loop (:func:`design_loops`).

    Examples
    --------
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> from smallpert.analysis.linear.statespace import longitudinal_statespace
    >>> models = {"longitudinal": longitudinal_statespace(load_aircraft("f104a").condition("FC1"))}
    >>> record = loop_record(design_loops(models, ["theta_elevator"])[0])
    >>> record["closed_loop_stable"], record["requirements_met"]
    (True, True)
    """
    ev = loop.evaluation
    stable = bool(ev is not None and ev.stable and loop.design_error is None)
    margins = list(ev.margins.values()) if ev is not None and stable else []

    def worst(field_name: str, pick: Callable[..., float]) -> float | None:
        return _finite(pick(getattr(m, field_name) for m in margins)) if margins else None

    step = ev.step if ev is not None and stable else None
    peak = ev.disturbance_peak if ev is not None and stable else None
    record: dict[str, Any] = {
        "title": loop.title, "family": loop.family, "model": loop.model, "role": loop.role,
        "alternative_to": loop.alternative_to or None, "compare_with": loop.compare_with or None,
        "limitation": loop.limitation or None,
        "plant_zeros_rhp": [[z.real, z.imag] for z in loop.plant_zeros_rhp],
        "command": loop.command, "output": loop.output, "disturbance": loop.disturbance,
        "command_step": loop.command_step, "disturbance_step": loop.disturbance_step,
        "output_unit": _unit(loop.output),
        "disturbance_unit": _unit(loop.disturbance.removeprefix("d_")),
        "gains": loop.gains, "designed": loop.closed is not None,
        "design_error": loop.design_error,
        "closed_loop_poles": ([[_finite(float(p.real)), _finite(float(p.imag))] for p in ev.poles]
                              if ev is not None else []),
        "closed_loop_stable": stable,
        "slowest_time_constant_s": _finite(ev.slowest_time_constant_s) if stable and ev else None,
        "gain_margin_db": worst("gain_margin_db", min),
        "lower_gain_margin_db": worst("lower_gain_margin_db", max),
        "phase_margin_deg": worst("phase_margin_deg", min),
        "delay_margin_s": worst("delay_margin_s", min),
        "margins_per_loop": {k: {f: _finite(getattr(m, f)) for f in m.__dataclass_fields__}
                             for k, m in (ev.margins.items() if ev and stable else ())},
        "rise_time_s": _finite(step.rise_time_s) if step else None,
        "settling_time_s": _finite(step.settling_time_s) if step else None,
        "overshoot_percent": _finite(step.overshoot_percent) if step else None,
        "bandwidth_rad_s": _finite(ev.bandwidth_rad_s) if stable and ev else None,
        "steady_state_error_command": (_finite(ev.steady_state_error_command_fvt)
                                       if stable and ev else None),
        "steady_state_error_command_simulated": (
            _finite(ev.steady_state_error_command_simulated) if stable and ev else None),
        "steady_state_error_disturbance": (_finite(ev.steady_state_error_disturbance_fvt)
                                           if stable and ev else None),
        "steady_state_error_disturbance_simulated": (
            _finite(ev.steady_state_error_disturbance_simulated) if stable and ev else None),
        "disturbance_peak": _finite(peak.value) if peak else None,
        "disturbance_peak_time_s": _finite(peak.time_s) if peak else None,
    }
    checks = assess(record, ROLES[loop.role])
    record["requirements"] = {c.name: c.as_dict() for c in checks}
    record["requirements_met"] = all(c.met for c in checks)
    record["not_met"] = list(dict.fromkeys(c.reason for c in checks if not c.met))
    record["meets_margin_requirements"] = stable and all(
        c.met for c in checks if c.name.endswith("margin"))
    return record


def lateral_stabilization(plant: NamedSystem, gains: Mapping[str, Gains]
                          ) -> list[dict[str, Any]]:
    """Say which lateral loop stabilises the bare Dutch roll and spiral, loop by loop.

    The roll-attitude hold with yaw damper is closed in every subset of its loops; the
    Dutch-roll pole is the closed-loop pole nearest the bare one, and the spiral counts as
    stabilised when every pole within 0.1 rad/s of the origin is in the left half plane.

    Parameters
    ----------
    plant : NamedSystem
        The lateral extended plant.
    gains : mapping of str to Gains
        The roll-hold channel's designed gains, by feedback name.

    Examples
    --------
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> from smallpert.analysis.closed_loop.design import design_channel
    >>> from smallpert.analysis.linear.statespace import lateral_statespace
    >>> plant = lateral_statespace(load_aircraft("f104a").condition("FC1"), extended=True)
    >>> rows = lateral_stabilization(plant, design_channel(plant, get_channel("roll_hold")))
    >>> [(r["loops"], r["spiral_stable"]) for r in rows]  # doctest: +NORMALIZE_WHITESPACE
    [('bare airframe', False), ('yaw_damper only', False), ('roll only', True),
     ('yaw_damper + roll', True)]
    """
    channel = get_channel("roll_hold")
    reduced = select_states(plant, channel.states)
    bare = np.linalg.eigvals(reduced.A)
    dutch_roll = bare[np.argmax(bare.imag)]
    configurations: list[tuple[str, tuple[Feedback, ...]]] = (
        [("bare airframe", ())] + [(f"{f.name} only", (f,)) for f in channel.feedbacks])
    configurations.append(("yaw_damper + roll", channel.feedbacks))
    rows = []
    for label, feedbacks in configurations:
        if feedbacks:
            poles = np.linalg.eigvals(build_loop(reduced, feedbacks, gains, ACTUATOR_LAGS).A)
        else:
            poles = bare
        dr = poles[np.argmin(np.abs(poles - dutch_roll))]
        slow = poles[np.abs(poles) < SPIRAL_REGION]
        rows.append({"loops": label, "dutch_roll_pole": [float(dr.real), float(abs(dr.imag))],
                     "dutch_roll_damping": float(-dr.real / abs(dr)),
                     "dutch_roll_stable": bool(dr.real < 0.0),
                     "slow_poles": [[float(p.real), float(p.imag)] for p in slow],
                     "spiral_stable": bool(np.all(slow.real < 0.0)),
                     "all_stable": bool(np.all(poles.real < 0.0))})
    return rows


def stabilization_statement(rows: Sequence[Mapping[str, Any]]) -> str:
    """One paragraph naming the loop that stabilises each divergent bare-airframe mode.

    Parameters
    ----------
    rows : sequence of mapping
        The rows of :func:`lateral_stabilization`.

    Examples
    --------
    >>> row = {"dutch_roll_damping": -0.03, "dutch_roll_stable": False, "spiral_stable": False,
    ...        "all_stable": False}
    >>> rows = [row | {"loops": "bare airframe"},
    ...         row | {"loops": "roll only", "spiral_stable": True},
    ...         row | {"loops": "roll", "all_stable": True}]
    >>> "the spiral is stabilised by `roll`" in stabilization_statement(rows)
    True
    """
    bare, *subsets = rows
    single = [r for r in subsets if r["loops"].endswith(" only")]
    parts = [(f"Bare airframe: Dutch roll ζ = {bare['dutch_roll_damping']:.4f} "
             f"({'stable' if bare['dutch_roll_stable'] else 'divergent'}), spiral "
             f"{'stable' if bare['spiral_stable'] else 'divergent'}.")]
    for r in single:
        name = r["loops"].removesuffix(" only")
        parts.append(f"With `{name}` alone: Dutch roll ζ = {r['dutch_roll_damping']:.3f} "
                     f"({'stable' if r['dutch_roll_stable'] else 'divergent'}), spiral "
                     f"{'stable' if r['spiral_stable'] else 'divergent'}.")

    def by(mode: str) -> str:
        if bare[f"{mode}_stable"]:
            return "is stable on the bare airframe"
        names = [f"`{r['loops'].removesuffix(' only')}`" for r in single if r[f"{mode}_stable"]]
        return f"is stabilised by {', '.join(names)}" if names else "needs more than one loop"

    parts.append(f"So the Dutch roll {by('dutch_roll')} (the yaw damper is designed to place "
                 f"it at ζ = {DUTCH_ROLL_DAMPING}), and the spiral {by('spiral')}; with "
                 f"{rows[-1]['loops']} closed all poles are "
                 f"{'in the left half plane' if rows[-1]['all_stable'] else 'NOT all stable'}.")
    return " ".join(parts)
