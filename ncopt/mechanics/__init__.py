"""Mechanics: from a scene to the contact problem at one instant.

* :mod:`~ncopt.mechanics.scene` -- parameters, contacts (vertices and rounded bodies), CasADi
  scenes and scene files;
* :mod:`~ncopt.mechanics.urdf` -- robots from URDF through Pinocchio;
* :mod:`~ncopt.mechanics.reduction` -- the one reduction: Lagrange's equations at an instant ->
  contact space -> the defining mapping (2.3), vectorised over parameter points;
* :mod:`~ncopt.mechanics.contact_problem` -- :class:`ContactProblem`, one instant, and the map
  from a solution back to reactions and accelerations.

Data flow: scene -> ContactProblem -> DefiningMapping (:mod:`ncopt.lcp`) -> solvers.
"""
