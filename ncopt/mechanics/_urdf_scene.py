"""Rebuilds a scene made by :meth:`ncopt.Scene.from_urdf` from plain options.

A URDF scene's ``source`` names this file and the options below, so that a worker
process (a sweep with an executor) can load the same scene with
:func:`ncopt.load_scene`: CasADi functions do not pickle, plain options do.
"""

import ncopt


def scene(urdf, contacts, q, v, floating_base=True, torques=None, gravity=9.81, name=None,
          description=""):
    def frame_contact(c):
        mu = c.get("mu", 0.5)
        if isinstance(mu, dict):  # a friction law, as its plain options
            c = {**c, "mu": ncopt.FrictionLaw.piecewise_linear(**mu)}
        return ncopt.FrameContact(**c)

    return ncopt.Scene.from_urdf(
        urdf, contacts=[frame_contact(c) for c in contacts], q=q, v=v,
        floating_base=floating_base, torques=torques, gravity=gravity, name=name,
        description=description)
