"""Write robots/hyq.urdf: IIT's HyQ hydraulic quadruped with 3-DoF sagittal legs.

Run ``python robots/make_hyq.py`` after changing a number below; the URDF is committed.

Where the numbers come from (all collected in /work/shared/ROBOT-FACTS.md, "HyQ")
- [M] iit-DLSLab/hyq-description doc/manual.pdf "HyQ-Robot: Standard Definition for Joint
  Angles and Kinematic Parameters" v4.0 (2017): hip positions, HAA->HFE, thigh and shin
  lengths, joint ranges, home pose.
- [X] the same repository's urdfs/common.xacro and robots/hyq.urdf: link masses (trunk
  59.0 kg, per leg hip 2.93 + upper 2.64 + lower 0.88 kg = 84.8 kg), foot sphere radius,
  effort 150 N m and speed 12 rad/s per joint.
- [P] the seed paper (hyq-reactive-trotting-foothold.txt, sec. III): 80 kg, 1 m long, two
  sagittal joints and one abduction joint per leg; an RGB-D camera on a pan-tilt unit.
- [A] ASSUMPTIONS (not published): link collision shapes (boxes and cylinders of plausible
  section), joint damping, the split of the lower leg's 0.88 kg into shin 0.78 + foot 0.10,
  and the camera head's place on the trunk.

Frames: base x forward, y left, z up, origin at the trunk centre. HyQ's HAA joints rotate
about x with the leg hanging down in the zero pose, the HFE joint 0.08 m below the HAA axis
[M]; HFE and KFE pitch about y; positive pitch swings the lower end backwards. HyQ's own
convention mirrors HAA between the sides (negative = outwards on both); this URDF uses one
axis (+x) for all legs (legbot's sagittal kind), so the left legs' HAA range and home angle
are HyQ's mirrored: left -25..+70 deg, right -70..+25 deg, home +-0.2 rad outwards.
Front knees bend backwards (KFE -140..-20 deg), hind knees forwards (+20..+140 deg) [M].
The shin is its own collision link (a cylinder), separate from the foot sphere, so shin and
foot contacts are told apart.
"""

import math
import pathlib

from legbot import urdf_writer
from legbot.urdf_writer import box, box_inertia, cylinder_inertia, link, sphere_inertia

# --- trunk [M]: 1.0 m long, 0.18 m high, 0.34 m top / 0.18 m bottom width; a box of the mean width
TRUNK_SIZE = (1.0, 0.26, 0.18)  # m
TRUNK_MASS = 59.0  # kg [X]
HIP_X, HIP_Y = 0.3735, 0.207  # m: HAA axes [M]
# --- legs [M]
HAA_TO_HFE = 0.08  # m, along -z of the HAA frame in the zero pose
THIGH = 0.35  # m, HFE -> KFE
SHIN = 0.346  # m, KFE -> foot centre
FOOT_RADIUS = 0.02  # m [X]
HIP_MASS, THIGH_MASS, SHIN_MASS, FOOT_MASS = 2.93, 2.64, 0.78, 0.10  # kg [X]; shin/foot split [A]
THIGH_SECTION = (0.06, 0.06)  # m [A]
SHIN_RADIUS = 0.02  # m [A]
EFFORT = 150.0  # N m [X]
VELOCITY = 12.0  # rad/s [X]
DAMPING = 1.0  # N m s/rad [A]
FRICTION = 1.0  # [A]
DEG = math.pi / 180.0
# rad, in this URDF's axes (see the docstring): HAA mirrored for the left legs [M]
HAA_LIMITS = {"L": (-25 * DEG, 70 * DEG), "R": (-70 * DEG, 25 * DEG)}
HFE_LIMITS = {"F": (-50 * DEG, 70 * DEG), "H": (-70 * DEG, 50 * DEG)}
KFE_LIMITS = {"F": (-140 * DEG, -20 * DEG), "H": (20 * DEG, 140 * DEG)}
# home pose [M]: HAA 0.2 rad outwards, HFE +-0.75, KFE -+1.5 rad (front, hind)
HOME = {"F": (0.2, 0.75, -1.5), "H": (0.2, -0.75, 1.5)}
LEGS = {"LF": (HIP_X, HIP_Y), "RF": (HIP_X, -HIP_Y), "LH": (-HIP_X, HIP_Y), "RH": (-HIP_X, -HIP_Y)}
# --- camera head [A]: a pan-tilt unit on the trunk's front top, the RGB-D camera on the tilt link.
# Its tilt is set in the scenario (sensor rpy_deg) like the paper's PTU setting (sec. III-A).
PTU_XYZ = (0.47, 0.0, TRUNK_SIZE[2] / 2 + 0.06)  # m: at the front top edge, so the camera sees past the trunk
PTU_SIZE = (0.06, 0.06, 0.12)  # m, FLIR PTU-D46-17 class [A]
PTU_MASS = 1.4  # kg [A]
CAMERA_SIZE = (0.04, 0.18, 0.03)  # m, ASUS Xtion PRO LIVE class [A]
CAMERA_MASS = 0.2  # kg [A]
CAMERA_XYZ = (0.05, 0.0, PTU_SIZE[2] / 2)  # m from the PTU: ahead of it on the tilt bracket [A]


