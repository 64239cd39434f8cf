"""Mechanics: from a scene to the contact problem at one instant.

* :mod:`~ncopt.mechanics.scene` -- parameters, contacts (vertices and rounded bodies), CasADi
  scenes and scene files;
* :mod:`~ncopt.mechanics.geometry` -- contacts from geometry: a vertex or a rounded body
  (circle, sphere) on a fixed plane, and what is checked at each parameter point;
* :mod:`~ncopt.mechanics.symbolic` -- CasADi helpers the scene modules share;
* :mod:`~ncopt.mechanics.urdf` -- robots from URDF through Pinocchio;
* :mod:`~ncopt.mechanics.reduction` -- the one reduction: Lagrange's equations at an instant ->
  contact space -> the defining mapping (2.3), vectorised over parameter points;
* :mod:`~ncopt.mechanics.contact_problem` -- :class:`ContactProblem`, one instant, and the map
  from a solution back to reactions and accelerations;
* :mod:`~ncopt.mechanics.rigorous` (with :mod:`~ncopt.mechanics.rigorous_ops`,
  :mod:`~ncopt.mechanics.rigorous_reduction`) -- a scene's CasADi graph evaluated exactly
  in rationals or as rigorous balls, and the contact-space reduction on those values.

Data flow: scene -> ContactProblem -> DefiningMapping (:mod:`ncopt.lcp`) -> solvers.
"""
