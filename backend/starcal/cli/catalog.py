"""``starcal catalog``: look stars up, and check catalog files before importing them."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any


def register(sub) -> None:
    p = sub.add_parser("catalog", help="star lookup and catalog files")
    c_sub = p.add_subparsers(dest="catalog_command", required=True)
    find = c_sub.add_parser("find", help="resolve a star name ('Polaris', 'α UMi', '勾陈一', 'HIP 11767')")
    find.add_argument("name")
    find.add_argument("--json", action="store_true")
    find.set_defaults(func=run_find)
    check = c_sub.add_parser("check", help="parse a CSV or OS-BSC catalog file and report what it holds")
    check.add_argument("file", type=Path)
    check.add_argument("--format", choices=("csv", "os-bsc"), required=True)
    check.add_argument("--json", action="store_true")
    check.set_defaults(func=run_check)
    fmt = c_sub.add_parser("csv-format", help="print the documented catalog CSV format")
    fmt.set_defaults(func=run_format)


def run_find(args: argparse.Namespace) -> int:
    import numpy as np

    from ..astro.names import names_table, resolve_hip
    from ..astro.stars import star_by_hip
    from . import emit
    from .text import dms, hms

    hip = resolve_hip(args.name, "name")
    star = star_by_hip(hip)
    entry = names_table().get(hip)
    out: dict[str, Any] = {
        "hip": hip,
        "names": entry.aliases() if entry else [],
        "in_catalog": star is not None,
    }
    if star is not None:
        out.update(ra_deg=float(np.degrees(star.ra_rad[0])), dec_deg=float(np.degrees(star.dec_rad[0])),
                   mag=float(star.mag[0]), epoch_jd_tt=float(star.epoch_jd_tt[0]))
    text = f"HIP {hip}: {', '.join(out['names']) or '(no names)'}"
    if star is not None:
        epoch = _julian_year(out["epoch_jd_tt"])
        text += (f"\n  RA {hms(out['ra_deg'])}  Dec {dms(out['dec_deg'])}  (ICRS, epoch J{epoch})"
                 f"\n  magnitude {out['mag']:.2f}")
    else:
        text += "\n  not in the default catalog (fainter than STARCAL_CATALOG_MAX_MAG?)"
    emit(out, args.json, text)
    return 0


def _julian_year(jd_tt: float) -> str:
    return f"{2000.0 + (jd_tt - 2451545.0) / 365.25:.2f}"


def run_check(args: argparse.Namespace) -> int:
    from ..astro.catalog import read_csv, read_os_bsc
    from ..errors import InputError
    from . import emit

    if not args.file.is_file():
        raise InputError(f"no such file: {args.file}", "FILE")
    text = args.file.read_text(encoding="utf-8")
    cat = read_csv(text, args.file.stem) if args.format == "csv" else read_os_bsc(text, args.file.stem)[0]
    out = {"name": cat.name, "n_stars": len(cat), "description": cat.description}
    emit(out, args.json, f"{args.file}: {len(cat)} stars ({cat.description})")
    return 0


def run_format(args: argparse.Namespace) -> int:
    from ..astro.catalog import CSV_FORMAT_DOC

    print(CSV_FORMAT_DOC)
    return 0
