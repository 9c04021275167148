"""Compare hand matrices with the derived ones, entry by entry, and name the mistakes.

:func:`compare_set` takes one hand set and the derived form it is checked against (an
:class:`~smallpert.derivation.verify.expected.ExpectedForm`, from the derivation or read back from
the emitted text: the caller chooses), brings the derived matrices into the hand's
coordinates (its state and input order, ``v`` for ``beta``, the explicit form
M⁻¹A, M⁻¹B when the hand is explicit, the hand's assumptions), and decides each entry:

1. the difference vanishes at seeded random points and canonicalises to zero
   symbolically (:func:`~smallpert.derivation.verify.identity.is_zero`; when that would be
   expensive or inconclusive, the random points decide): ``equal``;
2. at the aircraft values: for an entry typed with numbers, to the relative tolerance
   (``equal numerically``); for an exact symbolic entry, to 1e-9 (``equal only at this
   condition``, with the zero-valued parameters that make it so named);
3. otherwise ``differs``, with the hint of :func:`smallpert.derivation.verify.hints.explain` or of
   a matrix-wide pattern (:mod:`smallpert.derivation.verify.patterns`), or of the mass matrix of
   the other set (the hand file's own or the derived one).

An implicit set whose M does not pass entry by entry is also compared after solving for
ẋ (rows ``M^-1 A`` and ``M^-1 B``): if those agree, the hand equations are equivalent,
only scaled or combined differently. (With the derived M, the explicit comparison would
say nothing the entries of A and B do not.)
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import sympy as sp

from smallpert.derivation.verify.coordinates import (
    PrimedRelations,
    complete_values,
    consistent_points,
    display,
    in_hand_coordinates,
    positive_speed,
    priming_pairs,
    solved,
    swap_map,
    values_at,
)
from smallpert.derivation.verify.data import check_values
from smallpert.derivation.verify.expected import (
    ExpectedForm,
    expected_from_emitted,
    expected_from_forms,
)
from smallpert.derivation.verify.factors import factor_names
from smallpert.derivation.verify.hand_file import HandFile, HandSet, read_hand_file
from smallpert.derivation.verify.hints import (
    NOT_CONDITIONS,
    Case,
    condition_text,
    explain,
    names_of,
)
from smallpert.derivation.verify.identity import expansion_terms, is_zero
from smallpert.derivation.verify.items import Item
from smallpert.derivation.verify.numeric import IDENTITY_TOLERANCE, agree, evaluate, random_points
from smallpert.derivation.verify.patterns import (
    common_term_hints,
    equation_order,
    permutation_hints,
    row_scale_hints,
    sign_hints,
    transposed_hints,
)
from smallpert.derivation.verify.report import (
    DIFFERS,
    EQUAL,
    EQUAL_AT_CONDITION,
    EQUAL_NUMERICALLY,
    PASSING,
    EntryResult,
    Report,
    SetReport,
)
from smallpert.derivation.verify.symbols import symbol

__all__ = ["FLOOR", "RANDOM_POINTS", "OtherMass", "VerifyError", "compare_hand_file",
           "compare_set", "complete_values", "verify"]

#: Seeded random points at which identities are tested.
RANDOM_POINTS = 6
#: Absolute floor of the numeric comparisons, relative to the largest derived entry of the
#: matrix at the aircraft values: the round-off of numbers computed in double precision
#: (a structural zero printed as 1e-17 by a MATLAB solve is zero).
FLOOR = 1e-12
# Differences up to this many expanded terms are canonicalised symbolically first.
_SYMBOLIC_TERMS = 200


class VerifyError(ValueError):
    """A comparison that cannot be made (missing aircraft values); one line."""


@dataclass(frozen=True)
class OtherMass:
    """A mass matrix the hand set may have been solved with by mistake."""

    label: str
    M: sp.Matrix


class _Evaluator:
    """The three sets of test points of one hand set and evaluation at them."""

    def __init__(self, names: set[str], values: Mapping[str, float] | None,
                 hand_values: Mapping[str, float], seed: int,
                 forms: Mapping[str, ExpectedForm] | None = None) -> None:
        names = names | set(factor_names())
        pairs = priming_pairs(forms["lateral_unprimed"].parameters) \
            if forms and "lateral_unprimed" in forms else []
        related = [group for pair in pairs for group in pair if set(group) & names]
        if related:
            # Every derivative of a pair and the inertias that relate the pairs: the points
            # then satisfy L = L′ − (Ixz/Ix)·N′, ..., exactly (consistent_points).
            names = names | {"Ix", "Iz", "Ixz"} | {n for pair in pairs for group in pair
                                                     for n in group if set(pair[0] + pair[1])
                                                     & names}
        self.random = random_points(names, RANDOM_POINTS, seed)
        self.relations: Mapping[sp.Symbol, sp.Expr] = {}
        if related and forms is not None:
            self.random = consistent_points(self.random, forms)
            self.relations = PrimedRelations(forms)
        self.values = dict(values) if values is not None else None
        self.aircraft = values_at(values) if values is not None else None
        self.merged = (values_at({**values, **hand_values}) if values is not None
                       else None)

    def fill(self, item: Item) -> None:
        item.random_points = self.random
        item.relations = self.relations
        item.random = {"hand": evaluate(item.hand, self.random),
                       "expected": evaluate(item.expected, self.random)}
        if self.aircraft is not None and self.merged is not None:
            missing = sorted(s.name for s in item.hand.free_symbols | item.expected.free_symbols
                             if s.name not in self.aircraft)
            if missing:
                raise VerifyError(f"{item.key}: no aircraft value for {', '.join(missing)}")
            item.merged_points = self.merged
            item.aircraft = {"hand": evaluate(item.hand, self.aircraft),
                             "expected": evaluate(item.expected, self.aircraft)}
            item.merged = {"hand": evaluate(item.hand, self.merged),
                           "expected": evaluate(item.expected, self.merged)}


def _is_identity(item: Item) -> bool:
    """Whether the hand entry is the derived one identically.

    A difference that is not zero at one of the (finite) random points is no identity.
    Otherwise the difference is canonicalised symbolically when that is cheap; when it
    is not, or canonicalisation leaves a remainder, the random points decide (two
    different expressions of this grammar agree at random points with probability 0).
    """
    difference = item.hand - item.expected
    if item.relations and (difference.free_symbols & set(item.relations)) and any(
            s.name.endswith("_unprimed") for s in difference.free_symbols):
        # Both sets of lateral derivatives: the primed ones written in the unprimed ones.
        difference = difference.xreplace(item.relations)
    hand, expected = item.random["hand"], item.random["expected"]
    finite = bool(np.all(np.isfinite(hand[0])) and np.all(np.isfinite(expected[0])))
    agrees = finite and bool(agree(hand, expected).all())
    if finite and not agrees:
        return False
    if expansion_terms(difference, _SYMBOLIC_TERMS) <= _SYMBOLIC_TERMS and is_zero(difference):
        return True
    return agrees if finite else bool(is_zero(difference))


def _status(item: Item, has_values: bool) -> str:
    if _is_identity(item):
        return EQUAL
    if not has_values:
        if item.numeric:
            raise VerifyError(f"{item.key}: an entry typed as numbers needs the aircraft "
                              "values to be compared")
        return DIFFERS  # an exact constant is compared as an identity, as a formula is
    at = item.aircraft
    if item.numeric or item.decimal:
        if agree(at["hand"], at["expected"], item.tolerance, item.floor).all():
            return EQUAL_NUMERICALLY
        return DIFFERS
    if agree(at["hand"], at["expected"], IDENTITY_TOLERANCE, item.floor).all():
        return EQUAL_AT_CONDITION
    return DIFFERS


def _condition_hint(item: Item, values: Mapping[str, float], primed_form: bool) -> str:
    """The zero-valued parameters that make an entry an identity, fewest kept."""
    hand, expected = names_of(item.hand), names_of(item.expected)
    present = {s.name for s in item.hand.free_symbols | item.expected.free_symbols}
    zero = [n for n in sorted(present) if values.get(n) == 0.0 and n not in NOT_CONDITIONS]

    def identity(condition: list[str]) -> bool:
        points = {n: (np.zeros_like(v) if n in condition else v)
                  for n, v in item.random_points.items()}
        return bool(agree(evaluate(item.hand, points), evaluate(item.expected, points)).all())

    if not zero or not identity(zero):
        return ("agrees at these values only: not an identity, even with the parameters "
                "that are zero here set to zero")
    kept = list(zero)
    for name in zero:
        trial = [n for n in kept if n != name]
        if trial and identity(trial):
            kept = trial
    explained = condition_text(tuple(kept), hand, expected, primed_form, row=item.row)
    return explained + f" (as {' and '.join(f'{n} = 0' for n in kept)} at these values)"


def _items(hand: HandSet, expected: Mapping[str, sp.Matrix], tolerance: float
           ) -> dict[tuple[str, int, int], Item]:
    subs = {symbol(name): value for name, value in hand.assume}
    given = [("M", hand.M)] if not hand.explicit and hand.M is not None else []
    given += [("A", hand.A)] + ([("B", hand.B)] if hand.B is not None else [])
    items = {}
    for matrix, entries in given:
        columns = hand.inputs if matrix == "B" else hand.states
        for i, row in enumerate(entries):
            for j, entry in enumerate(row):
                items[(matrix, i, j)] = Item(
                    matrix, i, j, hand.states[i], columns[j], entry.key,
                    positive_speed(entry.expr.xreplace(subs)), entry.text, entry.decimal,
                    expected[matrix][i, j], tolerance)
    return items


def _decide(items: dict[tuple[str, int, int], Item], evaluator: _Evaluator,
            explicit_rows: bool, primed_form: bool, swap: Mapping[sp.Symbol, sp.Symbol],
            hand_values: Mapping[str, float]) -> None:
    for item in items.values():
        evaluator.fill(item)
    if evaluator.aircraft is not None:
        for matrix in {p[0] for p in items}:
            scale = max((float(np.max(np.abs(it.aircraft["expected"][0])))
                         for p, it in items.items() if p[0] == matrix), default=0.0)
            for p, it in items.items():
                if p[0] == matrix:
                    it.floor = FLOOR * scale
    values = evaluator.values
    zero_here = frozenset(n for n, v in (values or {}).items() if v == 0.0)
    for item in items.values():
        item.status = _status(item, values is not None)
        if item.status == EQUAL_AT_CONDITION and values is not None:
            item.hint = _condition_hint(item, values, primed_form)
        elif item.status == DIFFERS:
            case = Case(item.hand, item.expected, item.numeric, item.row,
                        explicit_rows and item.matrix != "M", primed_form, swap, zero_here)
            if item.numeric:
                item.hint = explain(case, item.merged_points, item.tolerance, item.floor,
                                    hand_values, evaluator.merged)
                continue
            item.hint = explain(case, item.random_points, IDENTITY_TOLERANCE, 0.0,
                                hand_values, evaluator.merged)
            if not item.hint and (item.decimal or item.constant) and item.merged_points:
                # Decimals typed to finite precision, and short constants (Cmq = -5.8 for
                # Mq): the hypotheses are tested at the aircraft values too (hints only).
                item.hint = explain(replace(case, numeric=True), item.merged_points,
                                    item.tolerance, item.floor, hand_values, evaluator.merged)


def _mass_hints(hand: HandSet, items: dict[tuple[str, int, int], Item],
                expected: Mapping[str, sp.Matrix], others: tuple[OtherMass, ...],
                evaluator: _Evaluator) -> list[str]:
    """Hints and notes when the set was solved with another set's mass matrix."""
    notes = []
    for other in others:
        # Solved with an identity M is not solved at all: a dropped coupling (the Mẇ of
        # the q row), which the entries' own hints name.
        if other.M.shape != expected["M_implicit"].shape or other.M == sp.eye(other.M.rows):
            continue
        if not hand.explicit and hand.M is not None:
            m_items = [it for p, it in items.items() if p[0] == "M"]
            own = expected["M_implicit"]
            if all(own[it.i, it.j] != 0 or it.hand == 0 for it in m_items):
                continue  # the hand M has the pattern of its own set's M
            if any(it.status == DIFFERS for it in m_items) and all(
                    is_zero(it.hand - other.M[it.i, it.j]) for it in m_items):
                text = (f"this M is {other.label}: the set is solved with the wrong mass "
                        "matrix")
                for it in m_items:
                    if it.status not in PASSING:
                        it.hint = text
                notes.append(text)
                break
        elif hand.explicit:
            wrong = {"A": other.M.LUsolve(expected["A_implicit"]),
                     "B": other.M.LUsolve(expected["B_implicit"])}
            trial = [it for it in items.values() if it.matrix in wrong]
            if not any(it.status == DIFFERS for it in trial):
                continue
            if all(_matches_expression(it, wrong[it.matrix][it.i, it.j], evaluator)
                   for it in trial):
                text = (f"the matrices are M⁻¹A, M⁻¹B with M = {other.label}: the set is "
                        "solved with the wrong mass matrix")
                for it in trial:
                    if it.status not in PASSING:
                        it.hint = text
                notes.append(text)
                break
    return notes


