"""Analyses of a problem beyond its solutions.

* :mod:`~ncopt.analysis.certificates` -- :func:`ncopt.certify`: the criterion (the paper's
  Proposition 1, or one solution for every applied force) with checkable evidence;
* :mod:`~ncopt.analysis.hyperplanes` -- the one arrangement engine: the open cells of a
  central hyperplane arrangement in any dimension, bounded and with a deadline (used by
  the cones' facets and by the physical criterion's mode cones);
* :mod:`~ncopt.analysis.cones` -- complementary cones and their arrangement;
* :mod:`~ncopt.analysis.singularities` -- :func:`ncopt.classify`: fold, cusp, double fold,
  the paper's cases a-h (:mod:`~ncopt.analysis.sectors` for k <= 2,
  :mod:`~ncopt.analysis.count_bounds` when the cells are out of reach);
* :mod:`~ncopt.analysis.adversary` -- :func:`ncopt.adversarial_loads`: the worst loads.

Every entry point asks the problem view for its criterion (``view.criterion``); under
``Criterion.PHYSICAL`` (sticking contacts) classify and adversarial_loads take the
physical strategy's counts (:mod:`~ncopt.analysis.certificates.physical`) and build their
own results from them.
"""
