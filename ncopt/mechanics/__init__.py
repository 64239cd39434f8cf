"""Mechanics: from a scene to the contact problem at one instant.

* :mod:`~ncopt.mechanics.parameters` -- named scalar parameters (CasADi symbols, defaults,
  domains, which of them are loads);
* :mod:`~ncopt.mechanics.contacts` -- a contact: a vertex or a rounded body on a fixed plane
  (:meth:`Contact.at`), or a gap and a tangent by hand;
* :mod:`~ncopt.mechanics.friction` -- friction laws: Coulomb's, and friction forces
  piecewise linear in the normal load (:class:`FrictionLaw`);
* :mod:`~ncopt.mechanics.geometry` -- contacts from geometry: a vertex or a rounded body
  (circle, sphere) on a fixed plane, and what is checked at each parameter point;
* :mod:`~ncopt.mechanics.symbolic` -- CasADi helpers the scene modules share;
* :mod:`~ncopt.mechanics.scene` -- :class:`Scene`: Lagrangian mechanics written once,
  symbolically (or a contact-space scene, or a robot), evaluated at parameter points;
* :mod:`~ncopt.mechanics.scene_files` -- scene files (:func:`load_scene`), Python modules
  run as trusted code;
* :mod:`~ncopt.mechanics.urdf` -- robots from URDF through Pinocchio: the mechanics at an
  instant, which :meth:`Scene.from_urdf` assembles;
* :mod:`~ncopt.mechanics.reduction` -- the one reduction: Lagrange's equations at an instant ->
  contact space -> the defining mapping (2.3), vectorised over parameter points, in floats,
  exact rationals or balls;
* :mod:`~ncopt.mechanics.contact_problem` -- :class:`ContactProblem`, one instant, its
  mapping (2.3) with exact data, and its problem view;
* :mod:`~ncopt.mechanics.physics` -- the one physics map: a solution (x, y) of (2.3) ->
  reactions, accelerations and modes, in any number type;
* :mod:`~ncopt.mechanics.loads` -- the physical load space: the loads of (2.3) that applied
  forces produce;
* :mod:`~ncopt.mechanics.rigorous` (with :mod:`~ncopt.mechanics.rigorous_ops`,
  :mod:`~ncopt.mechanics.rigorous_reduction`) -- a scene's CasADi graph evaluated exactly
  in rationals or as rigorous balls, and the contact-space reduction on those values.

Data flow: scene -> ContactProblem -> DefiningMapping (:mod:`ncopt.lcp`) -> solvers.
"""

from .contact_problem import KINDS, MODES, ContactProblem
from .contacts import Contact
from .friction import FrictionLaw
from .parameters import Parameters
from .scene import Scene
from .scene_files import load_scene, scene_options
from .urdf import FrameContact

__all__ = ["Parameters", "Contact", "FrictionLaw",
           "Scene", "ContactProblem", "FrameContact", "load_scene",
           "scene_options", "KINDS", "MODES"]
