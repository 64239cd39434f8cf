"""Analyses of a problem beyond its solutions.

* :mod:`~ncopt.analysis.certificates` -- :func:`ncopt.certify`: the criterion (the paper's
  Proposition 1, or one solution for every applied force) with checkable evidence;
* :mod:`~ncopt.analysis.cones` -- complementary cones and their arrangement (count bounds);
* :mod:`~ncopt.analysis.singularities` -- :func:`ncopt.classify`: fold, cusp, double fold,
  the paper's cases a-h;
* :mod:`~ncopt.analysis.adversary` -- :func:`ncopt.adversarial_loads`: the worst loads.
"""