def joint(*args, **kwargs):
    """A URDF joint with HyQ's EFFORT, VELOCITY and DAMPING on its actuated joints."""
    return urdf_writer.joint(*args, effort=EFFORT, velocity=VELOCITY, damping=DAMPING, **kwargs)


def home_foot(name):
    """Foot point (m, base frame) in the home pose of leg ``name``; forward kinematics of HOME."""
    hx, hy = LEGS[name]
    side = 1.0 if name[0] == "L" else -1.0
    q_haa, q_hfe, q_kfe = HOME[name[1]]
    q_haa *= side
    x = -THIGH * math.sin(q_hfe) - SHIN * math.sin(q_hfe + q_kfe)
    z = -HAA_TO_HFE - THIGH * math.cos(q_hfe) - SHIN * math.cos(q_hfe + q_kfe)
    return hx + x, hy - math.sin(q_haa) * z, math.cos(q_haa) * z


def leg(name, hip_xy):
    """Links and joints of one leg: hip, thigh, shin (own collision link) and foot sphere."""
    text = link(f"{name}_hip", HIP_MASS, box_inertia(HIP_MASS, 0.08, 0.08, HAA_TO_HFE + 0.04),
                box((0.08, 0.08, HAA_TO_HFE + 0.04)), xyz=(0, 0, -HAA_TO_HFE / 2), color="dark")
    text += link(f"{name}_thigh", THIGH_MASS, box_inertia(THIGH_MASS, *THIGH_SECTION, THIGH),
                 box((*THIGH_SECTION, THIGH)), xyz=(0, 0, -THIGH / 2))
    shin_len = SHIN - FOOT_RADIUS
    text += link(f"{name}_shin", SHIN_MASS, cylinder_inertia(SHIN_MASS, SHIN_RADIUS, shin_len),
                 f'<cylinder radius="{SHIN_RADIUS}" length="{shin_len:.6g}"/>', xyz=(0, 0, -shin_len / 2),
                 color="dark")
    text += link(f"{name}_foot", FOOT_MASS, sphere_inertia(FOOT_MASS, FOOT_RADIUS),
                 f'<sphere radius="{FOOT_RADIUS}"/>', friction=FRICTION, color="black", friction_anchor=True)
    text += joint(f"{name}_haa", "revolute", "base", f"{name}_hip", (*hip_xy, 0.0), axis=(1, 0, 0),
                  limits=HAA_LIMITS[name[0]])
    text += joint(f"{name}_hfe", "revolute", f"{name}_hip", f"{name}_thigh", (0, 0, -HAA_TO_HFE),
                  axis=(0, 1, 0), limits=HFE_LIMITS[name[1]])
    text += joint(f"{name}_kfe", "revolute", f"{name}_thigh", f"{name}_shin", (0, 0, -THIGH),
                  axis=(0, 1, 0), limits=KFE_LIMITS[name[1]])
    text += joint(f"{name}_foot_fixed", "fixed", f"{name}_shin", f"{name}_foot", (0, 0, -SHIN))
    return text


def urdf():
    """The whole HyQ URDF as a string."""
    materials = "".join(f'  <material name="{n}"><color rgba="{c}"/></material>\n' for n, c in
                        [("grey", "0.72 0.72 0.75 1"), ("dark", "0.2 0.2 0.25 1"), ("black", "0.05 0.05 0.05 1"),
                         ("white", "0.95 0.95 0.95 1")])
    text = '<?xml version="1.0"?>\n<!-- generated by robots/make_hyq.py; edit that script, not this file -->\n'
    text += '<robot name="hyq">\n' + materials
    text += link("base", TRUNK_MASS, box_inertia(TRUNK_MASS, *TRUNK_SIZE), box(TRUNK_SIZE))
    for name, hip_xy in LEGS.items():
        text += leg(name, hip_xy)
    text += link("ptu_link", PTU_MASS, box_inertia(PTU_MASS, *PTU_SIZE), box(PTU_SIZE), color="dark",
                 collision=False)
    text += urdf_writer.joint("ptu_fixed", "fixed", "base", "ptu_link", PTU_XYZ)
    text += link("camera_link", CAMERA_MASS, box_inertia(CAMERA_MASS, *CAMERA_SIZE), box(CAMERA_SIZE),
                 color="white", collision=False)
    text += urdf_writer.joint("camera_fixed", "fixed", "ptu_link", "camera_link", CAMERA_XYZ)
    return text + "</robot>\n"


def standing_height():
    """z (m) of the trunk origin above flat ground in the home pose."""
    return FOOT_RADIUS - home_foot("LF")[2]


if __name__ == "__main__":
    out = pathlib.Path(__file__).resolve().parent / "hyq.urdf"
    out.write_text(urdf())
    print(f"wrote {out}; standing_height_m {standing_height():.4f}; home feet " +
          ", ".join(f"{n}: [{x:.4f}, {y:.4f}, {z:.4f}]" for n, (x, y, z) in ((n, home_foot(n)) for n in LEGS)))
