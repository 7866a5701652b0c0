"""The registry of reduction methods: each method is declared once, here.

An entry names the method, its reducer, its report model (:mod:`starcal.reports`), the report
numbers the history reads, the pointing series it contributes (or the personal-equation
series), the report list its per-item CSV rows come from, and its UI label key. Everything
else derives from the registry: the exchange format's and the API's method value sets, the
database's check constraint, the reducer dispatch of the web layer, the history's numbers
and series, the export columns, ``GET /api/v1/methods`` and the ``starcal-report/1`` schema.

A new method: add its :class:`MethodSpec` here (or :func:`register` it before ``starcal.exchange``
is imported), write its reducer and its report model, and its view in the review page
(``frontend/review/sessionview.js``). An existing database needs a migration widening the
``sessions.method`` check constraint; a new one is created with it.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

from pydantic import BaseModel

from .reports import ArcLengthReport, EqualAltitudeReport, TimeAngleReport


@dataclass(frozen=True)
class PointingSeries:
    """One history series of a pointing method: the report keys of its value, σ and count, and the
    instrument columns that limit it (|value|, σ, RMS about zero; None: no such limit)."""

    quantity: str
    value_key: str
    sigma_key: str
    n_key: str
    abs_limit_column: str | None = None
    sigma_limit_column: str | None = None
    rms_limit_column: str | None = None


@dataclass(frozen=True)
class MethodSpec:
    name: str
    #: ``"module:function"`` (imported on first use) or the callable ``(document, context) → dict``
    reducer: str | Callable[..., dict]
    report_model: type[BaseModel]
    #: "pointing": judged per :attr:`series`; "personal_equation": the personal-equation series
    kind: Literal["pointing", "personal_equation"]
    #: report numbers the history reads (top-level keys of the report, each a field of the model)
    quantities: tuple[str, ...]
    series: tuple[PointingSeries, ...] = ()
    #: the report's list of per-item rows (the session's results CSV)
    result_list: str = ""
    #: the i18n key of the method's name in the apps, and its English text
    label_key: str = ""
    label: str = ""
    extra: dict[str, Any] = field(default_factory=dict)

    def reduce(self, doc: Any, ctx: Any) -> dict:
        fn = self.reducer
        if isinstance(fn, str):
            module, _, name = fn.partition(":")
            fn = getattr(importlib.import_module(module), name)
        return fn(doc, ctx)

    def check(self) -> None:
        """Every key the entry names is a field of its report model."""
        fields = self.report_model.model_fields
        keys = [*self.quantities, *(k for s in self.series for k in (s.value_key, s.sigma_key, s.n_key))]
        if self.result_list:
            keys.append(self.result_list)
        missing = [k for k in keys if k not in fields]
        if missing:
            raise ValueError(f"method {self.name!r}: {', '.join(missing)} not fields of "
                             f"{self.report_model.__name__}")
        if self.kind == "pointing" and not self.series:
            raise ValueError(f"method {self.name!r}: a pointing method needs at least one series")


_REGISTRY: dict[str, MethodSpec] = {}


def register(spec: MethodSpec) -> MethodSpec:
    """Add a method (checked); the value sets that derive from the registry are read when the
    modules using them are imported, so register before importing ``starcal.exchange``."""
    spec.check()
    if spec.name in _REGISTRY:
        raise ValueError(f"method {spec.name!r} is registered already")
    _REGISTRY[spec.name] = spec
    return spec


def get(name: str) -> MethodSpec | None:
    return _REGISTRY.get(name)


def all_methods() -> tuple[MethodSpec, ...]:
    return tuple(_REGISTRY.values())


def names() -> tuple[str, ...]:
    return tuple(_REGISTRY)


def of_kind(kind: str) -> tuple[str, ...]:
    return tuple(s.name for s in _REGISTRY.values() if s.kind == kind)


def report_numbers() -> tuple[str, ...]:
    """Every history number of every method, in registry order, each once."""
    return tuple(dict.fromkeys(q for s in _REGISTRY.values() for q in s.quantities))


def pointing_series() -> dict[str, tuple[str, PointingSeries]]:
    """quantity → (method, series) of every pointing method."""
    return {ser.quantity: (s.name, ser) for s in _REGISTRY.values() for ser in s.series}


def result_lists() -> tuple[str, ...]:
    """Where per-item rows live in reports, in registry order (then a pointing-model fit's)."""
    lists = [s.result_list for s in _REGISTRY.values() if s.result_list]
    return tuple(dict.fromkeys([*lists, "residuals"]))


register(MethodSpec(
    name="arc_length", reducer="starcal.reductions.arc_length:reduce", report_model=ArcLengthReport,
    kind="pointing", quantities=("pointing_error_arcsec", "sigma_arcsec", "n_pairs"),
    series=(PointingSeries("arc_delta", "pointing_error_arcsec", "sigma_arcsec", "n_pairs",
                           abs_limit_column="arc_pointing_error_max_arcsec",
                           sigma_limit_column="arc_sigma_max_arcsec"),),
    result_list="pairs", label_key="setup.method.arc_length", label="Star arc length",
))
register(MethodSpec(
    name="time_angle", reducer="starcal.reductions.time_angle:reduce", report_model=TimeAngleReport,
    kind="pointing",
    quantities=("mean_daz_cos_el_arcsec", "mean_del_arcsec", "sigma_daz_cos_el_arcsec",
                "sigma_del_arcsec", "n"),
    series=(PointingSeries("ta_daz_cos_el", "mean_daz_cos_el_arcsec", "sigma_daz_cos_el_arcsec", "n",
                           rms_limit_column="ta_daz_cos_el_rms_max_arcsec"),
            PointingSeries("ta_del", "mean_del_arcsec", "sigma_del_arcsec", "n",
                           rms_limit_column="ta_del_rms_max_arcsec")),
    result_list="sightings", label_key="setup.method.time_angle", label="Time angle",
))
register(MethodSpec(
    name="equal_altitude", reducer="starcal.reductions.equal_altitude:reduce",
    report_model=EqualAltitudeReport, kind="personal_equation",
    quantities=("personal_equation_s", "sigma_personal_equation_s", "n_groups", "sigma_longitude_s",
                "sigma_latitude_arcsec"),
    result_list="groups", label_key="setup.method.equal_altitude", label="Multi-star equal altitude",
))