def _matches_expression(item: Item, expr: sp.Expr, evaluator: _Evaluator) -> bool:
    try:
        random = evaluate(expr, evaluator.random)
        merged = evaluate(expr, evaluator.merged) if evaluator.merged is not None else None
    except KeyError:
        return False
    return item.matches(random, merged)


def _explicit_items(hand: HandSet, items: dict[tuple[str, int, int], Item],
                    expected: Mapping[str, sp.Matrix], tolerance: float
                    ) -> dict[tuple[str, int, int], Item] | None:
    """Items of M⁻¹A and M⁻¹B of an implicit hand set, or None when its M is singular."""
    n = len(hand.states)
    M = sp.Matrix(n, n, lambda i, j: items[("M", i, j)].hand)
    decimal = any(it.decimal for it in items.values())
    try:
        hand_solved = {"M^-1 A": M.LUsolve(sp.Matrix(n, n,
                                                      lambda i, j: items[("A", i, j)].hand))}
        if hand.B is not None:
            hand_solved["M^-1 B"] = M.LUsolve(sp.Matrix(
                n, len(hand.inputs), lambda i, j: items[("B", i, j)].hand))
    except (ValueError, ZeroDivisionError):
        return None
    target = solved(*(expected[k].as_immutable()
                      for k in ("M_implicit", "A_implicit", "B_implicit")))
    out = {}
    for matrix, values in hand_solved.items():
        columns = hand.inputs if matrix == "M^-1 B" else hand.states
        for i in range(values.rows):
            for j in range(values.cols):
                expr = values[i, j]
                key = (f"{hand.group}.{matrix}[{i + 1}][{j + 1}] "
                       f"(row {hand.states[i]}, column {columns[j]})")
                out[(matrix, i, j)] = Item(matrix, i, j, hand.states[i], columns[j], key, expr,
                                           display(expr), decimal,
                                           sp.cancel(target[matrix][i, j]), tolerance)
    return out


