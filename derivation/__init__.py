"""Symbolic derivation of the small-perturbation equations (sympy)."""
