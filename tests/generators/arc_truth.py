"""Independent truth for the arc-length and time-angle methods: pyerfa ``atco13`` directly.

Nothing here goes through StarCal's astropy route: star astrometry is taken as data from
the Hipparcos-2 rows, moved to J2000.0 with ``erfa.pmsafe`` and then ``erfa.atco13`` gives
each (star, instant) its topocentric direction, once without air (``phpa = 0``: unrefracted,
diurnal aberration included) and once with the reading's own meteo (refracted). The
instrument then reads that observed direction with index errors (IA, IE), collimation on
face left / face right, and Gaussian noise. The generator's own EOP values (UT1−UTC, polar
motion) are random and are *not* given to StarCal: compensated arcs must not care.

Truth: d = the arc between the two stars' unrefracted directions at their own instants,
K = the arc between the two readings with refraction removed from each reading by ERFA's
model (ΔZ = A tan Z + B tan³ Z, ``erfa.refco``, evaluated on the reading); truth
Δ = mean(d − K) and σ = std(d − K, ddof=1) over the paper's pairing (each star with the
preceding Polaris).
"""

from __future__ import annotations

import copy
import math
import warnings
from dataclasses import dataclass, field

import erfa
import numpy as np
from starcal.astro.stars import default_catalog

AS = math.pi / (180 * 3600)
POLARIS_HIP = 11767
_HIP_EPOCH_TT = 2448349.0625  # J1991.25
_J2000 = 2451545.0


@dataclass
class Blunder:
    """The night with one sighting of another star entered under the planned name."""

    doc: dict
    index: int  # that sighting's index in the document
    hip: int  # the star actually read
    planned_hip: int
    sep_deg: float  # its distance from the planned star


@dataclass
class Night:
    doc: dict
    latitude_deg: float
    longitude_deg: float
    height_m: float
    truth_diff_arcsec: np.ndarray  # d − K per pair (paper pairing), in time order
    star_dra_deg: np.ndarray  # α_star − α_Polaris per pair (ICRS), degrees in [0, 360)
    star_dt_s: np.ndarray
    ia_arcsec: float
    ie_arcsec: float
    true_az_rad: np.ndarray = field(repr=False, default=None)  # per sighting, observed (refracted)
    true_el_rad: np.ndarray = field(repr=False, default=None)
    blunders: dict[str, Blunder] = field(default_factory=dict)  # by kind: "star", "polaris"

    @property
    def truth_delta_arcsec(self) -> float:
        return float(np.mean(self.truth_diff_arcsec))

    @property
    def truth_sigma_arcsec(self) -> float:
        return float(np.std(self.truth_diff_arcsec, ddof=1))


def _stars():
    cat = default_catalog()
    return cat


def _icrs_j2000(cat, idx):
    """Hipparcos rows → ICRS at J2000.0 with proper motion per year (erfa.pmsafe)."""
    ra, dec = cat.ra_rad[idx], cat.dec_rad[idx]
    mas = AS / 1000.0
    pmr = cat.pmra_cosdec_masyr[idx] * mas / np.cos(dec)
    pmd = cat.pmdec_masyr[idx] * mas
    px = np.maximum(cat.parallax_mas[idx], 1e-3) / 1000.0
    rv = np.nan_to_num(cat.rv_kms[idx])
    with warnings.catch_warnings():  # "distance overridden" for the farthest stars: harmless
        warnings.simplefilter("ignore", erfa.ErfaWarning)
        ra2, dec2, pmr2, pmd2, px2, rv2 = erfa.pmsafe(ra, dec, pmr, pmd, px, rv,
                                                      _HIP_EPOCH_TT, 0.0, _J2000, 0.0)
    return ra2, dec2, pmr2, pmd2, px2, rv2


