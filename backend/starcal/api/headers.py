"""Browser-facing security headers on every answer (ASGI middleware).

The app and review pages load scripts, styles, images and data from this origin only: no
inline script, no other origin, not framed. Inline *styles* are allowed (plotly.js writes
its chart styles at run time, Swagger UI its widgets). ``/docs`` lives under the same
policy: its start-up script is a file (``/docs/init.js``), not inline.
"""

from __future__ import annotations

APP_POLICY = (
    "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; "
    "img-src 'self' data: blob:; font-src 'self' data:; connect-src 'self'; worker-src 'self'; "
    "manifest-src 'self'; object-src 'none'; base-uri 'self'; form-action 'self'; "
    "frame-ancestors 'none'"
)

COMMON = (
    (b"x-content-type-options", b"nosniff"),
    (b"referrer-policy", b"no-referrer"),
    (b"x-frame-options", b"DENY"),
)


class SecurityHeaders:
    def __init__(self, app):
        self.app = app

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        async def with_headers(message):
            if message["type"] == "http.response.start":
                headers = [(k, v) for k, v in message.get("headers", ())
                           if k.lower() not in _OURS]
                headers.extend(COMMON)
                headers.append((b"content-security-policy", _POLICY))
                message = {**message, "headers": headers}
            await send(message)

        await self.app(scope, receive, with_headers)


_POLICY = APP_POLICY.encode()
_OURS = frozenset({b"content-security-policy", *(k for k, _ in COMMON)})


def security_headers() -> list[tuple[bytes, bytes]]:
    """The headers :class:`SecurityHeaders` adds, for an answer written outside it (the
    last-resort 500 of :class:`starcal.api.request_id.RequestId`, the outermost middleware)."""
    return [*COMMON, (b"content-security-policy", _POLICY)]
