"""Errors the shells translate into a 4xx answer or a non-zero exit.

Every error names the input it is about (``field``: a dotted path such as
``sightings[3].elevation_deg``) and says what to do, because a field crew on a
mountain cannot phone anyone. Every problem carries a stable ``code`` from
:mod:`starcal.messages` and its ``params``, so a client can say it in its own language::

    raise InputError.of("options.number_range", "options.reject_sigma", lo=2, hi=100)
    problems.append(Problem.of("catalog.csv_required", f"row {n}.ra_deg"))
"""

from __future__ import annotations

import dataclasses
from typing import Any, Self

from . import messages


@dataclasses.dataclass
class Problem:
    """One thing wrong with the input: where, which message (code) with what (params)."""

    field: str | None
    code: str
    params: dict[str, Any] = dataclasses.field(default_factory=dict)
    message: str = ""

    @classmethod
    def of(cls, code: str, where: str | None = None, /, **params: Any) -> Problem:
        """The problem ``code`` (a key of :data:`starcal.messages.MESSAGES`) at ``where``."""
        plain = messages.jsonable(params)
        return cls(where, code, plain, messages.render(code, plain))

    def at(self, where: str | None) -> Problem:
        """The same problem about another field."""
        return dataclasses.replace(self, field=where)

    def to_dict(self) -> dict[str, Any]:
        return {"field": self.field, "message": self.message, "code": self.code, "params": self.params}


class StarCalError(Exception):
    """Base class of StarCal's own errors."""


class InputError(StarCalError, ValueError):
    """Bad input: one or more problems, each naming its field."""

    def __init__(self, problems: list[Problem]):
        if not problems:
            raise TypeError("an InputError needs at least one problem")
        self.problems = list(problems)
        self.field = self.problems[0].field
        super().__init__(self.problems[0].message if len(self.problems) == 1 else "; ".join(
            f"{p.field}: {p.message}" if p.field else p.message for p in self.problems))

    @classmethod
    def of(cls, code: str, where: str | None = None, /, **params: Any) -> Self:
        """One problem: ``InputError.of("options.bool", "options.reject_outliers")``."""
        return cls([Problem.of(code, where, **params)])

    @classmethod
    def collect(cls, problems: list[Problem]) -> Self:
        return cls(problems)

    def to_dict(self) -> dict:
        return {"detail": [p.to_dict() for p in self.problems]}


class UnknownStarError(InputError):
    """A target name that no catalog entry answers to."""

    def __init__(self, name: str, suggestions: list[str], field: str | None = "target"):
        self.name = name
        self.suggestions = suggestions
        if suggestions:
            problem = Problem.of("star.unknown_suggest", field, name=name, suggestions=", ".join(suggestions))
        else:
            problem = Problem.of("star.unknown", field, name=name)
        super().__init__([problem])
