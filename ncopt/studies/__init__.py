"""Studies over many problems: parameter sweeps with checkpoints
(:mod:`~ncopt.studies.sweeps`), the work-precision study (:mod:`~ncopt.studies.bench`), figures
(:mod:`~ncopt.studies.plot`) and the report of ``ncopt analyze`` (:mod:`~ncopt.studies.report`).
"""
