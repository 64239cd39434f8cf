"""The Solo-12 quadruped standing on a rough floor, its base gliding so that the feet slide.

Solo-12 (Open Dynamic Robot Initiative; 2.5 kg, 12 actuated joints) from the
``example-robot-data`` package, read from the installed package's URDF with
Pinocchio (``pip install -e ".[robots]"``).  The configuration is the package's
"standing" pose (SRDF): the four feet (frames FL_FOOT, FR_FOOT, HL_FOOT, HR_FOOT, the
centres of the round feet) at one height, and the floor is the plane through the
bottoms of the feet.  The joints do not move; the base glides over the floor with the
velocity ``(vx, vy)`` and turns at the yaw rate ``yaw_rate`` (in the base frame, which is
level), so every foot slides, each in its own direction.  Gravity g is the load; the
feet have friction coefficients ``mu_FL_FOOT`` ... ``mu_HR_FOOT``.  The joint torques are
those of the instant (zero by default; ``torques=True`` adds the twelve torque
parameters ``tau_<joint>`` as loads).

Each foot is a rounded body of radius ``foot_radius`` about its frame's origin
(:class:`ncopt.FrameContact` with ``radius``): it touches the floor 16 mm below the
frame, and friction acts there.  ``foot_radius=0`` puts the contact at the frame's
origin, the model before issue 17 (friction 16 mm too high).

The radius is measured from the package's foot mesh (:func:`foot_radius_from_mesh`):
every foot's collision geometry is ``meshes/stl/with_foot/solo_foot.stl`` at the foot
frame's origin (the URDF's collision origin is 0), and the radius is the largest
distance of its vertices from the frame's y axis, 0.016 m (float32 vertices: 0.016 to
1e-9).  The mesh is a wheel rather than a ball: in the leg's plane (the frame's x-z
plane) its profile is a circle of radius 16 mm about the origin, 4 mm wide across with
1 mm fillets.  A sphere of that radius is the foot's model here because, with the
joints still and the base turning about the vertical only, every foot turns about the
floor's normal: the wheel's gap then has the second derivative of the sphere's (the
wheel adds ``R (n . a')^2`` for its axis a, which is 0 when omega is along n), and the
material point at the bottom moves alike.  In the standing pose the legs are abducted
by 0.1 rad, and the mesh's lowest vertex lies within 1.1 mm of the sphere's bottom
(0.1 mm deeper, 0.4 mm aside; the rest is the tessellation of the circle).

Options: ``vx``, ``vy``, ``yaw_rate`` (the glide), ``mu`` (the default friction of every
foot), ``torques``, ``foot_radius`` (metres).
"""

import importlib.metadata
import math
from pathlib import Path

import numpy as np

import ncopt

FEET = ("FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT")
_DATA = "cmeel.prefix/share/example-robot-data/robots/solo_description/"


def _installed(relative):
    """A file of the installed example-robot-data package (no copies in this repository)."""
    try:
        files = importlib.metadata.files("example-robot-data") or []
    except importlib.metadata.PackageNotFoundError:
        raise ncopt.SceneError('the Solo-12 scene needs the example-robot-data package: '
                               'pip install -e ".[robots]"') from None
    for f in files:
        if str(f).replace("\\", "/") == _DATA + relative:
            return f.locate()
    raise ncopt.SceneError(f"the installed example-robot-data package has no {relative}")


def standing_pose():
    """q of the SRDF's "standing" state (base at rest, level, feet on one height)."""
    import xml.etree.ElementTree as ET

    root = ET.parse(_installed("srdf/solo.srdf")).getroot()
    for state in root.iter("group_state"):
        if state.get("name") == "standing":
            return {j.get("name"): [float(x) for x in j.get("value").split()]
                    for j in state.iter("joint")}
    raise ncopt.SceneError("the SRDF of Solo-12 has no 'standing' state")


def foot_mesh_vertices():
    """The vertices (m, foot frame) of the feet's collision mesh, ``solo_foot.stl``.

    A binary STL (80-byte header, a uint32 count, then per triangle 12 float32 and a
    uint16), read with numpy; each vertex once.
    """
    data = Path(_installed("meshes/stl/with_foot/solo_foot.stl")).read_bytes()
    (count,) = np.frombuffer(data[80:84], dtype="<u4")
    triangles = np.dtype([("normal", "<f4", 3), ("vertices", "<f4", (3, 3)),
                          ("attribute", "<u2")])
    v = np.frombuffer(data[84:84 + triangles.itemsize * int(count)], dtype=triangles)
    return np.unique(v["vertices"].reshape(-1, 3).astype(float), axis=0)


def foot_radius_from_mesh():
    """The feet's radius in metres: the largest distance of the foot mesh's vertices from
    the foot frame's y axis (the radius of its circular profile in the leg's plane)."""
    v = foot_mesh_vertices()
    return float(np.hypot(v[:, 0], v[:, 2]).max())


#: The radius of the round feet (m), as :func:`foot_radius_from_mesh` measures it.
FOOT_RADIUS = 0.016


def scene(vx=0.3, vy=0.1, yaw_rate=0.5, mu=0.5, torques=False, foot_radius=FOOT_RADIUS):
    for label, value in (("vx", vx), ("vy", vy), ("yaw_rate", yaw_rate), ("mu", mu),
                         ("foot_radius", foot_radius)):
        if isinstance(value, bool) or not isinstance(value, int | float) \
                or not math.isfinite(value):
            raise ncopt.SceneError(f"{label} must be a finite number, got {value!r}")
    if foot_radius < 0:
        raise ncopt.SceneError(f"foot_radius must be >= 0 (metres), got {foot_radius!r}")
    if not isinstance(torques, bool):
        raise ncopt.SceneError(f"torques must be True or False, got {torques!r}")
    urdf = _installed("robots/solo12.urdf")
    pose = standing_pose()
    joints = ("FL_HAA", "FL_HFE", "FL_KFE", "FR_HAA", "FR_HFE", "FR_KFE",
              "HL_HAA", "HL_HFE", "HL_KFE", "HR_HAA", "HR_HFE", "HR_KFE")  # the URDF's order
    q = pose["root_joint"] + [pose[j][0] for j in joints]
    v = np.zeros(18)
    v[[0, 1, 5]] = vx, vy, yaw_rate
    return ncopt.Scene.from_urdf(
        urdf, contacts=[ncopt.FrameContact(f, normal=(0, 0, 1), mu=mu, radius=foot_radius)
                        for f in FEET],
        q=q, v=v, floating_base=True, torques=joints if torques else None, name="solo12",
        options={"vx": vx, "vy": vy, "yaw_rate": yaw_rate, "mu": mu, "torques": torques,
                 "foot_radius": foot_radius},
        description=__doc__.splitlines()[0])
