"""The scale factors between dimensional and dimensionless derivatives, and their texts.

A hand entry may be the derived one times a factor: the dimensional derivatives of
CR-2144 (already divided by m or I; Heffley & Jewell 1972, Section II) mixed with the
dimensionless coefficients (ρVS/2m, q̄S/m, q̄Sc̄/Iy, ... and, for rate and α̇ derivatives,
the c̄/2V and b/2V normalisations: ρVSc̄²/(4Iy), ρVSb²/(4Ix)), a power of V (a Yβ = V·Yv
slip) or 180/π. :func:`scale_factors` lists the factors tested on a whole entry,
:func:`coefficient_factor` the one factor of each derivative, tested on one term of an
entry (:mod:`smallpert.derivation.verify.hints`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from smallpert.derivation.verify.symbols import airspeed, symbol

__all__ = ["DEGREES", "DIMENSIONLESS", "QUANTITIES", "Factor", "coefficient_factor",
           "factor_names", "factor_text", "scale_factors"]

DIMENSIONLESS = ("dimensional and dimensionless derivatives mixed: {label} belongs to "
                  "the dimensionless equations, but CR-2144's dimensional derivatives are "
                  "already divided by m or I (Heffley & Jewell 1972, Section II)")
_RATE = ("a dimensionless rate normalisation ({label}) applied to a dimensional "
         "derivative: CR-2144 normalises rates by c̄/2V and b/2V in the dimensionless set "
         "only")
_SPEED = ("a unit slip by a power of V: for example Yβ = V·Yv used where Yv belongs, Yr "
          "taken as Yβ·V, or the change of variable β = v/V applied the wrong way")
DEGREES = "degrees and radians mixed"


@dataclass(frozen=True)
class Factor:
    """A scale factor a hand entry may be off by: label, expression, explanation, and
    the mass or inertia it holds (None for none)."""

    label: str
    expr: sp.Expr
    meaning: str
    inertia: str | None = None


# The mass or inertia each equation is divided by (smallpert.derivation.forms, row normalisation).
_ROW_INERTIA = {"u": "m", "w": "m", "v": "m", "beta": "m", "q": "Iy", "p": "Ix", "r": "Iz"}
_EQUATION_OF = {"m": "force", "Iy": "pitching-moment", "Ix": "rolling-moment",
                "Iz": "yawing-moment"}


#: The quantities the factors are made of, beyond the airspeed V = sqrt(U0² + W0²).
QUANTITIES = ("rho", "S", "m", "cbar", "b", "Ix", "Iy", "Iz")


def factor_names() -> tuple[str, ...]:
    """The names of every symbol in the scale factors (without building them).

    Examples
    --------
    >>> sorted(factor_names()) == sorted({s.name for f in scale_factors()
    ...                                   for s in f.expr.free_symbols})
    True
    """
    return (*QUANTITIES, "U0", "W0")


@lru_cache(maxsize=1)
def scale_factors() -> tuple[Factor, ...]:
    """The named scale factors tested, simplest first (each also as its reciprocal).

    Examples
    --------
    >>> [f.label for f in scale_factors()][:4]
    ['V', '1/V', 'V²', '1/V²']
    """
    rho, S, m, c, b, Ix, Iy, Iz = (symbol(n) for n in QUANTITIES)
    V = airspeed()
    simple = [("V", V, _SPEED), ("V²", V**2, _SPEED), ("c̄/(2V)", c / (2 * V), _RATE),
              ("b/(2V)", b / (2 * V), _RATE), ("c̄/V", c / V, _RATE), ("b/V", b / V, _RATE),
              ("c̄", c, _RATE), ("b", b, _RATE), ("180/π", 180 / sp.pi, DEGREES)]
    bases = [("ρVS/(2m)", "2m/(ρVS)", rho * V * S / (2 * m), "m"),
             ("ρVSc̄/(2Iy)", "2Iy/(ρVSc̄)", rho * V * S * c / (2 * Iy), "Iy"),
             ("ρVSb/(2Ix)", "2Ix/(ρVSb)", rho * V * S * b / (2 * Ix), "Ix"),
             ("ρVSb/(2Iz)", "2Iz/(ρVSb)", rho * V * S * b / (2 * Iz), "Iz")]
    dynamic = {"ρVS/(2m)": "q̄S/m", "ρVSc̄/(2Iy)": "q̄Sc̄/Iy", "ρVSb/(2Ix)": "q̄Sb/Ix",
               "ρVSb/(2Iz)": "q̄Sb/Iz"}
    out: list[Factor] = []
    for label, expr, meaning in simple:
        out.append(Factor(label, expr, meaning))
        out.append(Factor(f"1/{label}" if "/" not in label else _invert(label), 1 / expr,
                          meaning))
    for label, inverse, expr, inertia in bases:
        out.append(Factor(label, expr, DIMENSIONLESS, inertia))
        out.append(Factor(inverse, 1 / expr, DIMENSIONLESS, inertia))
        q_label = dynamic[label]
        out.append(Factor(f"{q_label} (= {label}·V)", expr * V, DIMENSIONLESS, inertia))
        out.append(Factor(f"1/({q_label})", 1 / (expr * V), DIMENSIONLESS, inertia))
        for name, multiplier in (("c̄", c), ("b", b), ("c̄/2", c / 2), ("b/2", b / 2),
                                 ("c̄/(2V)", c / (2 * V)),
                                 ("b/(2V)", b / (2 * V)), ("c̄/V", c / V), ("b/V", b / V),
                                 ("V·c̄", V * c), ("V·b", V * b), ("1/V", 1 / V)):
            # A rate or α̇ derivative's factor: C_mq·ρVSc̄²/(4Iy) is M_q (c̄/2V normalised).
            named = _RATE_LABELS.get((label, name))
            out.append(Factor(named[0] if named else f"{label}·{name}", expr * multiplier,
                              DIMENSIONLESS, inertia))
            out.append(Factor(named[1] if named else f"{inverse}/({name})",
                              1 / (expr * multiplier), DIMENSIONLESS, inertia))
    return tuple(out)


_RATE_LABELS = {("ρVSc̄/(2Iy)", "c̄/2"): ("ρVSc̄²/(4Iy)", "4Iy/(ρVSc̄²)"),
                ("ρVSb/(2Ix)", "b/2"): ("ρVSb²/(4Ix)", "4Ix/(ρVSb²)"),
                ("ρVSb/(2Iz)", "b/2"): ("ρVSb²/(4Iz)", "4Iz/(ρVSb²)"),
                ("ρVS/(2m)", "c̄/2"): ("ρVSc̄/(4m)", "4m/(ρVSc̄)"),
                ("ρVS/(2m)", "b/2"): ("ρVSb/(4m)", "4m/(ρVSb)")}


def _invert(label: str) -> str:
    top, _, bottom = label.partition("/")
    return f"{bottom.strip('()')}/{top}" if top != "1" else bottom


def factor_text(factor: Factor, value: float | None, row: str) -> str:
    """The hint for an entry that is the derived one times ``factor``.

    Parameters
    ----------
    factor : Factor
        The scale factor the entry is off by.
    value : float or None
        The factor's value at the aircraft values, or None without them.
    row : str
        The state of the entry's equation (``u``, ``q``, ``p``, ...), to name a wrong inertia.
    """
    at = f" (= {value:.4g} at these values)" if value is not None else ""
    text = (f"the entry is the derived one times {factor.label}{at}: "
            + factor.meaning.format(label=factor.label))
    own = _ROW_INERTIA.get(row)
    if factor.inertia is not None and own is not None and factor.inertia != own:
        text += (f"; {factor.inertia} belongs to the {_EQUATION_OF[factor.inertia]} "
                 f"equations, not to the {row} row: a sign that the set was solved with "
                 "another set's mass matrix")
    return text


def coefficient_factor(name: str) -> tuple[str, sp.Expr] | None:
    """The factor between a dimensional derivative and its dimensionless coefficient,
    ``name`` = coefficient × factor (label, expression), or None.

    CR-2144's normalisation (Heffley & Jewell 1972, Section II; Etkin & Reid 1996, Table
    4.4): a static derivative per unit speed is q̄S/(mV) = ρVS/(2m) (or ρVSc̄/(2Iy),
    ρVSb/(2Ix), ...) times its coefficient, a rate derivative carries c̄/2V or b/2V, an α̇
    derivative c̄/2V per unit of w, a control derivative q̄S/m (q̄Sc̄/Iy, q̄Sb/Ix, ...);
    force and variable of each name come from :mod:`smallpert.generated.metadata`.

    Parameters
    ----------
    name : str
        A dimensional derivative's name (``Mq``, or ``Lp_unprimed``).

    Examples
    --------
    >>> coefficient_factor("Mq")[0], coefficient_factor("Lda")[0]
    ('ρVSc̄²/(4Iy)', 'q̄Sb/Ix')
    """
    from smallpert.generated import metadata

    quantity = metadata.DIMENSIONAL.get(name.removesuffix("_unprimed"))
    if quantity is None or quantity.family != "derivative":
        return None
    rho, S, m, c, b = (symbol(n) for n in ("rho", "S", "m", "cbar", "b"))
    V = airspeed()
    inertia = {"X": "m", "Z": "m", "Y": "m", "M": "Iy", "L": "Ix", "N": "Iz"}[quantity.force]
    mass = m if inertia == "m" else symbol(inertia)
    length = sp.Integer(1) if inertia == "m" else (c if inertia == "Iy" else b)
    chord = c if quantity.group == "longitudinal" else b
    length_text = {"m": "", "Iy": "c̄", "Ix": "b", "Iz": "b"}[inertia]
    chord_text = "c̄" if quantity.group == "longitudinal" else "b"
    base = rho * V * S * length / (2 * mass)
    kind = ("control" if quantity.variable.startswith("d") else
            "rate" if quantity.variable in ("p", "q", "r") else
            "wdot" if quantity.variable in ("wdot", "udot") else "static")
    if kind == "static":
        return f"ρVS{length_text}/(2{inertia})", base
    if kind == "control":
        return f"q̄S{length_text}/{inertia}", base * V
    if kind == "rate":
        return (f"ρVS{length_text}{chord_text}/(4{inertia})".replace("c̄c̄", "c̄²")
                .replace("bb", "b²"), base * chord / 2)
    return f"ρS{length_text}{chord_text}/(4{inertia})".replace("c̄c̄", "c̄²"), \
        base * chord / (2 * V)