def _result(group: str, item: Item, has_values: bool) -> EntryResult:
    expected_value = given_value = None
    if has_values and item.aircraft:
        expected_value = float(item.aircraft["expected"][0].ravel()[0])
        given_value = float(item.aircraft["hand"][0].ravel()[0])
    return EntryResult(group, item.matrix, item.row, item.column, item.key,
                       display(item.expected), item.text, item.status, item.hint,
                       expected_value, given_value)


def compare_set(hand: HandSet, expected: ExpectedForm,
                values: Mapping[str, float] | None = None, *, tolerance: float = 1e-3,
                hand_values: Mapping[str, float] | None = None,
                other_masses: tuple[OtherMass, ...] = (), names: Collection[str] = (),
                seed: int = 0, forms: Mapping[str, ExpectedForm] | None = None) -> SetReport:
    """Compare one hand set with its derived form.

    Parameters
    ----------
    hand : HandSet
        From :func:`smallpert.derivation.verify.hand_file.read_hand_file`.
    expected : ExpectedForm
        The derived form ``hand.form`` (from either route of
        :mod:`smallpert.derivation.verify.expected`).
    values : mapping, optional
        Aircraft values by name (the form's parameters, and m, rho, S, b, cbar, Ix, Iy,
        Iz, Ixz for the scale-factor hints; see :func:`complete_values`). Without them
        only the symbolic comparison is made.
    tolerance : float
        Relative tolerance for entries typed as numbers.
    hand_values : mapping, optional
        The hand file's own values (used by hints only).
    other_masses : tuple of OtherMass
        Mass matrices the set might have been solved with by mistake.
    names : collection of str
        Every parameter name known (for the primed/unprimed exchange); default the form's.
    seed : int
        Seed of the random test points.
    forms : mapping, optional
        Every derived form by name: with them the random test points satisfy the
        relations between the primed and unprimed derivatives (an entry written from a
        primed derivative's definition is then recognised as equal).
    """
    hand_values = dict(hand_values or {})
    target = in_hand_coordinates(expected, hand)
    items = _items(hand, target, tolerance)
    swap = swap_map(set(names) | set(expected.parameters))
    expressions = [it.hand for it in items.values()] + [m for m in target.values()] + \
        [other.M for other in other_masses]
    symbols = set().union(*(e.free_symbols for e in expressions))
    symbols |= {swap[s] for s in symbols if s in swap}
    evaluator = _Evaluator({s.name for s in symbols}, values, hand_values, seed, forms)
    primed_form = expected.name != "lateral_unprimed"
    _decide(items, evaluator, hand.explicit, primed_form, swap, hand_values)
    for finder in (lambda: common_term_hints(items, hand.states, primed_form),
                   lambda: sign_hints(items, hand.states, hand.inputs),
                   lambda: transposed_hints(items),
                   lambda: row_scale_hints(items, hand.states) if not hand.explicit else {}):
        for position, text in finder().items():
            items[position].hint = text
    permuted = permutation_hints(items, hand.states, hand.inputs)
    for position, text in permuted.items():
        items[position].hint = text
    notes = _mass_hints(hand, items, target, other_masses, evaluator)
    explicit_items: dict[tuple[str, int, int], Item] = {}
    order = equation_order(items, len(hand.states)) if not hand.explicit else None
    if order is not None:
        written = ", ".join(f"{hand.states[k]}" for k in order)
        notes.append(f"the equations are written in the order of the rates of {written} "
                     f"(rows of M, A and B permuted together, states "
                     f"{', '.join(hand.states)}): the same equations, so M⁻¹A and M⁻¹B "
                     "are unchanged")
        for item in items.values():
            if item.status == DIFFERS:
                item.hint = (f"this row is the {hand.states[order[item.i]]} equation: the "
                             "equations are written in another order (see the note)")
    # An implicit set whose M differs (scaled, combined or reordered equations) is also
    # compared after solving for xdot.
    if not hand.explicit and any(it.status not in PASSING
                                 for p, it in items.items() if p[0] == "M"):
        solved = _explicit_items(hand, items, target, tolerance)
        if solved is None:
            notes.append("the hand M is singular: the set cannot be solved for xdot")
        else:
            explicit_items = solved
            _decide(explicit_items, evaluator, True, primed_form, swap, hand_values)
    notes += _set_notes(hand, values, items)
    has_values = values is not None
    entries = tuple(_result(hand.group, it, has_values)
                    for it in [*items.values(), *explicit_items.values()])
    equivalent = bool(explicit_items) and all(it.status in PASSING
                                              for it in explicit_items.values())
    return SetReport(hand.group, hand.form, hand.explicit, hand.states, hand.inputs,
                     tuple(f"{name} = {value}" for name, value in hand.assume), entries,
                     tuple(notes), equivalent)


