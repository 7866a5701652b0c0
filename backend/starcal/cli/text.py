"""Numbers for people: what the text (non ``--json``) output of every command uses.

JSON output keeps full precision; text rounds to what the measurement supports, so a
limit check reads ``0.0254 <= 0.06 s`` and not ``0.025389999999999996 <= 0.06 s``.
"""

from __future__ import annotations

import math

#: decimals shown per unit (a hundredth of an arcsecond, a ten-thousandth of a second, ...)
DECIMALS = {"″": 2, "\"": 2, "arcsec": 2, "s": 4, "°": 7, "deg": 7, "m": 2, "months": 1, "days": 1,
            "%": 1, "h": 2, "min": 1}


def num(value, unit: str = "", signed: bool = False) -> str:
    """``value`` rounded for its unit (6 significant digits without one); text passes through."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return "" if value is None else str(value)
    if isinstance(value, int):
        text = f"{value:+d}" if signed else str(value)
    elif not math.isfinite(value):
        text = str(value)
    elif unit in DECIMALS:
        text = f"{value:+.{DECIMALS[unit]}f}" if signed else f"{value:.{DECIMALS[unit]}f}"
    else:
        text = f"{value:+.6g}" if signed else f"{value:.6g}"
    if not unit:
        return text
    return f"{text}{unit}" if unit in ("″", "\"", "°", "%") else f"{text} {unit}"


def hms(deg: float, decimals: int = 2) -> str:
    """Right ascension 37.946143° → ``02h31m47.07s``."""
    total = round((deg % 360.0) / 15.0 * 3600.0, decimals) % 86400.0
    h, rest = divmod(total, 3600.0)
    m, s = divmod(rest, 60.0)
    return f"{int(h):02d}h{int(m):02d}m{s:0{3 + decimals}.{decimals}f}s"


def dms(deg: float, decimals: int = 1) -> str:
    """Declination 89.264138° → ``+89°15′50.9″``."""
    sign = "-" if deg < 0 else "+"
    total = round(abs(deg) * 3600.0, decimals)
    d, rest = divmod(total, 3600.0)
    m, s = divmod(rest, 60.0)
    return f"{sign}{int(d):02d}°{int(m):02d}′{s:0{3 + decimals}.{decimals}f}″"
