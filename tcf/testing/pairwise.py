"""Pairwise (strength-2) combinations of backends, for the backend matrix of the tests.

Running every combination of the registered backends (robot x sensor x segmenter x
collision x planner x reachability) is a product that grows with every plugin; most
integration faults are between two parts, so the matrix runs a *covering array* instead:
a few combinations in which every pair of backends of two different kinds appears together
at least once (and so every backend at least once).

:func:`pairwise_rows` builds one with a small deterministic greedy algorithm, IPO
(in-parameter-order, Lei and Tai 1998): start from the product of the two kinds with most
backends, then add the other kinds one at a time. *Horizontal growth*: each existing row
gets the backend of the new kind that covers most still uncovered pairs (ties: the backend
used least so far, then the earlier name). *Vertical growth*: a pair still uncovered goes
into a row that has its new-kind backend and a "don't care" for the other kind, or into a
new row of don't-cares; don't-cares left at the end get the least used backend. There is
no randomness: the same factors in the same order always give the same rows, so the test
ids are stable. For the registry of Dec 2026 (2 robots, 2 sensors, 2 segmenters, 2
collision checkers, 3 planners, 2 reachability checkers: 70 pairs, 96 combinations) it
gives 8 rows (at least 7 are needed: in 6 rows, each planner in two, at most four
two-backend kinds can cover all their pairs), also when it avoids robot=sapien x sensor=stereo.

Why not a library: allpairspy 2.5.1 (on the package index) builds covering arrays as well, but
for this registry's factors it gives 9 rows against these 8, and each row is one episode of
the backend matrix (tests/test_backend_matrix.py). Measured on 2026-12-20, rows (ours /
allpairspy, both covering every pair): the registry's 2x2x2x2x3x2 8 / 9 (9 also with the kinds
sorted by size), with robot=sapien x sensor=stereo avoided 8 / 8, 5x5x4x3x3x2 25 / 26, 4x3x2x2x2
12 / 12, 3x3x3x3 12 / 9, 2^10 10 / 8 (docs/results.md, "Pairwise covering arrays"). Replace it
when the library gives no more rows than this for the registry's factors.

:func:`pairwise_rows` takes pairs to *avoid* (backends known not to work together): no row
contains them, so one broken pair does not spoil several rows; :func:`row_with` makes the one
row that tracks such a pair.

:func:`uncovered_pairs` checks any set of rows against the factors (the unit test uses it);
:func:`row_id` and :func:`row_marks` name and mark a row for ``pytest.param`` so that
``pytest -m sapien`` selects the rows with the SAPIEN backend (one marker per backend name,
see :func:`marker_name`).
"""

from __future__ import annotations

import re
from collections import Counter
from itertools import combinations
from typing import Iterable, Mapping, Sequence

Row = dict[str, str]
Pair = tuple[tuple[str, str], tuple[str, str]]


def all_pairs(factors: Mapping[str, Sequence[str]]) -> set[Pair]:
    """Every ``((kind_a, name_a), (kind_b, name_b))`` with kind_a before kind_b in ``factors``."""
    kinds = list(factors)
    return {
        ((ka, a), (kb, b))
        for ia, ib in combinations(range(len(kinds)), 2)
        for ka, kb in [(kinds[ia], kinds[ib])]
        for a in factors[ka]
        for b in factors[kb]
    }


def row_pairs(row: Mapping[str, str], kinds: Sequence[str]) -> set[Pair]:
    """The pairs one row covers (kinds ordered as ``kinds``; kinds absent from the row are skipped)."""
    present = [k for k in kinds if k in row]
    return {((ka, row[ka]), (kb, row[kb])) for ka, kb in combinations(present, 2)}


def uncovered_pairs(rows: Iterable[Mapping[str, str]], factors: Mapping[str, Sequence[str]]) -> set[Pair]:
    """The pairs of ``factors`` no row covers (empty: ``rows`` is a pairwise covering array).

    With a single kind there are no pairs; check :func:`unused_values` as well.
    """
    missing = all_pairs(factors)
    kinds = list(factors)
    for row in rows:
        missing -= row_pairs(row, kinds)
    return missing


def unused_values(rows: Iterable[Mapping[str, str]], factors: Mapping[str, Sequence[str]]) -> set[tuple[str, str]]:
    """The ``(kind, name)`` that appear in no row."""
    used = {(k, v) for row in rows for k, v in row.items()}
    return {(k, v) for k, values in factors.items() for v in values} - used


