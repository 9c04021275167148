"""Names, units and order of every state, input and parameter: defined once, here.

Everything downstream (the emitted code, python-control signal names, CasADi argument
names, LaTeX) takes its order from the tuples below, never from ``free_symbols`` or any
set. The names are stable: a hand derivation is checked against them entry by entry.

Units are US customary throughout (ft, slug, s, lbf, rad). Body axes: x forward, y right
wing, z down. Dimensional derivatives are mass-normalised: X and Z derivatives are divided
by the mass m, M derivatives by Iy, L derivatives by Ix and N derivatives by Iz
(CR-2144's convention, Heffley & Jewell 1972, Section II).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Quantity:
    """A named quantity: identifier, unit, one-line description and LaTeX symbol."""

    name: str
    unit: str
    description: str
    latex: str


def _q(name: str, unit: str, description: str, latex: str) -> Quantity:
    return Quantity(name, unit, description, latex)


# Nonlinear rigid-body state, body axes (Stevens & Lewis 2016, Table 2.5-1 ordering).
NONLINEAR_STATES: tuple[Quantity, ...] = (
    _q("u", "ft/s", "body-axis forward velocity", "u"),
    _q("v", "ft/s", "body-axis lateral velocity", "v"),
    _q("w", "ft/s", "body-axis vertical velocity (z down)", "w"),
    _q("p", "rad/s", "body-axis roll rate", "p"),
    _q("q", "rad/s", "body-axis pitch rate", "q"),
    _q("r", "rad/s", "body-axis yaw rate", "r"),
    _q("phi", "rad", "bank angle (Euler 3-2-1)", r"\phi"),
    _q("theta", "rad", "pitch attitude (Euler 3-2-1)", r"\theta"),
    _q("psi", "rad", "heading (Euler 3-2-1)", r"\psi"),
    _q("x_E", "ft", "north position (flat earth)", "x_E"),
    _q("y_E", "ft", "east position (flat earth)", "y_E"),
    _q("h", "ft", "altitude", "h"),
)

FORCES: tuple[Quantity, ...] = (
    _q("X", "lbf", "body-axis x force, aerodynamic and thrust", "X"),
    _q("Y", "lbf", "body-axis y force, aerodynamic and thrust", "Y"),
    _q("Z", "lbf", "body-axis z force, aerodynamic and thrust", "Z"),
)

MOMENTS: tuple[Quantity, ...] = (
    _q("L", "ft*lbf", "rolling moment about the body x-axis", r"\mathcal{L}"),
    _q("M", "ft*lbf", "pitching moment about the body y-axis", r"\mathcal{M}"),
    _q("N", "ft*lbf", "yawing moment about the body z-axis", r"\mathcal{N}"),
)

MASS_PROPERTIES: tuple[Quantity, ...] = (
    _q("m", "slug", "mass", "m"),
    _q("Ix", "slug*ft^2", "moment of inertia about the body x-axis", "I_x"),
    _q("Iy", "slug*ft^2", "moment of inertia about the body y-axis", "I_y"),
    _q("Iz", "slug*ft^2", "moment of inertia about the body z-axis", "I_z"),
    _q("Ixz", "slug*ft^2", "product of inertia, body axes (positive as in CR-2144)", "I_{xz}"),
    _q("g", "ft/s^2", "acceleration of gravity", "g"),
)

# Products of inertia that a laterally symmetric aircraft does not have; used only by
# the full-tensor Euler equations before the symmetry assumption is applied.
ASYMMETRIC_INERTIA: tuple[Quantity, ...] = (
    _q("Ixy", "slug*ft^2", "product of inertia xy (zero for a symmetric aircraft)", "I_{xy}"),
    _q("Iyz", "slug*ft^2", "product of inertia yz (zero for a symmetric aircraft)", "I_{yz}"),
)

CONTROLS: tuple[Quantity, ...] = (
    _q("delta_e", "rad", "elevator (stabilator) deflection, perturbation", r"\delta_e"),
    _q("delta_T", "lbf", "thrust change, perturbation", r"\delta_T"),
    _q("delta_a", "rad", "aileron deflection, perturbation", r"\delta_a"),
    _q("delta_r", "rad", "rudder deflection, perturbation", r"\delta_r"),
)

REFERENCE: tuple[Quantity, ...] = (
    _q("U0", "ft/s", "reference body-axis forward velocity, V cos(alpha0)", "U_0"),
    _q("W0", "ft/s", "reference body-axis vertical velocity, V sin(alpha0)", "W_0"),
    _q("theta0", "rad", "reference pitch attitude, alpha0 + gamma0", r"\theta_0"),
    _q("g", "ft/s^2", "acceleration of gravity", "g"),
)


def _derivatives(force: str, unit_of: dict[str, str], latex_force: str,
                 variables: tuple[tuple[str, str, str], ...], divisor: str,
                 suffix: str = "", prime: str = "", note: str = "") -> tuple[Quantity, ...]:
    """Quantities named force + variable, e.g. ``Xu`` = (1/m) dX/du."""
    out = []
    for variable, latex_variable, per in variables:
        out.append(_q(
            f"{force}{variable}{suffix}",
            unit_of[variable],
            f"(1/{divisor}) d{force}/d{variable}{note}, per {per}",
            f"{latex_force}{prime}_{{{latex_variable}}}",
        ))
    return tuple(out)


_LONGITUDINAL_VARIABLES = (
    ("u", "u", "ft/s of u"), ("w", "w", "ft/s of w"), ("wdot", r"\dot{w}", "ft/s^2 of wdot"),
    ("udot", r"\dot{u}", "ft/s^2 of udot"), ("q", "q", "rad/s of q"),
    ("de", r"\delta_e", "rad of elevator"),
    ("dT", r"\delta_T", "lbf of thrust"),
)
_FORCE_UNITS = {"u": "1/s", "w": "1/s", "wdot": "1", "udot": "1", "q": "ft/(s*rad)",
                "de": "ft/s^2/rad", "dT": "ft/s^2/lbf"}
_MOMENT_UNITS = {"u": "1/(ft*s)", "w": "1/(ft*s)", "wdot": "1/ft", "udot": "1/ft", "q": "1/s",
                 "de": "1/s^2/rad", "dT": "1/(s^2*ft*lbf)"}

LONGITUDINAL_DERIVATIVES: tuple[Quantity, ...] = (
    _derivatives("X", _FORCE_UNITS, "X", _LONGITUDINAL_VARIABLES, "m")
    + _derivatives("Z", _FORCE_UNITS, "Z", _LONGITUDINAL_VARIABLES, "m")
    + _derivatives("M", _MOMENT_UNITS, "M", _LONGITUDINAL_VARIABLES, "Iy")
)

_SIDE_UNITS = {"v": "1/s", "p": "ft/(s*rad)", "r": "ft/(s*rad)",
               "da": "ft/s^2/rad", "dr": "ft/s^2/rad"}
_ROLL_YAW_UNITS = {"beta": "1/s^2", "p": "1/s", "r": "1/s",
                   "da": "1/s^2/rad", "dr": "1/s^2/rad"}
_SIDE_VARIABLES = (
    ("v", "v", "ft/s of v"), ("p", "p", "rad/s of p"), ("r", "r", "rad/s of r"),
    ("da", r"\delta_a", "rad of aileron"), ("dr", r"\delta_r", "rad of rudder"),
)
_ROLL_YAW_VARIABLES = (
    ("beta", r"\beta", "rad of sideslip"), ("p", "p", "rad/s of p"), ("r", "r", "rad/s of r"),
    ("da", r"\delta_a", "rad of aileron"), ("dr", r"\delta_r", "rad of rudder"),
)

SIDE_FORCE_DERIVATIVES: tuple[Quantity, ...] = _derivatives(
    "Y", _SIDE_UNITS, "Y", _SIDE_VARIABLES, "m")

# Unprimed rolling and yawing derivatives (L/Ix, N/Iz), the form the Euler equations give.
UNPRIMED_ROLL_YAW_DERIVATIVES: tuple[Quantity, ...] = (
    _derivatives("L", _ROLL_YAW_UNITS, "L", _ROLL_YAW_VARIABLES, "Ix", suffix="_unprimed",
                 note=" (unprimed)")
    + _derivatives("N", _ROLL_YAW_UNITS, "N", _ROLL_YAW_VARIABLES, "Iz", suffix="_unprimed",
                   note=" (unprimed)")
)

# Primed derivatives, CR-2144's: the product of inertia folded in (see derivation.forms).
PRIMED_ROLL_YAW_DERIVATIVES: tuple[Quantity, ...] = (
    _derivatives("L", _ROLL_YAW_UNITS, "L", _ROLL_YAW_VARIABLES, "Ix", prime="'",
                 note=" primed: (L + (Ixz/Ix) N) G")
    + _derivatives("N", _ROLL_YAW_UNITS, "N", _ROLL_YAW_VARIABLES, "Iz", prime="'",
                   note=" primed: (N + (Ixz/Iz) L) G")
)

LONGITUDINAL_STATES = ("u", "w", "q", "theta")
LONGITUDINAL_EXTRA_STATES = ("x_E", "h")
LONGITUDINAL_INPUTS = ("delta_e", "delta_T")
LATERAL_STATES = ("beta", "p", "r", "phi")
LATERAL_EXTRA_STATES = ("psi", "y_E")
LATERAL_INPUTS = ("delta_a", "delta_r")

SIDESLIP = _q("beta", "rad", "sideslip angle perturbation, v/V", r"\beta")

ALL_QUANTITIES: dict[str, Quantity] = {
    q.name: q
    for group in (NONLINEAR_STATES, FORCES, MOMENTS, MASS_PROPERTIES, ASYMMETRIC_INERTIA,
                  CONTROLS, REFERENCE, LONGITUDINAL_DERIVATIVES, SIDE_FORCE_DERIVATIVES,
                  UNPRIMED_ROLL_YAW_DERIVATIVES, PRIMED_ROLL_YAW_DERIVATIVES, (SIDESLIP,))
    for q in group
}


def quantity(name: str) -> Quantity:
    """Return the documented quantity called ``name``."""
    return ALL_QUANTITIES[name]
