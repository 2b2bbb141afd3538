"""Write robots/aquro.urdf: AQuRo, the cat-like quadruped of the AQuRo paper, with its quad-ToF head.

Run ``python robots/make_aquro.py`` after changing a number below; the URDF is committed.

Where the numbers come from (aquro-cat-cpg-ddgng.txt; /work/shared/ROBOT-FACTS.md)
- Mechanical Design: 25 cm wide x 60 cm long x 30 cm high, about 7 kg; "the tibia is 175 mm
  long, and the femur is 145 mm long". Table 1 (DH, OCR): a = 20, 0, 25, 172 mm and
  d = 35, 0, 145, 0 mm. Read here as: d1 = 35 mm drop from the abduction axis to the hip
  pitch axis, a1 + a3 = 45 mm sideways between them, d3 = 145 mm the femur (thigh) and
  a4 = 172 mm the tibia to the paw centre (the 175 mm tibia less the rounded paw's 3 mm).
- End Effector: hook-shaped paw with a force-sensitive resistor between its upper and lower part
  (here the foot sphere, read by the ``foot_contact`` sensor) and a switch inside the hook
  cavity (here a small ``<leg>_tactile`` hook link around the tibia just above the paw, read by
  ``tactile``: it touches a rung or an obstacle edge, not flat ground).
- Quad-composite ToF head (Table 3, ROBOT-FACTS): four pico flexx class sensors; in the authors'
  viewer the inner pair is yawed +-20 deg at 0.035 m from the head centre and the outer pair
  +-60 deg at 0.045 m (about 165 deg combined). The neck's one sagittal actuator is a fixed
  head pitch here (HEAD_PITCH_DEG, an assumption: 70 deg down). The paper's robot sees the
  ground "in front of the robot's front leg", where the sudden obstacle is put, and its
  predicted foothold (the green ball of Fig. 13B) lies inside the map that is redirected
  around it; Fig. 5 / 6 show the boards' yaw but give no pitch. Only the inner pair looks along
  the fore paws' lanes (the outer pair's 60 deg yaw turns their views out to the sides), and at
  the head's 70 deg their near edge meets the ground 0.32 m ahead of the body centre, past the
  fore paws' landing points (0.31 m with a 16 cm stride): a block dropped there was unseen. So
  the inner pair is pitched INNER_PITCH_DEG more on the head (an assumption, a tilt of the two
  boards in the printed face, not a change of the neck): its view then spans 0.20-0.46 m ahead
  of the body centre in the paws' lanes (head at standing height), so a 3 cm block on the
  landing point of any stride from 8 cm (the cpg default, 0.27 m) to 24 cm (0.35 m) lies inside
  it with 3 cm to spare for the body's pitch, while the outer pair keeps the sides.

Leg layout (why the ``sagittal`` leg kind): each real leg has five DoF (shoulder ball joint with
three actuators plus the elbow on the forelegs; hip and ankle on the hindlegs; one gripper
joint). The CPG drives four muscles per leg, the flexor and extensor of the hip and of the knee
(Locomotion Model, Fig. 10), i.e. two pitch joints, and the abduction keeps the paw under the
hip. The shoulder's yaw (hip-z) and the claw are not moved by the locomotion model, so they are
left out and the leg is the sagittal kind: haa (x), hfe (y) at the DH offset, kfe (y) at the
femur's end, the paw fixed below the tibia. The hindleg's "knee" is its merged hip-ankle pair.
Front elbows point backwards and hind knees forwards (a cat's posture) by the kfe limits.

Assumptions (not in the paper): the split of the 7 kg between body, head and legs, joint torque
(a 7 kg robot on two legs needs about 17 N each, ~3.5 N m at the knee; servos of 8 N m class),
limits, body box (0.46 m leaving 0.14 m for the head and tail within the 60 cm).
Frames: base x forward, y left, z up; the base origin is the body box centre.
"""

import math
import pathlib

from legbot import urdf_writer
from legbot.urdf_writer import box, box_inertia, cylinder_inertia, link, sphere_inertia