def pairwise_rows(
    factors: Mapping[str, Sequence[str]], avoid: Iterable[tuple[tuple[str, str], tuple[str, str]]] = ()
) -> list[Row]:
    """A small set of rows (kind -> name) covering every pair of names of two different kinds.

    Args:
        factors: kind -> its names, in the order the rows should prefer them (e.g. the
            registry's sorted names). Order matters only for tie-breaking: the result is a
            pure function of ``factors`` and ``avoid``.
        avoid: pairs ``((kind, name), (kind, name))`` no row may contain (combinations known
            not to work: they are neither covered nor used to cover other pairs; give each
            its own row, e.g. with :func:`row_with`, to keep track of it).

    Returns:
        Rows with one name for every kind (the dict keys in the order of ``factors``); every
        pair but the avoided ones is covered, and every name appears in at least one row
        (unless all its pairs are avoided). With one kind, one row per name; no kinds, ``[]``.

    Raises:
        ValueError: a kind has no names, a name is repeated within a kind, or a row cannot be
            completed without an avoided pair.
    """
    kinds = list(factors)
    values = {k: list(factors[k]) for k in kinds}
    for k, vs in values.items():
        if not vs:
            raise ValueError(f"kind {k!r} has no names: drop it from the factors or register a backend")
        if len(set(vs)) != len(vs):
            raise ValueError(f"kind {k!r} repeats a name: {vs}")
    forbidden = {frozenset(p) for p in avoid}
    if not kinds:
        return []
    if len(kinds) == 1:
        return [{kinds[0]: v} for v in values[kinds[0]]]

    def allowed(row: Mapping[str, str | None], k: str, v: str) -> bool:
        return not any(frozenset({(kr, vr), (k, v)}) in forbidden for kr, vr in row.items() if vr is not None)

    # IPO order: the kinds with most names first (stable), so the first two kinds' product
    # (the lower bound on the number of rows) starts the array.
    work = sorted(kinds, key=lambda k: -len(values[k]))
    first, second = work[0], work[1]
    rows: list[dict[str, str | None]] = [
        {first: a, second: b} for a in values[first] for b in values[second] if allowed({first: a}, second, b)
    ]
    uses: Counter[tuple[str, str]] = Counter()
    for row in rows:
        uses.update(row.items())
    for i in range(2, len(work)):
        k, previous = work[i], work[:i]
        # The pairs of the new kind with every earlier kind, but the avoided ones.
        todo = {
            ((kp, vp), (k, v))
            for kp in previous
            for vp in values[kp]
            for v in values[k]
            if frozenset({(kp, vp), (k, v)}) not in forbidden
        }

        def gain(row: Mapping[str, str | None], v: str, k: str = k, todo: set = todo) -> int:
            return sum(((kp, row.get(kp)), (k, v)) in todo for kp in row if kp != k and row.get(kp) is not None)

        # Horizontal growth: each existing row gets the name that covers most new pairs
        # (then the least used one, then the earlier one); "don't care" if every name would
        # make an avoided pair.
        for row in rows:
            choices = [v for v in values[k] if allowed(row, k, v)]
            if not choices:
                row[k] = None
                continue
            v = max(choices, key=lambda v, row=row: (gain(row, v), -uses[(k, v)], -values[k].index(v)))
            row[k] = v
            uses[(k, v)] += 1
            todo -= {((kp, row[kp]), (k, v)) for kp in previous if row.get(kp) is not None}
        # Vertical growth: each pair still missing goes into a row that has the new kind's
        # name and no name yet for the other kind, or into a new row of don't-cares.
        for (kp, vp), (_, v) in sorted(todo, key=lambda p: (work.index(p[0][0]), values[p[0][0]].index(p[0][1]),
                                                            values[k].index(p[1][1]))):
            for row in rows:
                if row.get(k) == v and row.get(kp) is None and allowed(row, kp, vp):
                    row[kp] = vp
                    break
            else:
                rows.append({kp: vp, k: v})
                uses[(k, v)] += 1
            uses[(kp, vp)] += 1
    # Don't-care entries get the least used name (then the earlier one): every row is complete.
    complete: list[Row] = []
    for row in rows:
        for k in kinds:
            if row.get(k) is None:
                choices = [v for v in values[k] if allowed(row, k, v)]
                if not choices:
                    raise ValueError(f"no {k} completes the row {row} without an avoided pair")
                v = min(choices, key=lambda v, k=k: (uses[(k, v)], values[k].index(v)))
                row[k] = v
                uses[(k, v)] += 1
        complete.append({k: row[k] for k in kinds})  # type: ignore[misc]
    return complete


def row_with(pair: tuple[tuple[str, str], tuple[str, str]], rows: Sequence[Mapping[str, str]]) -> Row:
    """The first of ``rows`` with the two kinds of ``pair`` set to its names (a row for an avoided pair)."""
    row = dict(rows[0])
    row.update(dict(pair))
    return row


_NOT_IDENT = re.compile(r"\W")


def marker_name(name: str) -> str:
    """The pytest marker of a backend name: the name with non-identifier characters as ``_``.

    ``-m`` expressions take identifiers only; tcf's backends are already named so
    (``fast_downward``), a third party's ``my-robot`` gets the marker ``my_robot``.
    """
    ident = _NOT_IDENT.sub("_", name)
    return ident if ident and not ident[0].isdigit() else f"_{ident}"


def row_id(row: Mapping[str, str]) -> str:
    """``robot=sapien-sensor=stereo-...``: the row's kinds and names in its order."""
    return "-".join(f"{k}={v}" for k, v in row.items())


def row_marks(row: Mapping[str, str]) -> list:
    """One ``pytest.mark.<backend>`` per backend of the row (see :func:`marker_name`).

    Register the markers (``--strict-markers``): tcf's own are in ``pyproject.toml``; the
    tests' ``conftest.py`` adds one for every registered backend, a third party's included.
    """
    import pytest

    return [getattr(pytest.mark, marker_name(v)) for v in dict.fromkeys(row.values())]
