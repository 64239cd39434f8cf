"""A quiet HiGHS instance, and HiGHS model statuses mapped onto :class:`Status`."""

from __future__ import annotations

import functools
import os
import sys

_BANNER_SHOWN = False


def new_highs():
    """``highspy.Highs()`` with logging off.

    HiGHS prints a copyright banner to the C-level stdout the first time an instance is
    made in a process; it would corrupt ``ncopt solve --json``, so that first
    construction runs with file descriptor 1 pointed at /dev/null.
    """
    global _BANNER_SHOWN
    import highspy

    if _BANNER_SHOWN:
        h = highspy.Highs()
    else:
        try:
            sys.stdout.flush()
            saved = os.dup(1)
        except (OSError, ValueError):  # pragma: no cover - no usable fd 1
            saved = None
        if saved is None:  # pragma: no cover
            h = highspy.Highs()
        else:
            devnull = os.open(os.devnull, os.O_WRONLY)
            try:
                os.dup2(devnull, 1)
                h = highspy.Highs()
            finally:
                os.dup2(saved, 1)
                os.close(saved)
                os.close(devnull)
        _BANNER_SHOWN = True
    h.setOptionValue("output_flag", False)
    return h


def status_kind(model_status) -> str:
    """A HiGHS model status as ``"optimal"``, ``"infeasible"``, ``"limit"`` or
    ``"failed"`` (the map from HiGHS codes onto what the backends decide with)."""
    return _status_kinds().get(model_status, "failed")


@functools.lru_cache(maxsize=1)
def _status_kinds() -> dict:
    # built once: it is read after every LP of a branch and bound
    import highspy

    S = highspy.HighsModelStatus
    return {
        S.kOptimal: "optimal",
        S.kInfeasible: "infeasible",
        S.kTimeLimit: "limit",
        S.kIterationLimit: "limit",
        S.kSolutionLimit: "limit",
        S.kInterrupt: "limit",
        S.kMemoryLimit: "limit",
        S.kObjectiveBound: "limit",
        S.kObjectiveTarget: "limit",
    }


def set_time_limit(h, seconds: float) -> None:
    """Let the next ``h.run()`` take at most ``seconds`` more.

    HiGHS's ``time_limit`` option is measured on the instance's cumulative run clock
    (``getRunTime``), not per run: a limit of "the seconds left" on an instance that has
    already run for a while would stop the next solve at once.
    """
    h.setOptionValue("time_limit", float(h.getRunTime()) + float(seconds))