# --- body (paper: 25 x 60 x 30 cm, ~7 kg) ---
BODY_SIZE = (0.46, 0.16, 0.09)  # m; legs, paws and head make up the rest of 60 x 25 x 30 cm
BODY_MASS = 4.33  # kg (assumption; with legs 2.04 and head 0.63 the total is 7.0 kg)
HIP_X, HIP_Y, HIP_Z = 0.19, 0.08, -0.02  # m: abduction axes near the body's lower corners
# --- legs (paper Table 1 and Mechanical Design) ---
HFE_DROP, HFE_SIDE = 0.035, 0.045  # m: DH d1; a1 + a3
THIGH, SHIN = 0.145, 0.172  # m: femur (d3), tibia to the paw centre (a4)
HIP_MASS, THIGH_MASS, SHIN_MASS, PAW_MASS = 0.15, 0.20, 0.10, 0.05  # kg per leg: 0.50 (assumption)
PAW_RADIUS = 0.015  # m (assumption: a rounded paw, Fig. 4)
FRICTION = 1.0
EFFORT = 8.0  # N m (assumption, see above)
VELOCITY = 8.0  # rad/s
DAMPING = 0.05  # N m s/rad
LIMITS = {"haa": (-0.5, 0.5), "hfe": (-2.0, 2.0)}  # rad
KNEE_LIMITS = {"F": (-2.5, -0.2), "H": (0.2, 2.5)}  # rad: front elbows back, hind knees forward
LEGS = {"LF": (HIP_X, 1), "RF": (HIP_X, -1), "LH": (-HIP_X, 1), "RH": (-HIP_X, -1)}
# Neutral fore paws 4 cm ahead of the shoulder (a cat's forelimb reaches forward): the feet's
# centroid then sits under the centre of mass (the head puts it 2.5 cm ahead of the body centre)
# and the fore paws land where the head's ToF sensors see the ground (assumption).
FORE_REACH = 0.04  # m
# Neutral paw: under the hfe axis, 0.205 m below it (knee bent about 85 deg, a crouched cat).
NEUTRAL_DEPTH = 0.205  # m below the hfe axis
# --- paw hook switch (the tactile link) ---
HOOK_SIZE = (0.024, 0.03, 0.02)  # m: wraps the tibia just above the paw
HOOK_MASS = 0.01  # kg
HOOK_UP = 0.03  # m along the tibia above the paw centre: clear of flat ground in any stance tilt
# --- head with the quad ToF (ROBOT-FACTS) ---
HEAD_SIZE = (0.08, 0.10, 0.08)  # m
HEAD_MASS = 0.60  # kg (assumption, with the four sensors and the PC battery)
HEAD_XYZ = (BODY_SIZE[0] / 2 + 0.10, 0.0, 0.05)  # m: head centre on the neck; 0.60 m nose to tail
HEAD_PITCH_DEG = 70.0  # deg down (assumption): the neck's fixed sagittal angle
INNER_PITCH_DEG = 20.0  # deg: the inner pair's extra downward tilt on the head (assumption, see above)
TOF = {"tof_outer_left": (60.0, 0.045, 0.0), "tof_inner_left": (20.0, 0.035, INNER_PITCH_DEG),
       "tof_inner_right": (-20.0, 0.035, INNER_PITCH_DEG),
       "tof_outer_right": (-60.0, 0.045, 0.0)}  # yaw deg, offset m, extra pitch deg (about the board's own y)
TOF_SIZE = (0.01, 0.06, 0.02)  # m: pico flexx class board
TOF_MASS = 0.008  # kg


def joint(*args, **kwargs):
    """A URDF joint with this robot's EFFORT, VELOCITY and DAMPING on its actuated joints."""
    return urdf_writer.joint(*args, effort=EFFORT, velocity=VELOCITY, damping=DAMPING, **kwargs)


def neutral_foot(name):
    """Neutral paw point (m, base frame) of leg ``name``."""
    x, side = LEGS[name]
    reach = FORE_REACH if name[1] == "F" else 0.0
    return (x + reach, side * (HIP_Y + HFE_SIDE), HIP_Z - HFE_DROP - NEUTRAL_DEPTH)


def standing_height():
    """Base origin height (m) above flat ground with every paw on its neutral point."""
    return PAW_RADIUS - neutral_foot("LF")[2]


