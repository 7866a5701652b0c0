"""How registered names (sites, base points) are compared: Unicode NFKC, runs of white space
as one space, no white space at the ends. "Site\\u00a0A" (a no-break space), "Site  A" and
"Ｓｉｔｅ A" (full-width letters) all name the site "Site A"."""

from __future__ import annotations

import unicodedata


def registry_name(name: str) -> str:
    """The form a name is stored and compared in."""
    return " ".join(unicodedata.normalize("NFKC", name).split())
