"""Earth orientation (UT1−UTC, polar motion) offline, with provenance.

Sources, in order of preference for each instant:

1. an explicit override (``dut1_s``, ``xp_arcsec``, ``yp_arcsec``) from the input file;
2. a user-loaded IERS finals2000A / Bulletin A file (``starcal eop load``);
3. the finals2000A table bundled by ``astropy-iers-data``.

Instants past the end of every table get the table's last (predicted) value and an
explicit warning that is carried into every result: never a silent zero, never a crash.
astropy is told never to download (docs/design.md §3).
"""

from __future__ import annotations

import json
import shutil
from dataclasses import dataclass, field, replace
from datetime import UTC, datetime
from pathlib import Path

import astropy.units as u
import numpy as np
from astropy.time import Time
from astropy.utils import iers

from ..errors import InputError

iers.conf.auto_download = False
iers.conf.auto_max_age = None
# StarCal asks the tables for instants past their end on purpose and states that fact itself
# (``warnings`` of every result); astropy's own warning would need the process-global warning
# filters changed during each computation, which concurrent reductions must not do.
iers.conf.iers_degraded_accuracy = "ignore"

#: astropy IERS status codes
_MEASURED = (iers.FROM_IERS_B, iers.FROM_IERS_A)
_PREDICTED = iers.FROM_IERS_A_PREDICTION

USER_FILE_NAME = "finals2000A.user"
USER_META_NAME = "finals2000A.user.json"


@dataclass(frozen=True)
class EopOverride:
    """Explicit Earth-orientation values for every instant of one input."""

    dut1_s: float | None = None
    xp_arcsec: float | None = None
    yp_arcsec: float | None = None

    @property
    def is_empty(self) -> bool:
        return self.dut1_s is None and self.xp_arcsec is None and self.yp_arcsec is None


@dataclass(frozen=True)
class EopTable:
    """One IERS table and how to name it in a report."""

    table: iers.IERS_A
    kind: str  # "bundled" | "user"
    description: str

    @property
    def mjd_range(self) -> tuple[float, float]:
        mjd = self.table["MJD"].to_value(u.d)
        return float(mjd[0]), float(mjd[-1])

    @property
    def last_measured_mjd(self) -> float:
        pred = self.table.meta.get("predictive_mjd")
        return float(pred) if pred is not None else self.mjd_range[1]

    @property
    def coverage(self) -> str:
        """``"measured until …, predicted from …"`` (:func:`measured_and_predicted`)."""
        return coverage_text(*measured_and_predicted(self.table))


def measured_and_predicted(table) -> tuple[float | None, float | None]:
    """``(measured_until_mjd, predicted_from_mjd)`` of a parsed IERS table.

    Measured: UT1−UTC and polar motion both flagged ``I`` (IERS Bulletin A, readme.finals2000A
    columns 17 and 58) or given by Bulletin B (astropy's combined flag ``B``); predicted:
    either flagged ``P``. A table without flags (IERS B) is measured throughout: no predicted
    day. None where no row is of that kind.
    """
    mjd = np.asarray(table["MJD"].to_value(u.d), dtype=float)
    if "UT1Flag" not in table.colnames or "PolPMFlag" not in table.colnames:
        return (float(mjd[-1]) if mjd.size else None), None
    ut1 = np.char.strip(np.asarray(table["UT1Flag"], dtype=str))
    pm = np.char.strip(np.asarray(table["PolPMFlag"], dtype=str))
    predicted = (ut1 == "P") | (pm == "P")
    measured = np.isin(ut1, ("I", "B")) & np.isin(pm, ("I", "B"))
    until = float(mjd[measured].max()) if np.any(measured) else None
    since = float(mjd[predicted].min()) if np.any(predicted) else None
    return until, since


def coverage_text(measured_until_mjd: float | None, predicted_from_mjd: float | None) -> str:
    """How a description states the split: ``measured until 2026-03-01, predicted from 2026-03-02``."""
    parts = [f"measured until {_mjd_iso(measured_until_mjd)}" if measured_until_mjd is not None
             else "nothing measured"]
    if predicted_from_mjd is not None:
        parts.append(f"predicted from {_mjd_iso(predicted_from_mjd)}")
    return ", ".join(parts)


