"""Independent truth for the equal-altitude method: readings made with pyerfa ``atco13`` directly.

Nothing here uses StarCal's astronomy: star astrometry comes from the catalog arrays
(input data only), space motion to J2000 by ``erfa.pmsafe``, observed places by
``erfa.atco13`` (CIO-based, with refraction from each sighting's T/P/RH/λ), times by
``erfa.dtf2d``. A hidden personal delay τ makes every recorded time late:
recorded UTC = true instant + τ. The readings also carry a vertical index error and
Gaussian noise. :func:`plain_gauss_newton` is a plain reference solver on atco13 with
numerical partials.

Wrong-star blunders (:func:`wrong_star_night`): on a random night (random site, date,
altitude, stars, τ, EOP, meteo) one planned star's sightings are read on a catalog
neighbour 1–4° away, entered under the planned name.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, replace
from datetime import UTC, datetime, timedelta

import erfa
import numpy as np
from starcal.astro.stars import default_catalog

AS2R = math.pi / 648000.0
J2000 = 2451545.0


@dataclass(frozen=True)
class Truth:
    """The site and errors hidden in the readings."""

    latitude_deg: float = 39.9 + 0.123 / 3600
    longitude_deg: float = 116.4 + 0.456 / 3600
    height_m: float = 60.0
    tau_s: float = 0.085  # personal delay: recorded = true + τ
    index_error_arcsec: float = 8.0
    noise_arcsec: float = 1.5
    dut1_s: float = 0.0123
    xp_arcsec: float = 0.1234
    yp_arcsec: float = 0.3456
    temperature_c: float = 5.0
    pressure_hpa: float = 1005.0
    relative_humidity: float = 0.45
    wavelength_um: float = 0.55


def _rows(hip) -> np.ndarray:
    cat = default_catalog()
    order = np.argsort(cat.hip)
    return order[np.searchsorted(cat.hip, np.asarray(hip, dtype=np.int64), sorter=order)]


def star_arrays(hip: np.ndarray) -> dict[str, np.ndarray]:
    """atco13 inputs (ICRS J2000, rad/yr, arcsec, km/s) of HIP stars via erfa.pmsafe."""
    cat = default_catalog()
    idx = _rows(hip)
    mas = AS2R / 1000.0
    dec = cat.dec_rad[idx]
    pmr = cat.pmra_cosdec_masyr[idx] * mas / np.cos(dec)
    pmd = cat.pmdec_masyr[idx] * mas
    px = np.maximum(cat.parallax_mas[idx], 0.0) / 1000.0
    rv = np.nan_to_num(cat.rv_kms[idx])
    ep = cat.epoch_jd_tt[idx]
    with warnings.catch_warnings():  # stars without parallax: ERFA puts them far away (its note 6)
        warnings.simplefilter("ignore", erfa.ErfaWarning)
        ra2, dec2, pmr2, pmd2, px2, rv2 = erfa.pmsafe(
            cat.ra_rad[idx], dec, pmr, pmd, px, rv, ep, np.zeros_like(ep), J2000, 0.0
        )
    return {"rc": ra2, "dc": dec2, "pr": pmr2, "pd": pmd2, "px": px2, "rv": rv2}


def utc_jd(times: list[datetime]) -> tuple[np.ndarray, np.ndarray]:
    y = np.array([t.year for t in times])
    mo = np.array([t.month for t in times])
    d = np.array([t.day for t in times])
    h = np.array([t.hour for t in times])
    mi = np.array([t.minute for t in times])
    s = np.array([t.second + t.microsecond * 1e-6 for t in times])
    return erfa.dtf2d("UTC", y, mo, d, h, mi, s)


def observed(hip, times, latitude_deg, longitude_deg, truth: Truth, refracted: bool = True):
    """atco13 observed azimuth and elevation [rad] of each (star, instant)."""
    st = star_arrays(np.asarray(hip))
    u1, u2 = utc_jd(times)
    phpa = truth.pressure_hpa if refracted else 0.0
    aob, zob, *_ = erfa.atco13(
        st["rc"], st["dc"], st["pr"], st["pd"], st["px"], st["rv"], u1, u2, truth.dut1_s,
        math.radians(longitude_deg), math.radians(latitude_deg), truth.height_m,
        truth.xp_arcsec * AS2R, truth.yp_arcsec * AS2R,
        phpa, truth.temperature_c, truth.relative_humidity, truth.wavelength_um,
    )
    return np.asarray(aob), math.pi / 2 - np.asarray(zob)


def _rough_altaz(hip, times, latitude_deg, longitude_deg):
    """Scheduling only: mean place and GMST, good to a few arcminutes."""
    cat = default_catalog()
    idx = _rows(hip)
    u1, u2 = utc_jd(times)
    gmst = erfa.gmst06(u1, u2, u1, u2)
    ha = np.atleast_1d(gmst)[None, :] + math.radians(longitude_deg) - cat.ra_rad[idx][:, None]
    phi = math.radians(latitude_deg)
    dec = cat.dec_rad[idx][:, None]
    sh = np.sin(phi) * np.sin(dec) + np.cos(phi) * np.cos(dec) * np.cos(ha)
    h = np.arcsin(sh)
    az = np.arctan2(-np.cos(dec) * np.sin(ha),
                    np.sin(dec) * np.cos(phi) - np.cos(dec) * np.sin(phi) * np.cos(ha))
    return np.mod(az, 2 * math.pi), h


def plan_group(
    start: datetime,
    truth: Truth,
    *,
    n_stars: int = 14,
    per_star: int = 12,
    altitude_deg: float = 45.0,
    spacing_s: float = 10.0,
    window_min: float = 58.0,
    max_mag: float = 5.0,
    exclude: set[int] | None = None,
) -> list[tuple[int, datetime]]:
    """Stars crossing the altitude circle inside the window, balanced over the four quadrants."""
    cat = default_catalog()
    cand = cat.hip[(cat.mag <= max_mag) & (cat.hip > 0)]
    if exclude:
        cand = np.array([h for h in cand if int(h) not in exclude])
    grid = [start + timedelta(minutes=m) for m in range(int(window_min) + 1)]
    az, h = _rough_altaz(cand, grid, truth.latitude_deg, truth.longitude_deg)
    d = h - math.radians(altitude_deg)
    cross = np.signbit(d[:, :-1]) != np.signbit(d[:, 1:])
    found = []
    for i, j in zip(*np.nonzero(cross), strict=True):
        frac = d[i, j] / (d[i, j] - d[i, j + 1])
        if abs(math.sin(az[i, j])) < 0.3:
            continue
        found.append((j + frac, int(cand[i]), int(np.mod(az[i, j], 2 * math.pi) // (math.pi / 2))))
    found.sort()
    half = (per_star - 1) / 2 * spacing_s / 60.0

    def pick(quota: int) -> list[tuple[float, int]]:
        chosen, counts, last_end = [], [0, 0, 0, 0], -1e9
        for tm, hip, q in found:
            if len(chosen) == n_stars:
                break
            if tm - half < max(last_end + 0.4, 0.5) or tm + half > window_min or counts[q] >= quota:
                continue
            if any(c[1] == hip for c in chosen):
                continue
            chosen.append((tm, hip))
            counts[q] += 1
            last_end = tm + half
        return chosen

    for quota in range(math.ceil(n_stars / 4) + 1, n_stars + 1):  # relax the balance only if needed
        chosen = pick(quota)
        if len(chosen) == n_stars:
            break
    else:
        raise RuntimeError(f"only {len(chosen)} stars cross {altitude_deg}° in the window")
    out = []
    for tm, hip in chosen:
        for k in range(per_star):
            t = start + timedelta(minutes=tm) + timedelta(seconds=(k - (per_star - 1) / 2) * spacing_s)
            out.append((hip, t.replace(microsecond=(t.microsecond // 1000) * 1000)))
    return out


def make_document(
    truth: Truth,
    starts: list[datetime],
    *,
    seed: int = 1,
    n_stars: int = 14,
    per_star: int = 12,
    blunders: dict[int, float] | None = None,
    options: dict | None = None,
    site_offset_deg: tuple[float, float] = (0.3, -0.4),
    known: bool = True,
    eop_override: bool = True,
    altitude_deg: float = 45.0,
    max_mag: float = 5.0,
    spacing_s: float = 10.0,
    sighted_instead: dict[int, int] | None = None,
) -> dict:
    """An exchange document: one group per start time, readings from atco13 at the true instants.

    ``sighted_instead`` {planned HIP: HIP actually sighted}: those readings are made on the
    other star and entered under the planned name (a wrong-star blunder).
    """
    rng = np.random.default_rng(seed)
    rows: list[tuple[int, datetime, str]] = []
    for g, start in enumerate(starts, 1):
        rows += [(h, t, str(g)) for h, t in plan_group(start, truth, n_stars=n_stars, per_star=per_star,
                                                       altitude_deg=altitude_deg, max_mag=max_mag,
                                                       spacing_s=spacing_s)]
    swap = sighted_instead or {}
    hip = np.array([swap.get(r[0], r[0]) for r in rows])
    true_t = [r[1] for r in rows]
    az, el = observed(hip, true_t, truth.latitude_deg, truth.longitude_deg, truth)
    el_read = el + (truth.index_error_arcsec + truth.noise_arcsec * rng.standard_normal(el.size)) * AS2R
    for i, extra in (blunders or {}).items():
        el_read[i] += extra * AS2R
    tau = timedelta(seconds=truth.tau_s)
    sightings = [
        {
            "target": f"HIP {h}",
            "utc": (t + tau).astimezone(UTC).isoformat(timespec="microseconds").replace("+00:00", "Z"),
            "azimuth_deg": float(np.degrees(a)),
            "elevation_deg": float(np.degrees(e)),
            "temperature_c": truth.temperature_c,
            "pressure_hpa": truth.pressure_hpa,
            "relative_humidity": truth.relative_humidity,
            "wavelength_um": truth.wavelength_um,
            "group": g,
        }
        for (h, t, g), a, e in zip(rows, az, el_read, strict=True)
    ]
    doc = {
        "format": "starcal-observations/1",
        "method": "equal_altitude",
        "site": {"latitude_deg": truth.latitude_deg + site_offset_deg[0],
                 "longitude_deg": truth.longitude_deg + site_offset_deg[1],
                 "height_m": truth.height_m, "approximate": True},
        "options": dict(options or {}),
        "sightings": sightings,
    }
    if known:
        doc["known_longitude_deg"] = truth.longitude_deg
        doc["known_latitude_deg"] = truth.latitude_deg
    if eop_override:
        doc["eop"] = {"dut1_s": truth.dut1_s, "xp_arcsec": truth.xp_arcsec, "yp_arcsec": truth.yp_arcsec}
    return doc


def separation_deg(hip_a: int, hip_b: np.ndarray) -> np.ndarray:
    """Angular distance [deg] between catalog positions (erfa.seps, catalog epoch)."""
    cat = default_catalog()
    a, b = _rows([hip_a]), _rows(hip_b)
    return np.degrees(erfa.seps(cat.ra_rad[a], cat.dec_rad[a], cat.ra_rad[b], cat.dec_rad[b]))


def neighbours(hip: int, min_deg: float = 1.0, max_deg: float = 4.0, max_mag: float = 6.0) -> np.ndarray:
    """HIP numbers of catalog stars (Hp ≤ ``max_mag``) between ``min_deg`` and ``max_deg`` of ``hip``."""
    cat = default_catalog()
    cand = cat.hip[(cat.mag <= max_mag) & (cat.hip > 0) & (cat.hip != hip)]
    sep = separation_deg(hip, cand)
    return cand[(sep >= min_deg) & (sep <= max_deg)]


def random_truth(rng: np.random.Generator) -> Truth:
    """A random site, personal delay, index error, noise, EOP and meteo."""
    return Truth(
        latitude_deg=float(rng.uniform(-55.0, 60.0)),
        longitude_deg=float(rng.uniform(-180.0, 180.0)),
        height_m=float(rng.uniform(0.0, 3000.0)),
        tau_s=float(rng.uniform(0.0, 0.3)),
        index_error_arcsec=float(rng.uniform(-20.0, 20.0)),
        noise_arcsec=float(rng.uniform(1.0, 2.0)),
        dut1_s=float(rng.uniform(-0.5, 0.5)),
        xp_arcsec=float(rng.uniform(-0.1, 0.3)),
        yp_arcsec=float(rng.uniform(0.2, 0.5)),
        temperature_c=float(rng.uniform(-15.0, 25.0)),
        pressure_hpa=float(rng.uniform(750.0, 1020.0)),
        relative_humidity=float(rng.uniform(0.1, 0.9)),
    )


@dataclass(frozen=True)
class WrongStar:
    """What :func:`wrong_star_night` hid: the planned star, the one sighted, their sightings."""

    planned_hip: int
    sighted_hip: int
    separation_deg: float
    indices: tuple[int, ...]  # sighting indices in the document


def wrong_star_night(
    seed: int, *, n_stars: int = 12, per_star: int = 10, min_deg: float = 1.0, max_deg: float = 4.0,
) -> tuple[dict, WrongStar, Truth]:
    """A random night (one group) in which one planned star is sighted on a neighbour."""
    rng = np.random.default_rng(seed)
    for _ in range(50):
        truth = random_truth(rng)
        start = datetime(2020, 1, 1, tzinfo=UTC) + timedelta(days=float(rng.uniform(0.0, 2500.0)))
        altitude = float(rng.uniform(30.0, 60.0))
        try:
            plan = plan_group(start, truth, n_stars=n_stars, per_star=per_star, altitude_deg=altitude)
        except RuntimeError:
            continue
        planned = sorted({h for h, _ in plan})
        victim = int(rng.choice(planned))
        near = np.array([h for h in neighbours(victim, min_deg, max_deg) if int(h) not in planned])
        if near.size == 0:
            continue
        sighted = int(rng.choice(near))
        doc = make_document(truth, [start], seed=seed, n_stars=n_stars, per_star=per_star,
                            altitude_deg=altitude, sighted_instead={victim: sighted},
                            site_offset_deg=(float(rng.uniform(-0.5, 0.5)), float(rng.uniform(-0.5, 0.5))))
        idx = tuple(i for i, s in enumerate(doc["sightings"]) if s["target"] == f"HIP {victim}")
        sep = float(separation_deg(victim, np.array([sighted]))[0])
        return doc, WrongStar(victim, sighted, sep, idx), truth
    raise RuntimeError(f"seed {seed}: no night with a neighbour found")


def without(doc: dict, indices) -> dict:
    """``doc`` with the sightings at ``indices`` removed (the solution without that star)."""
    drop = set(indices)
    return {**doc, "sightings": [s for i, s in enumerate(doc["sightings"]) if i not in drop]}


def parse_utc(s: str) -> datetime:
    return datetime.fromisoformat(s.replace("Z", "+00:00"))


def plain_gauss_newton(doc: dict, truth: Truth, group: str | None = None, iterations: int = 8) -> dict:
    """Reference solution: (φ, λ, c) by Gauss–Newton on atco13 with numerical partials.

    Uses the recorded times and each reading as is (refracted model elevation), no rejection.
    ``truth`` supplies only the meteo and EOP, which the document states too.
    """
    rows = [s for s in doc["sightings"] if group is None or s["group"] == group]
    hip = np.array([int(s["target"].split()[1]) for s in rows])
    times = [parse_utc(s["utc"]) for s in rows]
    h_read = np.radians([s["elevation_deg"] for s in rows])
    phi, lam, c = doc["site"]["latitude_deg"], doc["site"]["longitude_deg"], 0.0
    eps_deg = 1e-5
    for _ in range(iterations):
        _, h0 = observed(hip, times, phi, lam, truth)
        _, h_phi = observed(hip, times, phi + eps_deg, lam, truth)
        _, h_lam = observed(hip, times, phi, lam + eps_deg, truth)
        jac = np.column_stack([(h_phi - h0) / eps_deg, (h_lam - h0) / eps_deg, np.ones(h0.size)])
        v = h_read - h0 - c
        dx, *_ = np.linalg.lstsq(jac, v, rcond=None)
        phi, lam, c = phi + dx[0], lam + dx[1], c + dx[2]
    _, h0 = observed(hip, times, phi, lam, truth)
    v = h_read - h0 - c
    m0 = math.sqrt(v @ v / (v.size - 3))
    cov = m0**2 * np.linalg.inv(jac.T @ jac)
    return {
        "latitude_deg": phi,
        "longitude_deg": lam,
        "altitude_term_arcsec": c / AS2R,
        "sigma_longitude_s": math.sqrt(cov[1, 1]) * 240.0,
        "sigma_latitude_arcsec": math.sqrt(cov[0, 0]) * 3600.0,
        "unit_weight_rms_arcsec": m0 / AS2R,
    }


def with_truth(truth: Truth, **changes) -> Truth:
    return replace(truth, **changes)
