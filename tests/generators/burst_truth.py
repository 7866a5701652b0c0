"""Independent truth for frame bursts (arc-length and time-angle nights): pyerfa ``atco13`` per frame.

A phototheodolite reads Polaris and the stars in bursts: ``n_frames`` frames 20 ms apart
(50 Hz), each at its own UTC, with the instrument's index errors (IA, IE) and Gaussian noise
of ``noise_arcsec`` per coordinate per frame. The sequence is P-burst, star-burst, P-burst, …
One star burst reads another star (a catalog neighbour 1°..4° away) under the planned
name; one frame of another star burst is off by ``wild_arcsec`` in elevation.

Truth per pair (each star burst with the preceding Polaris burst): at each burst's mean
instant, d = the arc between the two stars' unrefracted directions (``atco13`` without air)
and K = the arc between the noise-free readings (refracted place + IA, IE) with refraction
removed by ERFA's model; the truth Δ = mean(d − K) over the good bursts. The noise is not in
the truth: what the reduction recovers is checked against it within the noise's own
standard error (and the reduction's formal σ of the mean).
"""

from __future__ import annotations

from dataclasses import dataclass

import erfa
import numpy as np

from .arc_truth import AS, POLARIS_HIP, _stars, arc, iso, observe, unrefract

FRAME_STEP_S = 0.02


@dataclass
class BurstNight:
    doc: dict
    truth_diff_arcsec: np.ndarray  # d − K per good star burst, in time order
    wrong_burst: str  # the label of the burst that read another star
    wrong_frames: list[int]  # its frames' indices in the document
    wrong_hip: int  # the star it read
    wild_frame: int  # the index of the one wild frame
    wild_burst: str
    n_frames: int
    noise_arcsec: float

    @property
    def truth_delta_arcsec(self) -> float:
        return float(np.mean(self.truth_diff_arcsec))

    @property
    def noise_of_mean_arcsec(self) -> float:
        """The standard error the frame noise alone gives Δ: per pair, each end's burst mean
        carries noise/√n along the arc, two ends."""
        per_pair = np.sqrt(2.0) * self.noise_arcsec / np.sqrt(self.n_frames)
        return float(per_pair / np.sqrt(self.truth_diff_arcsec.size))


