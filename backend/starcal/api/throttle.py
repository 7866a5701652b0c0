"""Sign-in throttling: exponential back-off per username and per client address.

Each key (a username, a client address) may fail ``free`` times; every further failure
doubles its wait (``base_s``, 2·``base_s``, 4·``base_s`` … up to ``max_s``). A key is
forgotten after ``forget_s`` without failures, and at most ``max_keys`` keys are kept (the
oldest go first), so a flood of made-up names cannot grow memory. A success clears the
username's count (not the client's: one good account must not reset a guessing client).
The state is per process: with several workers each keeps its own.
"""

from __future__ import annotations

import threading
import time
from collections import OrderedDict
from collections.abc import Callable, Iterable
from dataclasses import dataclass


@dataclass
class _Entry:
    failures: int = 0
    blocked_until: float = 0.0
    last_failure: float = 0.0


class Throttle:
    def __init__(self, free: dict[str, int], base_s: float = 1.0, max_s: float = 900.0,
                 forget_s: float = 3600.0, max_keys: int = 100_000,
                 clock: Callable[[], float] = time.monotonic):
        self.free = free  # free failures per kind of key: {"user": 5, "client": 20}
        self.base_s, self.max_s, self.forget_s, self.max_keys = base_s, max_s, forget_s, max_keys
        self.clock = clock
        self._entries: OrderedDict[tuple[str, str], _Entry] = OrderedDict()
        self._lock = threading.Lock()

    def retry_after(self, keys: Iterable[tuple[str, str]]) -> float:
        """Seconds until every key may try again (0 when none is blocked)."""
        now = self.clock()
        with self._lock:
            waits = [e.blocked_until - now for k in keys if (e := self._entries.get(k))]
        return max([0.0, *waits])

    def failed(self, keys: Iterable[tuple[str, str]]) -> None:
        now = self.clock()
        with self._lock:
            self._forget(now)
            for key in keys:
                entry = self._entries.pop(key, None) or _Entry()
                entry.failures += 1
                entry.last_failure = now
                over = entry.failures - self.free.get(key[0], 5)
                if over > 0:
                    entry.blocked_until = now + min(self.base_s * 2 ** min(over - 1, 32), self.max_s)
                self._entries[key] = entry  # newest last
            while len(self._entries) > self.max_keys:
                self._entries.popitem(last=False)

    def succeeded(self, key: tuple[str, str]) -> None:
        with self._lock:
            self._entries.pop(key, None)

    def _forget(self, now: float) -> None:
        while self._entries:
            key, entry = next(iter(self._entries.items()))
            if now - entry.last_failure < self.forget_s:
                break
            del self._entries[key]
