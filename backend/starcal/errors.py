"""Errors the shells translate into a 4xx answer or a non-zero exit.

Every error names the input it is about (``field``: a dotted path such as
``sightings[3].elevation_deg``) and says what to do, because a field crew on a
mountain cannot phone anyone.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class Problem:
    """One thing wrong with the input."""

    field: str | None
    message: str

    def to_dict(self) -> dict[str, str | None]:
        return {"field": self.field, "message": self.message}


class StarCalError(Exception):
    """Base class of StarCal's own errors."""


class InputError(StarCalError, ValueError):
    """Bad input: one or more problems, each naming its field."""

    def __init__(self, message: str, field: str | None = None, problems: list[Problem] | None = None):
        self.problems = problems or [Problem(field, message)]
        self.field = field if field is not None else self.problems[0].field
        super().__init__(message if problems is None else "; ".join(
            f"{p.field}: {p.message}" if p.field else p.message for p in self.problems))

    @classmethod
    def collect(cls, problems: list[Problem]) -> InputError:
        return cls(problems[0].message, problems[0].field, problems)

    def to_dict(self) -> dict:
        return {"detail": [p.to_dict() for p in self.problems]}


class UnknownStarError(InputError):
    """A target name that no catalog entry answers to."""

    def __init__(self, name: str, suggestions: list[str], field: str | None = "target"):
        self.name = name
        self.suggestions = suggestions
        hint = f" Did you mean: {', '.join(suggestions)}?" if suggestions else ""
        super().__init__(
            f"unknown star {name!r}.{hint} Use a HIP number (e.g. 'HIP 11767'), a proper name, "
            "a Bayer designation ('alpha UMi', 'α UMi') or a Chinese name ('勾陈一').",
            field,
        )