def make_burst_night(seed: int, *, n_stars: int = 12, n_frames: int = 15, noise_arcsec: float = 0.5,
                     wild_arcsec: float = 30.0, ia_arcsec: float = 240.0, ie_arcsec: float = -25.0
                     ) -> BurstNight:
    rng = np.random.default_rng(seed)
    cat = _stars()
    lat, lon, h = float(rng.uniform(25.0, 50.0)), float(rng.uniform(-180, 180)), float(rng.uniform(0, 2000))
    mjd0 = float(rng.uniform(58000.0, 60200.0))
    eop = (float(rng.uniform(-0.5, 0.5)), float(rng.uniform(-0.2, 0.2)), float(rng.uniform(0.0, 0.5)))
    meteo = (1013.25 * np.exp(-h / 8434.0), 8.0, 0.5, 0.55)
    ip = int(np.flatnonzero(cat.hip == POLARIS_HIP)[0])
    bright = np.flatnonzero((cat.mag < 4.0) & (cat.hip != POLARIS_HIP) & (cat.parallax_mas > 0))
    _, el_c = observe(cat, bright, np.full(bright.size, mjd0), lat, lon, h, eop)
    vis = bright[(el_c > np.radians(20)) & (el_c < np.radians(75))]
    dra = np.degrees(np.mod(cat.ra_rad[vis] - cat.ra_rad[ip], 2 * np.pi))
    chosen: list[int] = []
    for w in np.arange(n_stars) * 360.0 / n_stars + rng.uniform(0, 360.0 / n_stars):
        dist = np.abs((dra - w + 180.0) % 360.0 - 180.0)
        dist[np.isin(vis, chosen)] += 1000.0
        chosen.append(int(vis[int(np.argmin(dist))]))
    # bursts: P S P S ... ; each burst's frames 20 ms apart
    burst_star, burst_t0, labels = [], [], []
    t = 0.0
    for k, s in enumerate(chosen):
        for star, name in ((ip, f"P{k}"), (s, f"S{k}")):
            burst_star.append(star), burst_t0.append(t), labels.append(name)
            t += float(rng.uniform(40.0, 90.0))
    n_b = len(burst_star)
    frame_t = np.array(burst_t0)[:, None] + np.arange(n_frames)[None, :] * FRAME_STEP_S
    idx = np.repeat(burst_star, n_frames)
    mjd = mjd0 + frame_t.ravel() / 86400.0
    # the wrong burst: a neighbour of its planned star, 1..4° away, 15° or more high
    wrong_k = int(rng.integers(1, n_stars - 1))
    planned = chosen[wrong_k]
    sep = np.degrees(erfa.seps(cat.ra_rad[planned], cat.dec_rad[planned], cat.ra_rad, cat.dec_rad))
    near = np.flatnonzero((sep >= 1.0) & (sep <= 4.0) & (cat.parallax_mas > 0) & (cat.mag < 6.5))
    t_wrong = mjd0 + burst_t0[2 * wrong_k + 1] / 86400
    _, el_n = observe(cat, near, np.full(near.size, t_wrong), lat, lon, h, eop)
    near = near[el_n > np.radians(15.0)]
    read_star = idx.copy()
    wrong_b = 2 * wrong_k + 1
    wrong_hip_row = int(rng.choice(near))
    read_star[wrong_b * n_frames:(wrong_b + 1) * n_frames] = wrong_hip_row
    azr, elr = observe(cat, read_star, mjd, lat, lon, h, eop, meteo)
    n = idx.size
    az_read = np.mod(azr + ia_arcsec * AS + rng.normal(0, noise_arcsec, n) * AS / np.cos(elr), 2 * np.pi)
    el_read = elr + ie_arcsec * AS + rng.normal(0, noise_arcsec, n) * AS
    wild_k = (wrong_k + 1 + int(rng.integers(0, n_stars - 2))) % n_stars
    wild_k = wild_k if wild_k != wrong_k else (wrong_k + 1) % n_stars
    wild = (2 * wild_k + 1) * n_frames + int(rng.integers(2, n_frames - 2))
    el_read[wild] += wild_arcsec * AS
    # truth at each burst's mean instant (the planned star: the wrong burst has no pair in truth)
    mid = mjd0 + frame_t.mean(axis=1) / 86400.0
    stars_b = np.array(burst_star)
    az0, el0 = observe(cat, stars_b, mid, lat, lon, h, eop)
    azm, elm = observe(cat, stars_b, mid, lat, lon, h, eop, meteo)
    k_el = unrefract(elm + ie_arcsec * AS, meteo)
    k_az = azm + ia_arcsec * AS
    diffs = []
    for b in range(1, n_b, 2):
        if b == wrong_b:
            continue
        d = arc(az0[b - 1], el0[b - 1], az0[b], el0[b])
        kk = arc(k_az[b - 1], k_el[b - 1], k_az[b], k_el[b])
        diffs.append((d - kk) / AS)
    utc = iso(mjd)
    sightings = [{"target": f"HIP {int(cat.hip[idx[i]])}", "utc": utc[i], "burst": labels[i // n_frames],
                  "azimuth_deg": float(np.degrees(az_read[i])),
                  "elevation_deg": float(np.degrees(el_read[i])),
                  "pressure_hpa": float(meteo[0]), "temperature_c": meteo[1], "relative_humidity": meteo[2],
                  "wavelength_um": meteo[3]} for i in range(n)]
    doc = {"format": "starcal-observations/1", "method": "arc_length",
           "site": {"latitude_deg": lat, "longitude_deg": lon, "height_m": h},
           "options": {"pairing": "preceding"}, "sightings": sightings}
    return BurstNight(doc, np.array(diffs), labels[wrong_b],
                      list(range(wrong_b * n_frames, (wrong_b + 1) * n_frames)), int(cat.hip[wrong_hip_row]),
                      int(wild), labels[2 * wild_k + 1], n_frames, noise_arcsec)


@dataclass
class TimeAngleBursts:
    """A time-angle night read in bursts through a known pointing model."""

    doc: dict
    model: dict[str, float]  # the TPOINT terms the readings went through (arcsec)
    pointing_arcsec: np.ndarray  # (n_bursts, 2): each burst's own pointing error (ΔA cos E, ΔE)
    wild_frame: int | None  # the index of the one wild frame, if any
    wild_burst: str | None
    n_frames: int
    ideal_az_rad: np.ndarray  # per frame: the atco13 observed (refracted) place
    ideal_el_rad: np.ndarray

    def truth_residuals_arcsec(self, frames: list[int]) -> tuple[float, float]:
        """(ΔA cos E, ΔE) of the mean reading of ``frames`` against the mean ideal place
        (unit-vector means; what one reading per burst must give)."""
        rows = [self.doc["sightings"][i] for i in frames]
        ra, re = _unit_mean(np.radians([r["azimuth_deg"] for r in rows]),
                            np.radians([r["elevation_deg"] for r in rows]))
        ia, ie = _unit_mean(self.ideal_az_rad[frames], self.ideal_el_rad[frames])
        return (float((ra - ia + np.pi) % (2 * np.pi) - np.pi) * np.cos(ie) / AS, (re - ie) / AS)


def _unit_mean(az, el):
    v = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)]).mean(axis=1)
    return float(np.arctan2(v[1], v[0])), float(np.arctan2(v[2], np.hypot(v[0], v[1])))


