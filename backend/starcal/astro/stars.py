"""The default catalog and target-name resolution against it."""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from typing import Any

import numpy as np

from ..errors import InputError, Problem, UnknownStarError
from .catalog import Catalog, load_hipparcos
from .names import display_name, resolve_hip


@lru_cache(maxsize=4)
def default_catalog(max_mag: float = 6.5) -> Catalog:
    """Hipparcos-2 to Hp = ``max_mag``, labelled with the names table."""
    cat = load_hipparcos(max_mag)
    cat.label = np.array([display_name(h) for h in cat.hip], dtype=object)
    return cat


@lru_cache(maxsize=1)
def _full_hipparcos() -> Catalog:
    return default_catalog(99.0)


def star_by_hip(hip: int, catalog: Catalog | None = None) -> Catalog | None:
    """One star (a 1-row catalog) by HIP number; faint Hipparcos stars are looked up in full."""
    cat = catalog if catalog is not None else default_catalog()
    i = cat.index_of_hip(hip)
    if i is not None:
        return cat.take([i])
    if catalog is None:
        full = _full_hipparcos()
        j = full.index_of_hip(hip)
        if j is not None:
            return full.take([j])
    return None


def resolve_targets(
    targets: Sequence[str], catalog: Catalog | None = None, field: str = "sightings[{i}].target"
) -> Catalog:
    """The catalog rows for N target names, in order (repeats allowed).

    Every unknown name is reported at once, each with its field and close matches.
    """
    cat = catalog if catalog is not None else default_catalog()
    unique: dict[str, int] = {}  # name -> row of `found`
    found: list[Catalog] = []
    index = np.empty(len(targets), dtype=int)
    problems: list[Problem] = []
    for i, name in enumerate(targets):
        row = unique.get(name)
        if row is None:
            star = _resolve_one(name, cat, catalog, field.format(i=i), problems)
            if star is None:
                continue
            row = unique[name] = len(found)
            found.append(star)
        index[i] = row
    if problems:
        raise InputError.collect(problems)
    if not found:
        raise InputError("no targets given", field.format(i=0))
    return _concat(found).take(index)


def _resolve_one(
    name: str, cat: Catalog, catalog: Catalog | None, where: str, problems: list[Problem]
) -> Catalog | None:
    try:
        hip = resolve_hip(name, where)
    except UnknownStarError as exc:
        # a label of an imported catalog (no HIP) may still match
        hits = np.flatnonzero(cat.label == name)
        if hits.size:
            return cat.take(hits[:1])
        problems.extend(exc.problems)
        return None
    star = star_by_hip(hip, catalog)
    if star is None:
        problems.append(Problem(where, f"HIP {hip} ({name!r}) is not in catalog {cat.name!r}"))
    return star


def _concat(rows: list[Catalog]) -> Catalog:
    from dataclasses import fields, replace

    first = rows[0]
    arrays: dict[str, Any] = {
        f.name: np.concatenate([getattr(r, f.name) for r in rows])
        for f in fields(first)
        if isinstance(getattr(first, f.name), np.ndarray)
    }
    return replace(first, **arrays)
