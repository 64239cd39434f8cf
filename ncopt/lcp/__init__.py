"""The linear complementarity layer: what every solver works on.

* :mod:`~ncopt.lcp.data` -- :class:`LCP` (``w = M z + q``) and :class:`DefiningMapping` (the
  paper's (2.3), ``A1 x - A2 y = B``), frozen and validated;
* :mod:`~ncopt.lcp.exact`, :mod:`~ncopt.lcp.exact_lp` -- exact rational arithmetic and an exact
  simplex method;
* :mod:`~ncopt.lcp.balls` -- exact rationals and rigorous balls (Arb): decisions of signs,
  float views, exact / ball linear algebra, precision raised until accurate;
* :mod:`~ncopt.lcp.arithmetic` -- number types (floats, exact rationals, balls) behind one
  interface, for algorithms written once (the reduction, the physics map);
* :mod:`~ncopt.lcp.siconos` -- strict readers of the Siconos test files;
* :mod:`~ncopt.lcp.view` -- :func:`as_problem`, the one view every algorithm asks what it is
  dealing with, and its protocol (``problem_view()``): criterion, load space, physics.

This layer knows nothing of scenes or mechanics (:mod:`ncopt.mechanics` builds on it).
"""
