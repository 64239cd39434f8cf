"""Private infrastructure shared by every layer: input validation, time limits, the strict-JSON
convention of ``as_dict()``, read-only mappings that pickle, a quiet HiGHS instance.

Nothing here knows about mechanics, LCPs or solvers; every other subpackage may import it.
"""