@dataclass
class EarthOrientation:
    """UT1−UTC and polar motion at N instants, and where they came from."""

    dut1_s: np.ndarray
    xp_arcsec: np.ndarray
    yp_arcsec: np.ndarray
    predicted: np.ndarray  # bool per instant
    out_of_range: np.ndarray  # bool per instant
    source: str
    sources: list[str]
    warnings: list[str] = field(default_factory=list)

    def at(self, rows: np.ndarray) -> EarthOrientation:
        """The values at the instants ``rows`` (indices, repeats allowed; one value serves all)."""

        def pick(a: np.ndarray) -> np.ndarray:
            a = np.asarray(a).reshape(-1)
            return a[rows] if a.size > 1 else np.repeat(a, np.size(rows))

        return replace(self, dut1_s=pick(self.dut1_s), xp_arcsec=pick(self.xp_arcsec),
                       yp_arcsec=pick(self.yp_arcsec), predicted=pick(self.predicted),
                       out_of_range=pick(self.out_of_range))

    def provenance(self) -> dict:
        """The report block every result carries (``eop``)."""
        one = self.dut1_s.size == 1
        return {
            "source": self.source,
            "sources": self.sources,
            "predicted": bool(np.any(self.predicted)),
            "out_of_range": bool(np.any(self.out_of_range)),
            "dut1_s": _scalar_or_range(self.dut1_s, one),
            "xp_arcsec": _scalar_or_range(self.xp_arcsec, one),
            "yp_arcsec": _scalar_or_range(self.yp_arcsec, one),
            "warnings": list(self.warnings),
        }


def _scalar_or_range(values: np.ndarray, one: bool) -> float | dict:
    if one:
        return round(float(values.ravel()[0]), 7)
    return {"min": round(float(values.min()), 7), "max": round(float(values.max()), 7)}


def bundled_table() -> EopTable:
    """The finals2000A table shipped by astropy-iers-data."""
    return _bundled()


_BUNDLED: EopTable | None = None


def _bundled() -> EopTable:
    global _BUNDLED
    if _BUNDLED is None:
        import astropy_iers_data

        table = iers.IERS_A.open(iers.IERS_A_FILE)
        t = EopTable(table, "bundled", "")
        lo, hi = t.mjd_range
        desc = (
            f"bundled IERS finals2000A (astropy-iers-data {astropy_iers_data.__version__}), "
            f"{_mjd_iso(lo)} to {_mjd_iso(hi)}, {t.coverage}"
        )
        _BUNDLED = EopTable(table, "bundled", desc)
    return _BUNDLED


def _mjd_iso(mjd: float) -> str:
    return Time(mjd, format="mjd", scale="utc").strftime("%Y-%m-%d")


def read_iers_file(path: Path) -> iers.IERS_A:
    """Parse a finals2000A / Bulletin A file; a clear error when it is not one."""
    try:
        table = iers.IERS_A.open(str(path))
    except FileNotFoundError as exc:
        raise InputError.of("eop.no_such_file", "FILE", path=path) from exc
    except Exception as exc:  # astropy raises a variety of parse errors
        raise InputError.of("eop.not_finals", "FILE", path=path, detail=str(exc)) from exc
    if len(table) == 0:
        raise InputError.of("eop.no_rows", "FILE", path=path)
    return table


_USER_CACHE: dict[str, tuple[float, EopTable]] = {}


def user_table(eop_dir: Path | None) -> EopTable | None:
    """The user-loaded table in ``eop_dir``, if any (cached on file mtime)."""
    if eop_dir is None:
        return None
    path = eop_dir / USER_FILE_NAME
    if not path.exists():
        return None
    mtime = path.stat().st_mtime
    cached = _USER_CACHE.get(str(path))
    if cached and cached[0] == mtime:
        return cached[1]
    table = read_iers_file(path)
    meta = {}
    meta_path = eop_dir / USER_META_NAME
    if meta_path.exists():
        meta = json.loads(meta_path.read_text())
    t = EopTable(table, "user", "")
    lo, hi = t.mjd_range
    desc = (
        f"user IERS file {meta.get('original_name', USER_FILE_NAME)} (loaded "
        f"{meta.get('loaded_utc', '?')}), {_mjd_iso(lo)} to {_mjd_iso(hi)}, {t.coverage}"
    )
    t = EopTable(table, "user", desc)
    _USER_CACHE[str(path)] = (mtime, t)
    return t


def install_user_file(source: Path, eop_dir: Path, original_name: str | None = None) -> EopTable:
    """Validate an IERS file and install it as the user table (``original_name``: how the
    report names it; default the file's name)."""
    read_iers_file(source)  # refuse a bad file before touching the installed one
    eop_dir.mkdir(parents=True, exist_ok=True)
    tmp = eop_dir / (USER_FILE_NAME + ".tmp")
    shutil.copyfile(source, tmp)
    tmp.replace(eop_dir / USER_FILE_NAME)
    (eop_dir / USER_META_NAME).write_text(
        json.dumps(
            {
                "original_name": original_name or source.name,
                "loaded_utc": datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
            }
        )
    )
    _USER_CACHE.pop(str(eop_dir / USER_FILE_NAME), None)
    table = user_table(eop_dir)
    assert table is not None
    return table


def earth_orientation(
    utc: Time, override: EopOverride | None = None, eop_dir: Path | None = None
) -> EarthOrientation:
    """UT1−UTC and polar motion at each instant of ``utc`` (vectorized).

    The values are plain arrays owned by the result: :mod:`.places` passes them to ERFA with
    each call, so concurrent reductions with different tables or overrides stay independent.
    """
    return _earth_orientation(utc, override, eop_dir)