def observe(cat, idx, mjd_utc, lat, lon, h, eop, meteo=None):
    """atco13 for stars ``idx`` at instants ``mjd_utc`` (arrays); (az, el) in radians."""
    rc, dc, pr, pd, px, rv = _icrs_j2000(cat, idx)
    day = np.floor(mjd_utc)
    if meteo is None:
        phpa, tc, rh, wl = 0.0, 0.0, 0.0, 0.55
    else:
        phpa, tc, rh, wl = meteo
    aob, zob, *_ = erfa.atco13(rc, dc, pr, pd, px, rv, 2400000.5 + day, mjd_utc - day, eop[0],
                               np.radians(lon), np.radians(lat), h, eop[1] * AS, eop[2] * AS,
                               phpa, tc, rh, wl)
    return np.mod(aob, 2 * np.pi), np.pi / 2 - zob


def unrefract(el_read, meteo):
    """ERFA's refraction model applied to the reading (atoiq form)."""
    refa, refb = erfa.refco(*meteo)
    tz = np.cos(el_read) / np.maximum(np.sin(el_read), 0.05)
    return el_read - (refa + refb * tz * tz) * tz


def arc(az1, el1, az2, el2):
    """Arc via erfa.seps (separation of two spherical directions)."""
    return erfa.seps(az1, el1, az2, el2)


def iso(mjd_utc):
    day = np.floor(mjd_utc)
    iy, im, idd, ihmsf = erfa.d2dtf("UTC", 6, 2400000.5 + day, mjd_utc - day)
    out = []
    for y, m, d, (hh, mm, ss, f) in zip(iy, im, idd, ihmsf, strict=True):
        out.append(f"{y:04d}-{m:02d}-{d:02d}T{hh:02d}:{mm:02d}:{ss:02d}.{f:06d}Z")
    return out


