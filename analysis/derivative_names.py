"""Canonical names and units of the stability derivatives, defined once.

The names are those of the aircraft file format, of ``smallpert data show --json`` and of the
keyword arguments of ``generated.longitudinal.matrices`` / ``generated.lateral.matrices``.
Conventions follow NASA CR-2144 (Heffley & Jewell 1972), Section II:

- dimensional derivatives: body axes; forces divided by the mass (X/m, Z/m, Y/m), the
  pitching moment by Iy (M/Iy); lateral L and N primed (the product of inertia folded in);
  ``Yda``/``Ydr`` are (1/m)·∂Y/∂δ in ft/s² per rad (CR-2144's Y*δ times V);
- dimensionless derivatives: stability axes, per radian, rates normalised by c̄/2V
  (longitudinal) or b/2V (lateral); CL and CD are the trim values; û = ΔV/V0.

Unit strings are templates for a unit system: ``{L}`` length, ``{M}`` mass, ``{F}`` force,
``{A}`` the declared unit of angle-valued quantities. Rendered with ft, slug, lbf, rad they are
the internal units of smallpert and are parsable by pint. Radians of rates and of angular
accelerations are written out (``rad/{L}/s``) so that a value given as ``"... /deg"`` can be
told apart from one in ``"... rad/s**2/deg"``.

Examples
--------
>>> LONGITUDINAL_DIMENSIONAL[:3]
('Xu', 'Xw', 'Xwdot')
>>> internal_unit("Mw")
'rad/ft/s'
"""

from __future__ import annotations

#: Dimensional longitudinal derivatives, in the order of generated.longitudinal.PARAMETERS.
LONGITUDINAL_DIMENSIONAL: tuple[str, ...] = (
    "Xu", "Xw", "Xwdot", "Xudot", "Xq", "Xde", "XdT",
    "Zu", "Zw", "Zwdot", "Zudot", "Zq", "Zde", "ZdT",
    "Mu", "Mw", "Mwdot", "Mudot", "Mq", "Mde", "MdT",
)

#: Dimensional lateral derivatives (L, N primed), in the order of generated.lateral.PARAMETERS.
LATERAL_DIMENSIONAL: tuple[str, ...] = (
    "Yv", "Yp", "Yr", "Yda", "Ydr",
    "Lbeta", "Lp", "Lr", "Lda", "Ldr",
    "Nbeta", "Np", "Nr", "Nda", "Ndr",
)

#: Dimensionless longitudinal coefficients and derivatives (stability axes, per rad).
LONGITUDINAL_DIMENSIONLESS: tuple[str, ...] = (
    "CL", "CD", "CLa", "CDa", "Cma", "CLq", "Cmq", "CLadot", "Cmadot",
    "CLu", "CDu", "Cmu", "CLde", "CDde", "Cmde",
)

#: Dimensionless lateral derivatives (stability axes, per rad).
LATERAL_DIMENSIONLESS: tuple[str, ...] = (
    "CYb", "Clb", "Cnb", "CYp", "Clp", "Cnp", "CYr", "Clr", "Cnr",
    "CYda", "Clda", "Cnda", "CYdr", "Cldr", "Cndr",
)

#: Alternative spellings a file may use for lateral entries, as CR-2144 prints them:
#: Yβ = V·Yv (ft/s² per rad) and Y*δ = Yδ/V (1/s per rad).
LATERAL_ALTERNATIVES: dict[str, str] = {"Ybeta": "Yv", "Yda_star": "Yda", "Ydr_star": "Ydr"}

#: The u̇ derivatives that the exact linearisation of the α̇ terms produces in body axes at
#: α0 ≠ 0 (X/m, Z/m, M/Iy per ft/s²); CR-2144 does not tabulate them (zero in its data).
UDOT_DIMENSIONAL: tuple[str, ...] = ("Xudot", "Zudot", "Mudot")

# Unit templates (see the module docstring).
_DIMENSIONAL_UNITS: dict[str, str] = {
    "Xu": "1/s", "Xw": "1/s", "Xwdot": "dimensionless", "Xq": "{L}/s/rad",
    "Xde": "{L}/s**2/rad", "XdT": "{L}/s**2/{F}",
    "Zu": "1/s", "Zw": "1/s", "Zwdot": "dimensionless", "Zq": "{L}/s/rad",
    "Zde": "{L}/s**2/rad", "ZdT": "{L}/s**2/{F}",
    "Mu": "rad/{L}/s", "Mw": "rad/{L}/s", "Mwdot": "rad/{L}", "Mq": "1/s",
    "Mde": "1/s**2", "MdT": "rad/s**2/{F}",
    "Xudot": "dimensionless", "Zudot": "dimensionless", "Mudot": "rad/{L}",
    "Yv": "1/s", "Yp": "{L}/s/rad", "Yr": "{L}/s/rad", "Yda": "{L}/s**2/rad",
    "Ydr": "{L}/s**2/rad",
    "Ybeta": "{L}/s**2/rad", "Yda_star": "1/s", "Ydr_star": "1/s",
    "Lbeta": "1/s**2", "Lp": "1/s", "Lr": "1/s", "Lda": "1/s**2", "Ldr": "1/s**2",
    "Nbeta": "1/s**2", "Np": "1/s", "Nr": "1/s", "Nda": "1/s**2", "Ndr": "1/s**2",
}

UNIT_TEMPLATES: dict[str, str] = {
    **_DIMENSIONAL_UNITS,
    **{name: "1/rad" for name in LONGITUDINAL_DIMENSIONLESS + LATERAL_DIMENSIONLESS},
    "CL": "dimensionless",
    "CD": "dimensionless",
}

#: Internal (ft, slug, lbf, rad) base units substituted into the templates.
INTERNAL_BASE_UNITS: dict[str, str] = {"L": "ft", "M": "slug", "F": "lbf", "A": "rad"}


def render_unit(template: str, base_units: dict[str, str]) -> str:
    """Return a unit template with its base units filled in.

    Examples
    --------
    >>> render_unit("{L}/s**2/{F}", {"L": "m", "M": "kg", "F": "N", "A": "rad"})
    'm/s**2/N'
    """
    return template.format(**base_units)


def internal_unit(name: str) -> str:
    """Return the internal unit (ft, slug, lbf, s, rad) of a derivative or coefficient.

    Examples
    --------
    >>> internal_unit("XdT")
    'ft/s**2/lbf'
    """
    return render_unit(UNIT_TEMPLATES[name], INTERNAL_BASE_UNITS)