def leg(name):
    """Links and joints of one leg: hip, thigh, shin, paw sphere and the hook switch."""
    x, side = LEGS[name]
    shin_len = SHIN - PAW_RADIUS
    text = link(f"{name}_hip", HIP_MASS, box_inertia(HIP_MASS, 0.05, 0.04, 0.05), box((0.05, 0.04, 0.05)),
                xyz=(0, side * HFE_SIDE / 2, -HFE_DROP / 2), color="dark")
    text += link(f"{name}_thigh", THIGH_MASS, cylinder_inertia(THIGH_MASS, 0.014, THIGH),
                 f'<cylinder radius="0.014" length="{THIGH:.6g}"/>', xyz=(0, 0, -THIGH / 2))
    text += link(f"{name}_shin", SHIN_MASS, cylinder_inertia(SHIN_MASS, 0.01, shin_len),
                 f'<cylinder radius="0.01" length="{shin_len:.6g}"/>', xyz=(0, 0, -shin_len / 2), color="dark")
    text += link(f"{name}_foot", PAW_MASS, sphere_inertia(PAW_MASS, PAW_RADIUS), f'<sphere radius="{PAW_RADIUS}"/>',
                 friction=FRICTION, color="black", friction_anchor=True)
    text += link(f"{name}_tactile", HOOK_MASS, box_inertia(HOOK_MASS, *HOOK_SIZE), box(HOOK_SIZE), color="red")
    text += joint(f"{name}_haa", "revolute", "base", f"{name}_hip", (x, side * HIP_Y, HIP_Z), axis=(1, 0, 0),
                  limits=LIMITS["haa"])
    text += joint(f"{name}_hfe", "revolute", f"{name}_hip", f"{name}_thigh", (0, side * HFE_SIDE, -HFE_DROP),
                  axis=(0, 1, 0), limits=LIMITS["hfe"])
    text += joint(f"{name}_kfe", "revolute", f"{name}_thigh", f"{name}_shin", (0, 0, -THIGH), axis=(0, 1, 0),
                  limits=KNEE_LIMITS[name[1]])
    text += joint(f"{name}_foot_fixed", "fixed", f"{name}_shin", f"{name}_foot", (0, 0, -SHIN))
    text += joint(f"{name}_tactile_fixed", "fixed", f"{name}_shin", f"{name}_tactile",
                  (0, 0, -SHIN + HOOK_UP))
    return text


def head():
    """The head on the body's front and the four ToF sensor links on its face."""
    pitch = math.radians(HEAD_PITCH_DEG)
    text = link("head", HEAD_MASS, box_inertia(HEAD_MASS, *HEAD_SIZE), box(HEAD_SIZE), color="white")
    text += urdf_writer.joint("neck_fixed", "fixed", "base", "head", HEAD_XYZ, (0, pitch, 0))
    for name, (yaw_deg, offset, pitch_deg) in TOF.items():
        yaw = math.radians(yaw_deg)
        xyz = (HEAD_SIZE[0] / 2 - offset + offset * math.cos(yaw), offset * math.sin(yaw), 0.0)
        mount = f"{name}_mount"  # the sensor of the same name is a frame of its own in /tf_static
        text += link(mount, TOF_MASS, box_inertia(TOF_MASS, *TOF_SIZE), box(TOF_SIZE), color="blue", collision=False)
        text += urdf_writer.joint(f"{mount}_fixed", "fixed", "head", mount, xyz, (0, math.radians(pitch_deg), yaw))
    return text


def urdf():
    """The whole AQuRo URDF as a string."""
    materials = "".join(f'  <material name="{n}"><color rgba="{c}"/></material>\n' for n, c in
                        [("grey", "0.72 0.72 0.75 1"), ("dark", "0.2 0.2 0.25 1"), ("black", "0.05 0.05 0.05 1"),
                         ("blue", "0.1 0.3 0.85 1"), ("red", "0.85 0.15 0.1 1"), ("white", "0.95 0.95 0.95 1")])
    text = '<?xml version="1.0"?>\n<!-- generated by robots/make_aquro.py; edit that script, not this file -->\n'
    text += '<robot name="aquro">\n' + materials
    text += link("base", BODY_MASS, box_inertia(BODY_MASS, *BODY_SIZE), box(BODY_SIZE))
    for name in LEGS:
        text += leg(name)
    return text + head() + "</robot>\n"


def card():
    """The robot card YAML text (legs in LF, RF, LH, RH order)."""
    lines = ["# AQuRo, the cat-like quadruped of the AQuRo paper. Generated by make_aquro.py (which says where",
             "# each number comes from); edit that script, not this file. SI units, x forward, y left, z up.",
             "name: aquro", "urdf: aquro.urdf", "base_link: base",
             f"standing_height_m: {standing_height():.4f}", "position_gain: 0.3", "velocity_gain: 1.0", "legs:"]
    for name in LEGS:
        x, y, z = neutral_foot(name)
        lines.append(f"  - {{name: {name}, kind: sagittal, haa: {name}_haa, hfe: {name}_hfe, kfe: {name}_kfe, "
                     f"foot_link: {name}_foot, tactile_link: {name}_tactile, "
                     f"neutral_foot_xyz: [{x:.4f}, {y:.4f}, {z:.4f}]}}")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    here = pathlib.Path(__file__).resolve().parent
    (here / "aquro.urdf").write_text(urdf())
    (here / "aquro.yaml").write_text(card())
    print(f"wrote {here / 'aquro.urdf'} and aquro.yaml; standing_height_m {standing_height():.4f}")