def make_night(
    seed: int,
    *,
    n_pairs: int = 12,
    ia_arcsec: float | None = None,
    ie_arcsec: float | None = None,
    noise_arcsec: float = 1.0,
    gap_s: tuple[float, float] = (30.0, 180.0),
    site_error_deg: float = 0.5,
    give_site: bool = True,
    dra_deg: list[float] | None = None,
    faces: bool = False,
    collimation_arcsec: float = 0.0,
    method: str = "arc_length",
    options: dict | None = None,
    give_eop: bool = False,
    latitude_deg: float | None = None,
    min_dec_deg: float = -90.0,
    blunders: tuple[str, ...] = (),
    blunder_sep_deg: tuple[float, float] = (1.0, 4.0),
    blunder_hip: dict[str, int] | None = None,
) -> Night:
    """A random night: site, date, EOP, instrument errors, Polaris → star → Polaris … readings.

    Stars are chosen at every hour-angle difference from Polaris (``n_pairs`` bins over
    360°, or the given ``dra_deg``), 15°..80° high; Polaris–star gaps uniform in ``gap_s``.
    With ``faces`` each target is read face left then face right (convention of
    starcal.reductions.faces: R azimuth = circle reading ≈ L + 180°, R elevation reduced);
    the truth pairs then use the face-left star readings only. ``give_eop`` writes the
    generator's EOP into the document (the time-angle method needs them; arcs do not).
    ``latitude_deg`` and ``min_dec_deg`` (circumpolar stars) make long nights possible.

    ``blunders`` ("star", "polaris"): for each kind, a copy of the night in which one random
    star (Polaris) sighting reads a catalog neighbour ``blunder_sep_deg`` from the planned star
    (at least 10° high), with the same instrument errors and noise, entered under the planned
    name (``Night.blunders``); ``Night.doc`` stays the night done right. ``blunder_hip``
    ({kind: HIP}) picks the star read instead (e.g. δ UMi for Polaris).
    """
    rng = np.random.default_rng(seed)
    cat = _stars()
    lat = float(rng.uniform(12.0, 62.0))
    lat = lat if latitude_deg is None else latitude_deg
    lon = float(rng.uniform(-180.0, 180.0))
    h = float(rng.uniform(0.0, 3000.0))
    mjd0 = float(rng.uniform(57400.0, 60300.0))  # 2016 .. 2023: inside the bundled IERS table
    eop = (float(rng.uniform(-0.6, 0.6)), float(rng.uniform(-0.3, 0.3)), float(rng.uniform(-0.3, 0.6)))
    ia, ie = float(rng.uniform(-600, 600)), float(rng.uniform(-60, 60))  # drawn always: same night
    ia = ia if ia_arcsec is None else ia_arcsec
    ie = ie if ie_arcsec is None else ie_arcsec

    bright = np.flatnonzero((cat.mag < 4.5) & (cat.hip != POLARIS_HIP) & (cat.parallax_mas > 0)
                            & (cat.dec_rad > np.radians(min_dec_deg)))
    ip = int(np.flatnonzero(cat.hip == POLARIS_HIP)[0])
    # pick stars by ΔRA bin, visible (15..80°) at the night's start
    az_c, el_c = observe(cat, bright, np.full(bright.size, mjd0), lat, lon, h, eop)
    vis = bright[(el_c > np.radians(18)) & (el_c < np.radians(78))]
    dra_all = np.degrees(np.mod(cat.ra_rad[vis] - cat.ra_rad[ip], 2 * np.pi))
    wanted = (np.arange(n_pairs) * 360.0 / n_pairs + rng.uniform(0, 360.0 / n_pairs)) \
        if dra_deg is None else np.asarray(dra_deg, float)
    chosen = []
    for w in wanted:
        dist = np.abs((dra_all - w + 180.0) % 360.0 - 180.0)
        dist[np.isin(vis, chosen)] += 1000.0  # prefer distinct stars
        chosen.append(int(vis[int(np.argmin(dist))]))
    rng.shuffle(chosen)

    # the sequence: P [S] P [S] ... (each reading twice, L then R, with faces)
    targets, mjd, is_star, gaps = [], [], [], []
    t = mjd0
    reads = ("L", "R") if faces else ("L",)
    face = []
    for s in chosen:
        for f in reads:
            targets.append(ip), mjd.append(t), is_star.append(False), face.append(f)
            t += 12.0 / 86400
        gap = float(rng.uniform(*gap_s))
        gaps.append(gap)
        t += (gap - 12.0 * len(reads)) / 86400
        for f in reads:
            targets.append(s), mjd.append(t), is_star.append(True), face.append(f)
            t += 12.0 / 86400
        t += float(rng.uniform(20, 60)) / 86400
    idx = np.array(targets)
    mjd = np.array(mjd)
    is_star = np.array(is_star)
    n = idx.size
    meteo = (h_pressure(h) + rng.uniform(-8, 8, n), rng.uniform(-10, 25, n) * np.ones(n),
             rng.uniform(0.2, 0.9, n), np.full(n, 0.55))
    az0, el0 = observe(cat, idx, mjd, lat, lon, h, eop)  # unrefracted (true)
    azr, elr = observe(cat, idx, mjd, lat, lon, h, eop, meteo)  # observed (refracted)
    is_r = np.array([f == "R" for f in face])
    c = collimation_arcsec * AS / np.cos(elr) * np.where(is_r, -1.0, 1.0)
    az_read = azr + ia * AS + c + rng.normal(0, noise_arcsec, n) * AS / np.cos(elr) + np.where(is_r, np.pi, 0)
    el_read = elr + ie * AS * np.where(is_r, -1.0, 1.0) + rng.normal(0, noise_arcsec, n) * AS
    az_read = np.mod(az_read, 2 * np.pi)

    # truth over the paper's pairing (each star with the preceding Polaris), single readings
    k_el = unrefract(el_read, meteo)
    k_az = az_read - np.where(is_r, np.pi, 0)
    diffs, dras, dts = [], [], []
    last_p = None
    for i in range(n):
        if not is_star[i]:
            last_p = i
            continue
        if faces and face[i] == "R":
            continue
        d = arc(az0[last_p], el0[last_p], az0[i], el0[i])
        k = arc(k_az[last_p], k_el[last_p], k_az[i], k_el[i])
        diffs.append((d - k) / AS)
        dras.append(np.degrees(np.mod(cat.ra_rad[idx[i]] - cat.ra_rad[ip], 2 * np.pi)))
        dts.append((mjd[i] - mjd[last_p]) * 86400)

    site = None
    if give_site:
        site = {"latitude_deg": lat + float(rng.uniform(-site_error_deg, site_error_deg)),
                "longitude_deg": lon + float(rng.uniform(-site_error_deg, site_error_deg)),
                "height_m": max(0.0, h + float(rng.uniform(-100, 100))),
                "approximate": site_error_deg > 0}
    wrong = {}
    first_face = np.array([f == "L" for f in face])  # with faces: the wrong star on both faces
    for kind in blunders:
        slot, j, sep = _neighbour(cat, idx, mjd, is_star & first_face, kind, blunder_sep_deg, seed,
                                  (lat, lon, h, eop), (blunder_hip or {}).get(kind), ~is_star & first_face)
        slots = np.array([slot, slot + 1] if faces else [slot])
        m = tuple(x[slots] for x in meteo)
        a1, e1 = observe(cat, np.full(slots.size, j), mjd[slots], lat, lon, h, eop, m)
        wrong[kind] = (slots, j, sep, a1 + az_read[slots] - azr[slots], e1 + el_read[slots] - elr[slots])
    utc = iso(mjd)
    sightings = []
    for i in range(n):
        row = {
            "target": f"HIP {int(cat.hip[idx[i]])}",
            "utc": utc[i],
            "azimuth_deg": float(np.degrees(az_read[i])),
            "elevation_deg": float(np.degrees(el_read[i])),
            "temperature_c": float(meteo[1][i]),
            "pressure_hpa": float(meteo[0][i]),
            "relative_humidity": float(meteo[2][i]),
            "wavelength_um": 0.55,
        }
        if faces:
            row["face"] = face[i]
        sightings.append(row)
    doc = {"format": "starcal-observations/1", "method": method, "options": dict(options or {}),
           "sightings": sightings}
    if site is not None:
        doc["site"] = site
    if give_eop:
        doc["eop"] = {"dut1_s": eop[0], "xp_arcsec": eop[1], "yp_arcsec": eop[2]}
    out = {}
    for kind, (slots, j, sep, az_w, el_w) in wrong.items():
        bad = copy.deepcopy(doc)
        for slot, a_w, e_w in zip(slots, az_w, el_w, strict=True):
            bad["sightings"][slot]["azimuth_deg"] = float(np.degrees(a_w) % 360.0)
            bad["sightings"][slot]["elevation_deg"] = float(np.degrees(e_w))
        out[kind] = Blunder(bad, int(slots[0]), int(cat.hip[j]), int(cat.hip[idx[slots[0]]]), sep)
    return Night(doc, lat, lon, h, np.array(diffs), np.array(dras), np.array(dts), ia, ie, azr, elr, out)