def _earth_orientation(
    utc: Time, override: EopOverride | None, eop_dir: Path | None
) -> EarthOrientation:
    utc = Time(utc, scale="utc")
    shape = np.shape(utc.jd1)
    tables = [t for t in (user_table(eop_dir), _bundled()) if t is not None]

    dut1 = np.full(shape, np.nan)
    xp = np.full(shape, np.nan)
    yp = np.full(shape, np.nan)
    status = np.full(shape, iers.TIME_BEYOND_IERS_RANGE)
    chosen = np.full(shape, -1)
    # Prefer a measured value from any table, then a predicted one, then the edge value.
    for rank in (_MEASURED, (_PREDICTED,), None):
        for i, table in enumerate(tables):
            todo = chosen < 0
            if not np.any(todo):
                break
            t_sub = utc[todo] if shape else utc
            d, st = table.table.ut1_utc(t_sub, return_status=True)
            px, py = table.table.pm_xy(t_sub)
            st = np.asarray(st)
            if rank is None:
                ok = np.ones_like(st, dtype=bool)
                mjd_lo, mjd_hi = table.mjd_range
                edge = np.clip(np.atleast_1d(t_sub.mjd), mjd_lo, mjd_hi)
                edge_t = Time(edge, format="mjd", scale="utc")
                d, _ = table.table.ut1_utc(edge_t, return_status=True)
                px, py = table.table.pm_xy(edge_t)
                if not shape:
                    d, px, py = d[0], px[0], py[0]
            else:
                ok = np.isin(st, rank)
            _assign(dut1, todo, ok, d.to_value(u.s))
            _assign(xp, todo, ok, px.to_value(u.arcsec))
            _assign(yp, todo, ok, py.to_value(u.arcsec))
            _assign(status, todo, ok, st)
            _assign(chosen, todo, ok, np.full(st.shape, i))
        if not np.any(chosen < 0):
            break

    warnings: list[str] = []
    out_of_range = (status == iers.TIME_BEYOND_IERS_RANGE) | (status == iers.TIME_BEFORE_IERS_RANGE)
    predicted = (status == _PREDICTED) | out_of_range
    used = sorted(set(np.atleast_1d(chosen).tolist()))
    sources = [tables[i].description for i in used]
    if np.any(out_of_range):
        last = max(t.mjd_range[1] for t in tables)
        warnings.append(
            f"{int(np.count_nonzero(out_of_range))} instant(s) lie outside every Earth-orientation "
            f"table (the newest ends {_mjd_iso(last)}): the table's edge value was used, so UT1 "
            "and hence longitude may be off by tens of ms. Load a current IERS finals2000A file "
            "with `starcal eop load FILE` or give an `eop` override."
        )
    elif np.any(predicted):
        warnings.append(
            "Earth orientation for some instants is predicted, not measured: UT1-UTC may be off "
            "by a few ms. Reduce again once a newer IERS file is loaded."
        )

    source = " + ".join(tables[i].kind for i in used)
    if override is not None and not override.is_empty:
        parts = []
        if override.dut1_s is not None:
            dut1 = np.full(shape, float(override.dut1_s))
            parts.append("dut1")
        if override.xp_arcsec is not None:
            xp = np.full(shape, float(override.xp_arcsec))
            parts.append("xp")
        if override.yp_arcsec is not None:
            yp = np.full(shape, float(override.yp_arcsec))
            parts.append("yp")
        complete = len(parts) == 3
        source = "override" if complete else f"override ({', '.join(parts)}) + {source}"
        sources = [f"override: {', '.join(parts)} given in the input"] + ([] if complete else sources)
        if complete:
            predicted = np.zeros(shape, dtype=bool)
            out_of_range = np.zeros(shape, dtype=bool)
            warnings = []
        elif override.dut1_s is not None:
            # UT1 given: what remains predicted / out of range is polar motion only
            warnings = [w.replace("UT1 and hence longitude", "polar motion") for w in warnings]

    return EarthOrientation(
        dut1_s=np.asarray(dut1, dtype=float),
        xp_arcsec=np.asarray(xp, dtype=float),
        yp_arcsec=np.asarray(yp, dtype=float),
        predicted=np.asarray(predicted),
        out_of_range=np.asarray(out_of_range),
        source=source,
        sources=sources,
        warnings=warnings,
    )


def _assign(target: np.ndarray, todo: np.ndarray, ok: np.ndarray, values) -> None:
    """target[todo][ok] = values[ok], for 0-d and N-d targets alike."""
    values = np.asarray(values)
    if target.ndim == 0:
        if bool(np.all(todo)) and bool(np.all(ok)):
            target[...] = values
        return
    idx = np.flatnonzero(todo)[np.asarray(ok)]
    target.flat[idx] = np.asarray(values)[np.asarray(ok)]
