"""Typed reduction reports (pydantic v2), one model per method, and their published JSON schema
``starcal-report/1``. Pure: no db, services or api import. The reducers in the core keep
returning dicts; :mod:`starcal.services.reports` validates them into these models."""

from .arc_length import ArcLengthReport
from .common import REPORT_FORMAT, Check, Provenance, ReportBase
from .equal_altitude import EqualAltitudeReport
from .time_angle import TimeAngleReport

__all__ = ["REPORT_FORMAT", "ArcLengthReport", "Check", "EqualAltitudeReport", "Provenance",
           "ReportBase", "TimeAngleReport"]