def make_time_angle_bursts(seed: int, model: dict[str, float], *, n_bursts: int = 20, n_frames: int = 15,
                           noise_arcsec: float = 0.5, pointing_arcsec: float = 2.0,
                           wild_arcsec: float | None = None, gap_s: float = 60.0) -> TimeAngleBursts:
    """``n_bursts`` bursts of ``n_frames`` frames (20 ms apart) on distinct bright stars 20°..80°
    high, each frame the star's ``atco13`` observed place at its own UTC read through ``model``
    (:func:`generators.pointing_truth.raw_from_model`), plus the burst's own pointing error
    (Gaussian, ``pointing_arcsec`` per coordinate on the sky, shared by its frames: the
    servo/tracker's settling for that pointing) and Gaussian frame noise ``noise_arcsec``.
    With ``wild_arcsec`` one frame of one burst is that far off in elevation."""
    from starcal.astro.stars import default_catalog

    from .pointing_truth import EOP, METEO, SITE, raw_from_model

    rng = np.random.default_rng(seed)
    cat = default_catalog()
    lat, lon, h = SITE["latitude_deg"], SITE["longitude_deg"], SITE["height_m"]
    mjd0 = 60370.15 + float(rng.uniform(0.0, 0.2))
    bright = np.flatnonzero(cat.mag < 4.0)
    _, el0 = observe(cat, bright, np.full(bright.size, mjd0), lat, lon, h, EOP, METEO)
    up = bright[(np.degrees(el0) > 20) & (np.degrees(el0) < 80)]
    pick = rng.choice(up, size=n_bursts, replace=False)
    frame_t = (np.arange(n_bursts) * gap_s)[:, None] + np.arange(n_frames)[None, :] * FRAME_STEP_S
    idx = np.repeat(pick, n_frames)
    mjd = mjd0 + frame_t.ravel() / 86400.0
    az, el = observe(cat, idx, mjd, lat, lon, h, EOP, METEO)
    raw_az, raw_el = raw_from_model(az, el, model)
    point = rng.normal(0.0, pointing_arcsec, (n_bursts, 2))
    n = idx.size
    raw_az = raw_az + (np.repeat(point[:, 0], n_frames) + rng.normal(0, noise_arcsec, n)) * AS / np.cos(el)
    raw_el = raw_el + (np.repeat(point[:, 1], n_frames) + rng.normal(0, noise_arcsec, n)) * AS
    wild = wild_b = None
    if wild_arcsec is not None:
        b = int(rng.integers(0, n_bursts))
        wild, wild_b = b * n_frames + int(rng.integers(1, n_frames - 1)), f"B{b}"
        raw_el[wild] += wild_arcsec * AS
    utc = iso(mjd)
    doc = {
        "format": "starcal-observations/1", "method": "time_angle", "site": SITE,
        "eop": {"dut1_s": EOP[0], "xp_arcsec": EOP[1], "yp_arcsec": EOP[2]},
        "sightings": [
            {"target": f"HIP {int(cat.hip[idx[i]])}", "utc": utc[i], "burst": f"B{i // n_frames}",
             "azimuth_deg": float(np.degrees(np.mod(raw_az[i], 2 * np.pi))),
             "elevation_deg": float(np.degrees(raw_el[i])),
             "pressure_hpa": METEO[0], "temperature_c": METEO[1], "relative_humidity": METEO[2],
             "wavelength_um": METEO[3]}
            for i in range(n)
        ],
    }
    return TimeAngleBursts(doc, dict(model), point, wild, wild_b, n_frames, az, el)
