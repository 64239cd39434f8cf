"""Time limits that mean the same thing in every method.

A :class:`Deadline` is made once from a validated ``time_limit`` and handed down to
every loop, recursion and exact fallback of a method, which either polls
:meth:`Deadline.expired` (and stops cleanly, reporting ``Status.LIMIT_REACHED``) or
calls :meth:`Deadline.check`, which raises :class:`TimeLimitReached` for the method's
top level to catch.  ``TimeLimitReached`` never escapes a public function.

Code that never polls -- a scene file's module or ``scene()``, which is the user's -- is
bounded by :func:`interrupting`: a timer signal raises :class:`Interrupted` in it.
"""

from __future__ import annotations

import contextlib
import signal
import threading
import time

from ..errors import NcoptError

__all__ = ["Deadline", "TimeLimitReached", "Interrupted", "interrupting"]


class TimeLimitReached(NcoptError):
    """The deadline passed inside a deep computation (caught by the method, which
    reports ``Status.LIMIT_REACHED``; an NcoptError should one ever escape)."""


class Deadline:
    """An absolute point in time (``time.perf_counter``), or none.

    Parameters
    ----------
    time_limit : float or None
        Seconds from now, already validated (:func:`ncopt._common.validate.time_limit`).
    """

    __slots__ = ("at", "time_limit")

    def __init__(self, time_limit: float | None = None):
        self.time_limit = time_limit
        self.at = None if time_limit is None else time.perf_counter() + float(time_limit)

    @classmethod
    def none(cls) -> Deadline:
        return cls(None)

    def expired(self) -> bool:
        return self.at is not None and time.perf_counter() >= self.at

    def check(self) -> None:
        """Raise :class:`TimeLimitReached` once the deadline has passed."""
        if self.at is not None and time.perf_counter() >= self.at:
            raise TimeLimitReached(self.time_limit)

    def remaining(self) -> float | None:
        """Seconds left (never negative), or None without a limit."""
        return None if self.at is None else max(0.0, self.at - time.perf_counter())

    def within(self, seconds: float | None) -> Deadline:
        """The earlier of this deadline and ``seconds`` from now."""
        d = Deadline(seconds)
        if self.at is not None and (d.at is None or self.at < d.at):
            d.at, d.time_limit = self.at, self.time_limit
        return d

    def __bool__(self) -> bool:  # "is there a limit?"
        return self.at is not None

    def __repr__(self) -> str:
        return f"Deadline({self.time_limit!r})"


class Interrupted(BaseException):
    """The deadline passed inside code that does not poll (raised by a timer signal).

    A BaseException, like KeyboardInterrupt, so that no ``except Exception`` of the code
    it interrupts (a scene file's, or ncopt's wrapping of scene errors) swallows it.
    """


@contextlib.contextmanager
def interrupting(deadline: Deadline):
    """Raise :class:`Interrupted` inside the block once ``deadline`` passes.

    Works where signals do: in the main thread on POSIX (``signal.setitimer`` with
    SIGALRM).  The previous SIGALRM handler and timer are restored on exit (a timer
    still running gets what was left of it).  Elsewhere, or without a limit, the block
    runs unbounded; it yields whether it is bounded.
    """
    bounded = (bool(deadline) and hasattr(signal, "setitimer")
               and threading.current_thread() is threading.main_thread())
    if not bounded:
        yield False
        return
    left = deadline.remaining()
    if left <= 0:
        raise Interrupted(deadline.time_limit)

    def alarm(signum, frame):
        raise Interrupted(deadline.time_limit)

    t0 = time.perf_counter()
    previous = signal.signal(signal.SIGALRM, alarm)
    old_delay, old_interval = signal.setitimer(signal.ITIMER_REAL, left)
    try:
        yield True
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        if old_delay > 0:
            signal.setitimer(signal.ITIMER_REAL,
                             max(old_delay - (time.perf_counter() - t0), 1e-6), old_interval)