def _set_notes(hand: HandSet, values: Mapping[str, float] | None,
               items: Mapping[tuple[str, int, int], Item]) -> list[str]:
    notes = []
    if "v" in hand.states:
        notes.append("states in v: the derived beta form is compared after v = V*beta "
                     "(the beta row times V, the beta column divided by V)")
    for name, value in hand.assume:
        if values is not None and name in values and values[name] != float(value):
            notes.append(f"assumed {name} = {value}, but the aircraft values have "
                         f"{name} = {values[name]:.6g}: the verdict holds for the assumed "
                         "condition only")
    if any(it.decimal and it.status != EQUAL for it in items.values()):
        tolerance = next(iter(items.values())).tolerance
        notes.append(f"entries typed with numbers are compared at the aircraft values to a "
                     f"relative tolerance of {tolerance:g} (numbers typed to four "
                     "significant figures round by at most 5e-4)")
    return notes


def compare_hand_file(hand: HandFile, forms: Mapping[str, ExpectedForm],
                      values: Mapping[str, float] | None = None, *, seed: int = 0) -> Report:
    """Compare every set of a hand file with its derived form.

    ``forms`` are the derived forms by name (either route of
    :mod:`smallpert.derivation.verify.expected`); ``values`` the aircraft values (completed with
    :func:`complete_values`).

    Parameters
    ----------
    hand : HandFile
        The hand file as read (:func:`~smallpert.derivation.verify.hand_file.read_hand_file`).
    forms : mapping of str to ExpectedForm
        The derived forms by name (either route of :mod:`smallpert.derivation.verify.expected`).
    values : mapping of str to float, optional
        The aircraft condition's values by symbol name; default none (symbolic and random
        points only).
    seed : int, default 0
        Seed of the random test points.
    """
    completed = complete_values(values, forms) if values is not None else None
    names = {name for form in forms.values() for name in form.parameters}
    sets = []
    for group, hand_set in hand.sets.items():
        others = []
        for other_group, other_set in hand.sets.items():
            if other_group != group and not other_set.explicit and other_set.M is not None:
                others.append(OtherMass(f"the {other_group} set's M of this hand file",
                                        sp.Matrix([[e.expr for e in row]
                                                   for row in other_set.M])))
        other_form = "lateral" if group == "longitudinal" else "longitudinal"
        others.append(OtherMass(f"the derived {other_form} M", forms[other_form].M))
        sets.append(compare_set(hand_set, forms[hand_set.form], completed,
                                tolerance=hand.tolerance, hand_values=hand.values,
                                other_masses=tuple(others), names=names, seed=seed,
                                forms=forms))
    return Report(hand.label, tuple(sets), hand.tolerance, (),
                  check_values(hand.values, completed, hand.tolerance))