def _neighbour(cat, idx, mjd, star_slots, kind, sep_deg, seed, where, hip, polaris_slots):
    """(sighting, catalog row read instead, separation°): a random sighting of ``kind`` and a
    random neighbour of its planned star ``sep_deg`` away, at least 10° high at that instant."""
    rng = np.random.default_rng([seed, 7919, len(kind)])  # own stream: the clean night is unchanged
    slots = np.flatnonzero(star_slots if kind == "star" else polaris_slots)
    for slot in rng.permutation(slots):
        p = idx[slot]
        sep = np.degrees(erfa.seps(cat.ra_rad[p], cat.dec_rad[p], cat.ra_rad, cat.dec_rad))
        near = np.flatnonzero((sep >= sep_deg[0]) & (sep <= sep_deg[1]) & (cat.parallax_mas > 0)
                              if hip is None else cat.hip == hip)
        if near.size:
            _, el = observe(cat, near, np.full(near.size, mjd[slot]), *where)
            near = near[el > np.radians(10.0)]
        if near.size:
            j = int(rng.choice(near))
            return int(slot), j, float(sep[j])
    raise ValueError(f"no neighbour {sep_deg[0]}..{sep_deg[1]}° from any {kind} sighting")


def h_pressure(height_m: float) -> float:
    """ISA pressure at a height (hPa), written out here so the generator stands alone."""
    return 1013.25 * ((288.15 - 0.0065 * height_m) / 288.15) ** 5.255877
