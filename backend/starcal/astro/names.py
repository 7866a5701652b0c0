"""Star names: "HIP 11767", "Polaris", "alpha UMi", "α UMi", "1 UMi" and "勾陈一" are one star.

The table (data/star_names.csv) holds proper names, Bayer and Flamsteed designations
from the OS bright-star catalog (CC0) and StarCal's own Chinese names; see
scripts/make_star_names.py.
"""

from __future__ import annotations

import csv
import difflib
import re
import unicodedata
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

from ..errors import UnknownStarError

GREEK = {
    "α": "alpha", "β": "beta", "γ": "gamma", "δ": "delta", "ε": "epsilon", "ζ": "zeta",
    "η": "eta", "θ": "theta", "ι": "iota", "κ": "kappa", "λ": "lambda", "μ": "mu", "ν": "nu",
    "ξ": "xi", "ο": "omicron", "π": "pi", "ρ": "rho", "σ": "sigma", "τ": "tau",
    "υ": "upsilon", "φ": "phi", "χ": "chi", "ψ": "psi", "ω": "omega",
}
#: three-letter abbreviations (as in SIMBAD: "alf UMi") and common variants
_GREEK_ALIASES = {
    "alf": "alpha", "bet": "beta", "gam": "gamma", "del": "delta", "eps": "epsilon",
    "zet": "zeta", "tet": "theta", "the": "theta", "iot": "iota", "kap": "kappa",
    "lam": "lambda", "omi": "omicron", "sig": "sigma", "ups": "upsilon", "ome": "omega",
    "ksi": "xi", "ϑ": "theta", "ς": "sigma", "φ": "phi", "ϕ": "phi",
}
_SUPERSCRIPTS = str.maketrans("¹²³⁴⁵⁶⁷⁸⁹⁰", "1234567890")


@dataclass(frozen=True)
class StarName:
    hip: int
    proper_name: str
    bayer: str
    flamsteed: str
    constellation: str
    chinese_name: str

    @property
    def display(self) -> str:
        """The name a crew would say: proper name, else Bayer, else HIP number."""
        return self.proper_name or self.bayer or self.flamsteed or f"HIP {self.hip}"

    def aliases(self) -> list[str]:
        return [a for a in (self.proper_name, self.bayer, self.flamsteed, self.chinese_name) if a]


@lru_cache
def names_table() -> dict[int, StarName]:
    text = resources.files("starcal.astro").joinpath("data/star_names.csv").read_text("utf-8")
    rows = csv.DictReader(text.splitlines())
    return {int(r["hip"]): StarName(int(r["hip"]), r["proper_name"], r["bayer"], r["flamsteed"],
                                    r["constellation"], r["chinese_name"]) for r in rows}


def normalize(name: str) -> str:
    """Canonical lookup key: NFKC, lower case, Greek letters spelled out, single spaces."""
    s = unicodedata.normalize("NFKC", name.translate(_SUPERSCRIPTS)).strip().lower()
    for letter, word in GREEK.items():
        s = s.replace(letter, f"{word} ")
    s = re.sub(r"[\s_\-]+", " ", s).strip()
    s = re.sub(r"^([a-z]+)\s?(\d)\b", r"\1\2", s)  # "alpha 2 cvn" -> "alpha2 cvn"
    head, _, rest = s.partition(" ")
    m = re.match(r"([a-zϑςϕ]+)(\d*)$", head)
    if m and m.group(1) in _GREEK_ALIASES:
        s = f"{_GREEK_ALIASES[m.group(1)]}{m.group(2)} {rest}".strip()
    return s


@lru_cache
def _index() -> dict[str, int]:
    index: dict[str, int] = {}
    for star in names_table().values():
        for alias in star.aliases():
            index.setdefault(normalize(alias), star.hip)
        # "alpha CVn" finds α² CVn when no α¹ entry competes for the short form
        m = re.match(r"([a-z]+)(\d)\s(.+)$", normalize(star.bayer)) if star.bayer else None
        if m:
            index.setdefault(f"{m.group(1)} {m.group(3)}", star.hip)
    return index


_HIP_RE = re.compile(r"^\s*(?:hip|hipparcos)?\s*[-_ ]?\s*(\d{1,6})\s*$", re.IGNORECASE)


def resolve_hip(name: str, field: str | None = "target") -> int:
    """The HIP number a target name stands for, or :class:`UnknownStarError` with close matches."""
    if not isinstance(name, str) or not name.strip():
        raise UnknownStarError(str(name), [], field)
    m = _HIP_RE.match(name)
    if m:
        return int(m.group(1))
    key = normalize(name)
    hip = _index().get(key)
    if hip is not None:
        return hip
    raise UnknownStarError(name, suggestions(name), field)


def suggestions(name: str, n: int = 5) -> list[str]:
    index = _index()
    table = names_table()
    close = difflib.get_close_matches(normalize(name), list(index), n=n * 2, cutoff=0.6)
    out: list[str] = []
    for key in close:
        star = table[index[key]]
        label = f"{display_name(star.hip)} (HIP {star.hip})"
        if label not in out:
            out.append(label)
    return out[:n]


def display_name(hip: int) -> str:
    """The name a crew would say that also names this star back: the proper name, Bayer or
    Flamsteed designation that :func:`resolve_hip` maps to ``hip`` (two stars are both
    "Sabik": η Oph keeps it, η Ser is shown as "η Ser"), else "HIP n"."""
    star = names_table().get(int(hip))
    if star is None:
        return f"HIP {hip}"
    index = _index()
    for alias in (star.proper_name, star.bayer, star.flamsteed):
        if alias and index.get(normalize(alias)) == star.hip:
            return alias
    return f"HIP {hip}"
