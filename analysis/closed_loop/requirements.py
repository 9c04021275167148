"""What every closed loop must meet, and the verdict of one evaluated loop against it.

The requirements, per loop role (the output the loop holds):

=====================  =================================================================
stability margins      GM ≥ 6 dB (and ≤ −6 dB downward where the loop needs a minimum
                       gain) and PM ≥ 45° at every break point, loop at a time:
                       MIL-F-9490D, §3.1.3.6, the margins it asks of a flight-control
                       loop whose mode lies above 0.06 Hz
overshoot              of the step-command response; 20 % for attitude and speed holds
                       (a dominant second-order pair with ζ ≥ 0.46), 10 % for heading,
                       where overshooting a selected heading is a heading error
slowest mode           every closed-loop pole's time constant ≤ 20 s, so that a gust's
                       effect is gone (to 2 %, four time constants) within about 80 s:
                       a hold mode that takes minutes holds nothing
bandwidth              −3 dB bandwidth of command → output: ≥ 1 rad/s for attitude
                       loops (a twentieth of the 0.05 s surface actuators' 20 rad/s), ≥ 0.1
                       rad/s for thrust loops (the engine lag is 1 s) and for heading
                       (about a tenth of the inner roll loop's); ≥ 0.3 rad/s for bank by
                       rudder, whose path has a right-half-plane zero near 1 rad/s (about
                       z/3: a zero z bounds the bandwidth below about z/2, Skogestad &
                       Postlethwaite, *Multivariable Feedback Control*, 2005, §5.6)
inner loops            a loop inside a commanded one (yaw rate inside bank by rudder): its
                       margins only; the loop around it bears the response requirements
steady-state error     zero after a step command and after a step at the plant input
                       (integral action): |e(∞)| ≤ 1e-6 of the step
=====================  =================================================================

Only the margins are a published figure; the other values are this project's statement of
what an autopilot loop of each role should do (assumptions, stated here once and printed
with every report). A verdict is computed from the same numbers the report prints
(:func:`assess`); an unstable closed loop meets nothing.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from smallpert.analysis.beside import digits_beside

__all__ = ["ATTITUDE", "HEADING", "ROLES", "THRUST", "Check", "Requirements", "assess",
           "requirements_text"]


@dataclass(frozen=True)
class Requirements:
    """The requirements of one loop role (units: dB, deg, %, s, rad/s; error relative)."""

    role: str
    gain_margin_db: float = 6.0
    phase_margin_deg: float = 45.0
    overshoot_percent: float = 20.0
    slowest_time_constant_s: float = 20.0
    bandwidth_rad_s: float = 1.0
    steady_state_error: float = 1e-6


ATTITUDE = Requirements("attitude", bandwidth_rad_s=1.0)
THRUST = Requirements("thrust", bandwidth_rad_s=0.1)
HEADING = Requirements("heading", overshoot_percent=10.0, bandwidth_rad_s=0.1)
RUDDER_ROLL = Requirements("rudder_roll", bandwidth_rad_s=0.3)
INNER = Requirements("inner", overshoot_percent=math.inf, slowest_time_constant_s=math.inf,
                     bandwidth_rad_s=0.0)
ROLES: Mapping[str, Requirements] = {r.role: r for r in (ATTITUDE, THRUST, HEADING,
                                                         RUDDER_ROLL, INNER)}


@dataclass(frozen=True)
class Check:
    """One requirement against one loop: the value (None where it does not exist), the
    limit, whether it is met, and why not."""

    name: str
    value: float | None
    limit: float
    unit: str
    met: bool
    reason: str | None

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"value": self.value, "limit": self.limit, "unit": self.unit, "met": self.met,
                "reason": self.reason}


def _finite(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else float(x)


def assess(record: Mapping[str, Any], requirements: Requirements) -> list[Check]:
    """Check one loop's record against its requirements.

    The record has the fields of
    :func:`smallpert.analysis.closed_loop.evaluation.loop_record`.

    Margins that do not exist (``None``: no crossing) cannot be violated. Any other value
    that does not exist fails its requirement. If the closed loop is unstable, every check
    fails with that reason.

    Parameters
    ----------
    record : mapping
        The loop's record (:func:`smallpert.analysis.closed_loop.evaluation.loop_record`).
    requirements : Requirements
        What the loop's role must meet.

    Examples
    --------
    >>> record = {"closed_loop_stable": True, "gain_margin_db": 8.0,
    ...           "lower_gain_margin_db": None, "phase_margin_deg": 40.0,
    ...           "overshoot_percent": 12.0, "slowest_time_constant_s": 3.0,
    ...           "bandwidth_rad_s": 2.0, "steady_state_error_command": 0.0,
    ...           "steady_state_error_disturbance": 0.0, "command_step": 0.01745,
    ...           "disturbance_step": 0.01745}
    >>> [c.reason for c in assess(record, ATTITUDE) if not c.met]
    ['PM 40° < 45°']
    """
    r = requirements
    if not record.get("closed_loop_stable"):
        reason = record.get("design_error") or "closed loop unstable"
        return [Check(name, None, limit, unit, False, reason) for name, limit, unit in (
            ("gain_margin", r.gain_margin_db, "dB"),
            ("lower_gain_margin", -r.gain_margin_db, "dB"),
            ("phase_margin", r.phase_margin_deg, "deg"),
            ("overshoot", r.overshoot_percent, "%"),
            ("slowest_time_constant", r.slowest_time_constant_s, "s"),
            ("bandwidth", r.bandwidth_rad_s, "rad/s"),
            ("steady_state_error", r.steady_state_error, "of the step"))]
    checks = []

    def at_most(name: str, value: float | None, limit: float, unit: str, label: str,
                missing_ok: bool = False) -> None:
        value = _finite(value)
        if value is None:
            checks.append(Check(name, None, limit, unit, missing_ok,
                                None if missing_ok else f"{label} does not exist"))
            return
        met = value <= limit + 1e-9 * max(1.0, abs(limit))
        shown = f"{value:.{digits_beside(value, limit)}g}"  # never printed as the limit
        checks.append(Check(name, value, limit, unit, met,
                            None if met else f"{label} {shown}{unit} > {limit:g}{unit}"))

    def at_least(name: str, value: float | None, limit: float, unit: str, label: str,
                 missing_ok: bool = False) -> None:
        value = _finite(value)
        if value is None:
            checks.append(Check(name, None, limit, unit, missing_ok,
                                None if missing_ok else f"{label} does not exist"))
            return
        met = value >= limit - 1e-9 * max(1.0, abs(limit))
        shown = f"{value:.{digits_beside(value, limit)}g}"
        checks.append(Check(name, value, limit, unit, met,
                            None if met else f"{label} {shown}{unit} < {limit:g}{unit}"))

    at_least("gain_margin", record.get("gain_margin_db"), r.gain_margin_db, " dB", "GM",
             missing_ok=True)
    at_most("lower_gain_margin", record.get("lower_gain_margin_db"), -r.gain_margin_db, " dB",
            "lower GM", missing_ok=True)
    at_least("phase_margin", record.get("phase_margin_deg"), r.phase_margin_deg, "°", "PM",
             missing_ok=True)
    at_most("overshoot", record.get("overshoot_percent"), r.overshoot_percent, " %",
            "overshoot")
    at_most("slowest_time_constant", record.get("slowest_time_constant_s"),
            r.slowest_time_constant_s, " s", "slowest time constant")
    at_least("bandwidth", record.get("bandwidth_rad_s"), r.bandwidth_rad_s, " rad/s",
             "bandwidth")
    errors = [abs(e) / step for e, step in (
        (record.get("steady_state_error_command"), record.get("command_step")),
        (record.get("steady_state_error_disturbance"), record.get("disturbance_step")))
        if e is not None and step]
    worst = max(errors) if len(errors) == 2 else None
    at_most("steady_state_error", worst, r.steady_state_error, " of the step",
            "steady-state error")
    return [Check(c.name, c.value, c.limit, c.unit.strip(), c.met, c.reason) for c in checks]


def requirements_text(roles: Mapping[str, Requirements] = ROLES) -> str:
    """One paragraph stating the requirements, generated from the values in force.

    Parameters
    ----------
    roles : mapping of str to Requirements, default ROLES
        The requirements by role.

    Examples
    --------
    >>> requirements_text().split(";")[0][:60]
    'Requirements (every loop): GM ≥ 6 dB (≤ −6 dB downward) and '
    """
    first = next(iter(roles.values()))
    parts = [f"Requirements (every loop): GM ≥ {first.gain_margin_db:g} dB (≤ "
             f"−{first.gain_margin_db:g} dB downward) and PM ≥ {first.phase_margin_deg:g}° at "
             "every break point (MIL-F-9490D §3.1.3.6); slowest closed-loop time constant ≤ "
             f"{first.slowest_time_constant_s:g} s; zero steady-state error to a step command "
             "and a step disturbance at the plant input"]
    for r in roles.values():
        if math.isinf(r.overshoot_percent):
            parts.append(f"{r.role.replace('_', ' ')} loops (a loop inside a commanded one, "
                         "which bears the response requirements): margins only")
            continue
        parts.append(f"{r.role.replace('_', ' ')} loops: overshoot ≤ {r.overshoot_percent:g} "
                     f"%, bandwidth ≥ {r.bandwidth_rad_s:g} rad/s")
    return "; ".join(parts) + " (project requirements except the margins; "\
        "analysis/closed_loop/requirements.py gives the reasons)."