def verify(path: str | Path, values: Mapping[str, float] | None = None, *,
           route: str = "emitted", seed: int = 0) -> Report:
    r"""Read a hand file and compare it; ``route`` is "emitted" (fast) or "derivation".

    Parameters
    ----------
    path : str or Path
        The hand file (TOML, docs/hand-file-format.md).
    values : mapping of str to float, optional
        The aircraft condition's values by symbol name; default none (symbolic and random
        points only).
    route : {"emitted", "derivation"}, default "emitted"
        Derived forms read back from the emitted Octave text (fast) or from the derivation.
    seed : int, default 0
        Seed of the random test points.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "hand.toml"
    >>> _ = path.write_text('[lateral]\nform = "explicit"\n'
    ...                     'A = "[Yv (Yp + W0)/V (Yr - U0)/V g*cos(theta0)/V; '
    ...                     'Lbeta Lp Lr 0; Nbeta Np Nr 0; 0 1 tan(theta0) 0]"\n')
    >>> verify(path).passes
    True
    """
    if route not in ("emitted", "derivation"):
        raise ValueError(f"route must be 'emitted' or 'derivation', not {route!r}")
    forms = expected_from_emitted() if route == "emitted" else expected_from_forms()
    return compare_hand_file(read_hand_file(path, forms), forms, values, seed=seed)
