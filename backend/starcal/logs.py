"""Logging for the server and the command line: text for people or one JSON object a line.

``STARCAL_LOG_FORMAT`` = ``text`` (default) or ``json``; ``STARCAL_LOG_LEVEL`` = ``info``
(default), ``debug``, ``warning`` or ``error``. Records go to stderr. Every record carries
``request_id``: the id of the HTTP request being served (set by
:class:`starcal.api.request_id.RequestId` in :data:`request_id`), or ``-`` outside one.
StarCal's own loggers (``starcal.*``) and uvicorn's log at the chosen level; other
libraries at WARNING.
"""

from __future__ import annotations

import contextvars
import json
import logging
import sys
from datetime import UTC, datetime

from .errors import InputError

#: the id of the request being served in this context ('-' outside a request)
request_id: contextvars.ContextVar[str] = contextvars.ContextVar("starcal_request_id", default="-")

FORMATS = ("text", "json")
LEVELS = {"debug": logging.DEBUG, "info": logging.INFO, "warning": logging.WARNING, "error": logging.ERROR}
#: loggers that log at the chosen level (the rest of the world stays at WARNING)
OWN_LOGGERS = ("starcal", "uvicorn", "uvicorn.error", "uvicorn.access")
_HANDLER_NAME = "starcal"


class RequestIdFilter(logging.Filter):
    """Put the current request id on every record (``%(request_id)s``, the JSON field)."""

    def filter(self, record: logging.LogRecord) -> bool:
        record.request_id = request_id.get()
        return True


class JsonFormatter(logging.Formatter):
    """One JSON object per record: time (UTC), level, logger, message, request_id, and the
    traceback as ``exc_info`` text when there is one."""

    def format(self, record: logging.LogRecord) -> str:
        out = {
            "time": datetime.fromtimestamp(record.created, UTC).isoformat(timespec="milliseconds")
            .replace("+00:00", "Z"),
            "level": record.levelname.lower(),
            "logger": record.name,
            "message": record.getMessage(),
            "request_id": getattr(record, "request_id", request_id.get()),
        }
        if record.exc_info:
            out["exc_info"] = self.formatException(record.exc_info)
        if record.stack_info:
            out["stack_info"] = self.formatStack(record.stack_info)
        return json.dumps(out, ensure_ascii=False, default=str)


TEXT_FORMAT = "%(asctime)s %(levelname)-7s %(name)s [%(request_id)s] %(message)s"


def configure_logging(log_format: str = "text", level: str = "info", stream=None) -> logging.Handler:
    """Install StarCal's handler on the root logger (replacing an earlier one: idempotent)."""
    fmt = (log_format or "text").strip().lower()
    if fmt not in FORMATS:
        raise InputError.of("config.log_format",
                            "STARCAL_LOG_FORMAT",
                            log_format=log_format,
                            formats=', '.join(FORMATS))
    lvl = (level or "info").strip().lower()
    if lvl not in LEVELS:
        raise InputError.of("config.log_level", "STARCAL_LOG_LEVEL", level=level, levels=', '.join(LEVELS))
    handler = logging.StreamHandler(stream or sys.stderr)
    handler.set_name(_HANDLER_NAME)
    handler.addFilter(RequestIdFilter())
    handler.setFormatter(JsonFormatter() if fmt == "json" else logging.Formatter(TEXT_FORMAT))
    root = logging.getLogger()
    for old in [h for h in root.handlers if h.get_name() == _HANDLER_NAME]:
        root.removeHandler(old)
    root.addHandler(handler)
    root.setLevel(logging.WARNING)
    for name in OWN_LOGGERS:
        logger = logging.getLogger(name)
        logger.setLevel(LEVELS[lvl])
        logger.disabled = False  # a logging.config.fileConfig elsewhere may have disabled it
        if name.startswith("uvicorn"):
            logger.handlers.clear()  # uvicorn's own handlers would print each record twice
            logger.propagate = True
    return handler
