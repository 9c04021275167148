"""One compared entry while the comparison runs: both expressions and their numbers.

An :class:`Item` keeps the hand and derived expressions of one matrix entry (after the
hand's assumptions), and each evaluated at the seeded random points, at the aircraft
values and at the aircraft values with the hand file's own values over them. Whether a
hand entry "matches" some derived quantity is decided in one place,
:meth:`Item.matches`: at the random points to 1e-9 of the magnitude for an exact
symbolic entry (decimals and all), at the merged aircraft values to the stated tolerance
for an entry that is a number typed to finite precision (a short constant such as ``1`` or
``0.5`` is exact, and compared as an identity).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from smallpert.derivation.verify.numeric import IDENTITY_TOLERANCE, FloatArray, agree

__all__ = ["Evaluated", "Item"]

Evaluated = tuple[FloatArray, FloatArray]


@dataclass
class Item:
    """A matrix entry under comparison (mutable: status and hint are filled in)."""

    matrix: str
    i: int
    j: int
    row: str
    column: str
    key: str
    hand: sp.Expr
    text: str
    decimal: bool
    expected: sp.Expr
    tolerance: float
    floor: float = 0.0
    random_points: dict[str, FloatArray] = field(default_factory=dict, repr=False)
    merged_points: dict[str, FloatArray] = field(default_factory=dict, repr=False)
    random: dict[str, Evaluated] = field(default_factory=dict)
    aircraft: dict[str, Evaluated] = field(default_factory=dict)
    merged: dict[str, Evaluated] = field(default_factory=dict)
    status: str = ""
    hint: str = ""
    #: Primed derivatives in terms of the unprimed ones, substituted before the symbolic
    #: identity test when the entries mix the two sets (empty otherwise).
    relations: Mapping[sp.Symbol, sp.Expr] = field(default_factory=dict, repr=False,
                                                   compare=False)

    @property
    def constant(self) -> bool:
        """The hand entry holds no symbol (a number, however written)."""
        return not self.hand.free_symbols

    @property
    def numeric(self) -> bool:
        """The hand entry is a number typed to finite precision: it is tested at the
        aircraft values to the tolerance. A short constant (an integer, a decimal of fewer
        than three significant digits: ``1``, ``0.5``) is exact and compared exactly."""
        return self.constant and self.decimal

    def matches(self, random: Evaluated, merged: Evaluated | None) -> bool:
        """Whether the hand entry agrees with a derived quantity given at the test points.

        Parameters
        ----------
        random : Evaluated
            The derived quantity at the random test points (value, magnitude).
        merged : Evaluated or None
            The derived quantity at the aircraft-value point, None where it has no value.
        """
        if self.numeric:
            return merged is not None and bool(
                agree(self.merged["hand"], merged, self.tolerance, self.floor).all())
        return bool(agree(self.random["hand"], random, IDENTITY_TOLERANCE).all())

    def matches_expected_of(self, other: Item, sign: float = 1.0) -> bool:
        """Whether the hand entry agrees with ``sign`` times another item's derived entry.

        Parameters
        ----------
        other : Item
            Another entry under comparison.
        sign : float, default 1.0
            Factor applied to its derived entry.
        """
        random = other.random["expected"]
        merged = other.merged.get("expected")
        return self.matches((sign * random[0], random[1]),
                            (sign * merged[0], merged[1]) if merged is not None else None)

    def expected_vanishes(self) -> bool:
        """Whether the derived entry is zero at the test points."""
        value, magnitude = (self.merged["expected"] if self.numeric and self.merged
                            else self.random["expected"])
        return bool(np.all(np.abs(value) <= IDENTITY_TOLERANCE * magnitude + self.floor))

    def values(self, which: str) -> Evaluated:
        """The hand ("hand") or derived ("expected") numbers at this item's test points.

        Parameters
        ----------
        which : {"hand", "expected"}
            The hand entry or the derived one.
        """
        source = self.merged if self.numeric else self.random
        return source[which]
