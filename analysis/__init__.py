"""Numeric analysis of aircraft small-perturbation models.

Evaluates the code that :mod:`derivation` writes into :mod:`generated` for an aircraft
and flight condition. Nothing in this package imports sympy.
"""
