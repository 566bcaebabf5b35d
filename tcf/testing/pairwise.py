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
gives 8 rows; 7 is the least possible (with 6 rows at most four two-backend kinds can be
crossed with the three planners).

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


def pairwise_rows(factors: Mapping[str, Sequence[str]]) -> list[Row]:
    """A small set of rows (kind -> name) covering every pair of names of two different kinds.

    Args:
        factors: kind -> its names, in the order the rows should prefer them (e.g. the
            registry's sorted names). Order matters only for tie-breaking: the result is a
            pure function of ``factors``.

    Returns:
        Rows with one name for every kind (the dict keys in the order of ``factors``). Every
        name appears in at least one row; with one kind, one row per name; with no kinds, ``[]``.

    Raises:
        ValueError: a kind has no names, or a name is repeated within a kind.
    """
    kinds = list(factors)
    values = {k: list(factors[k]) for k in kinds}
    for k, vs in values.items():
        if not vs:
            raise ValueError(f"kind {k!r} has no names: drop it from the factors or register a backend")
        if len(set(vs)) != len(vs):
            raise ValueError(f"kind {k!r} repeats a name: {vs}")
    if not kinds:
        return []
    if len(kinds) == 1:
        return [{kinds[0]: v} for v in values[kinds[0]]]

    # IPO order: the kinds with most names first (stable), so the first two kinds' product
    # (the lower bound on the number of rows) starts the array.
    work = sorted(kinds, key=lambda k: -len(values[k]))
    first, second = work[0], work[1]
    rows: list[dict[str, str | None]] = [{first: a, second: b} for a in values[first] for b in values[second]]
    uses: Counter[tuple[str, str]] = Counter()
    for row in rows:
        uses.update(row.items())
    for i in range(2, len(work)):
        k, previous = work[i], work[:i]
        # The pairs of the new kind with every earlier kind.
        todo = {((kp, vp), (k, v)) for kp in previous for vp in values[kp] for v in values[k]}

        def gain(row: Mapping[str, str | None], v: str, k: str = k, todo: set = todo) -> int:
            return sum(((kp, row.get(kp)), (k, v)) in todo for kp in row if kp != k and row.get(kp) is not None)

        # Horizontal growth: each existing row gets the name that covers most new pairs
        # (then the least used one, then the earlier one).
        for row in rows:
            v = max(values[k], key=lambda v, row=row: (gain(row, v), -uses[(k, v)], -values[k].index(v)))
            row[k] = v
            uses[(k, v)] += 1
            todo -= {((kp, row[kp]), (k, v)) for kp in previous if row.get(kp) is not None}
        # Vertical growth: each pair still missing goes into a row that has the new kind's
        # name and no name yet for the other kind, or into a new row of "don't care" entries.
        for (kp, vp), (_, v) in sorted(todo, key=lambda p: (work.index(p[0][0]), values[p[0][0]].index(p[0][1]),
                                                            values[k].index(p[1][1]))):
            for row in rows:
                if row.get(k) == v and row.get(kp) is None:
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
                v = min(values[k], key=lambda v, k=k: (uses[(k, v)], values[k].index(v)))
                row[k] = v
                uses[(k, v)] += 1
        complete.append({k: row[k] for k in kinds})  # type: ignore[misc]
    return complete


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
