"""Write robots/hexapod.urdf: the 18-DoF hexapod of the tactile obstacle-overcoming paper.

Run ``python robots/make_hexapod.py`` after changing a number below; the URDF is committed.
``python robots/make_hexapod.py --variant DIR name=value ...`` writes a variant robot (URDF and
card) into DIR with some of the Tuning fields or card gains changed, for sensitivity studies
(docs/results/hexapod/sensitivity.md); the committed robot is never touched by it.
Numbers from the paper (sec. 3.1, Fig. 12): coxa 5 cm, femur 8.2 cm, tibia 12 cm, 1.5 kg,
about 30 cm x 30 cm across including legs, body bottom 8 cm above ground in neutral stance.
Frames: base x forward, y left, z up. Every leg's coxa yaws about z; femur and tibia pitch
about the leg's y axis; positive femur lifts the femur, positive tibia folds the knee down.
In the zero pose the coxa and femur point radially out and the tibia points straight down.
"""

import dataclasses
import math
import pathlib
import sys

import yaml

from legbot import urdf_writer
from legbot.urdf_writer import box, box_inertia, cylinder_inertia, link, sphere_inertia

BODY_SIZE = (0.16, 0.10, 0.03)  # m: x, y, z; hips sit on the body's mid-plane
BODY_MASS = 0.60  # kg: frame, electronics, battery share
COXA, FEMUR, TIBIA = 0.05, 0.082, 0.12  # m, paper sec. 3.1
COXA_MASS, FEMUR_MASS, TIBIA_MASS, FOOT_MASS, PLATE_MASS = 0.055, 0.05, 0.035, 0.005, 0.005  # kg
TIBIA_RADIUS = 0.008  # m
# The plate must meet an obstacle before the foot does (sec. 2.3: "The obstacle is first touched
# by the sensor rather than by the leg"; the final prototype's silicone covers the gap between
# foot and plate). A swinging foot 1-3 cm up meets a 3-8 cm ellipsoid near its bulge, so the plate
# reaches down to 5 mm above the foot centre and its face stands 1 cm proud of the foot sphere.
# Lower would touch the ground: on flat ground its lowest corner stays about 7 mm up (the tibia's
# stance tilt lowers the corner legs' outer edge).
PLATE_THICKNESS = 0.004  # m
PLATE_OFFSET = 0.018  # m from the tibia axis to the plate's mid-plane (face 2.0 cm out, foot 1.0 cm)
VELOCITY = 6.0  # rad/s: AX-12 no-load speed, about 59 rpm
# rad; the femur may fold far up (AX-12 range is 300 deg) so a foot can rise 10-12 cm (eqs 7, 15)
LIMITS = {"coxa": (-1.3, 1.3), "femur": (-1.6, 2.8), "tibia": (-1.6, 2.2)}
DAMPING = 0.01  # N m s/rad
# name: hip position in the base frame (m) and neutral coxa direction (deg, from +x towards +y).
# Corner legs point 30 deg off the y axis rather than 45 deg: a corner foot then moves mostly
# across its coxa in a stroke, and stays far enough from the hip to be lifted 7-10 cm (eq 7).
LEGS = {
    "LF": ((0.08, 0.04), 60.0), "LM": ((0.0, 0.045), 90.0), "LH": ((-0.08, 0.04), 120.0),
    "RF": ((0.08, -0.04), -60.0), "RM": ((0.0, -0.045), -90.0), "RH": ((-0.08, -0.04), -120.0),
}


@dataclasses.dataclass(frozen=True)
class Tuning:
    """The contact numbers of the hexapod that the paper does not give (sensitivity.md varies them)."""

    foot_radius: float = 0.01  # m; the real foot is a small rubber-capped tip
    foot_friction: float = 1.0  # rubber tip on the lab floor
    # Calibrated (issue 13, docs/results/hexapod/sensitivity.md): the final sensor's face is the 2 mm
    # polypropylene plate with its silicone "minimized", and the paper says the leg then slides off
    # the obstacle (sec. 2.3); polypropylene on hard plastic is about 0.2-0.3. None would leave
    # PyBullet's default 0.5 (the value before the calibration). PyBullet multiplies the two
    # bodies' coefficients: 0.2 x obstacle 0.8 = 0.16.
    plate_friction: float | None = 0.2
    plate_width: float = 0.03  # m, across the tibia
    plate_length: float = 0.09  # m along the tibia
    plate_center_z: float = -0.07  # m along the tibia: covers 2.5-11.5 cm below the knee (foot centre at 12)
    # N m, every joint's URDF effort = PyBullet's motor force cap. The AX-12A's stall torque is 1.5 N m
    # at 12 V (ROBOTIS e-manual), about 1.25 N m at the paper's lower 10 V (sec. 3.1: 10-12 V); 2.0 is
    # a little margin for simulation. PyBullet's position motor tracks its target at any torque up to
    # this cap, so the cap, not the position gain, is how far a leg pinned against an obstacle face
    # yields. Kept at 2.0: 1.25 and 1.0 N m left the calibration target where it was on seeds 0-2
    # (docs/results/hexapod/sensitivity.md, third round), and the 288-run reference uses 2.0.
    joint_effort: float = 2.0


CARD_FIELDS = ("position_gain", "velocity_gain")  # card numbers a variant may also change


def joint(*args, effort=None, **kwargs):
    """A URDF joint with this robot's VELOCITY and DAMPING; an actuated one also gets ``effort`` (N m)."""
    return urdf_writer.joint(*args, effort=effort, velocity=VELOCITY, damping=DAMPING, **kwargs)


def leg(name, hip_xy, yaw_deg, tuning):
    """Links and joints of one leg: coxa, femur, tibia, foot sphere and front tactile plate.

    The foot's lowest point stays TIBIA + 1 cm below the knee whatever ``tuning.foot_radius``, so
    the card's stance stays on the ground.
    """
    yaw = math.radians(yaw_deg)
    coxa_size, femur_size = (COXA, 0.03, 0.025), (FEMUR, 0.02, 0.015)
    radius = tuning.foot_radius
    foot_z = -(TIBIA + Tuning.foot_radius - radius)
    tibia_len = -foot_z - radius
    # The plate faces the body's +x (walking direction) in neutral stance: that direction in the
    # leg frame is the body x axis turned by -yaw.
    normal = -yaw
    plate_xyz = (PLATE_OFFSET * math.cos(normal), PLATE_OFFSET * math.sin(normal), tuning.plate_center_z)
    plate_size = (PLATE_THICKNESS, tuning.plate_width, tuning.plate_length)
    text = link(f"{name}_coxa", COXA_MASS, box_inertia(COXA_MASS, *coxa_size), box(coxa_size),
                xyz=(COXA / 2, 0, 0), color="dark")
    text += link(f"{name}_femur", FEMUR_MASS, box_inertia(FEMUR_MASS, *femur_size), box(femur_size),
                 xyz=(FEMUR / 2, 0, 0))
    text += link(f"{name}_tibia", TIBIA_MASS, cylinder_inertia(TIBIA_MASS, TIBIA_RADIUS, tibia_len),
                 f'<cylinder radius="{TIBIA_RADIUS}" length="{tibia_len:.6g}"/>', xyz=(0, 0, -tibia_len / 2),
                 color="dark")
    text += link(f"{name}_foot", FOOT_MASS, sphere_inertia(FOOT_MASS, radius),
                 f'<sphere radius="{radius:.6g}"/>', friction=tuning.foot_friction, color="black")
    text += link(f"{name}_tactile", PLATE_MASS, box_inertia(PLATE_MASS, *plate_size), box(plate_size),
                 xyz=plate_xyz, rpy=(0, 0, normal), friction=tuning.plate_friction, color="red")
    text += joint(f"{name}_coxa", "revolute", "base", f"{name}_coxa", (*hip_xy, 0.0), (0, 0, yaw),
                  axis=(0, 0, 1), limits=LIMITS["coxa"], effort=tuning.joint_effort)
    text += joint(f"{name}_femur", "revolute", f"{name}_coxa", f"{name}_femur", (COXA, 0, 0),
                  axis=(0, -1, 0), limits=LIMITS["femur"], effort=tuning.joint_effort)
    text += joint(f"{name}_tibia", "revolute", f"{name}_femur", f"{name}_tibia", (FEMUR, 0, 0),
                  axis=(0, 1, 0), limits=LIMITS["tibia"], effort=tuning.joint_effort)
    text += joint(f"{name}_foot_fixed", "fixed", f"{name}_tibia", f"{name}_foot", (0, 0, foot_z))
    text += joint(f"{name}_tactile_fixed", "fixed", f"{name}_tibia", f"{name}_tactile", (0, 0, 0))
    return text


def urdf(tuning=Tuning()):
    """The whole hexapod URDF as a string."""
    materials = "".join(f'  <material name="{n}"><color rgba="{c}"/></material>\n' for n, c in
                        [("grey", "0.7 0.7 0.72 1"), ("dark", "0.2 0.2 0.25 1"), ("black", "0.05 0.05 0.05 1"),
                         ("red", "0.85 0.15 0.1 1")])
    text = '<?xml version="1.0"?>\n<!-- generated by robots/make_hexapod.py; edit that script, not this file -->\n'
    text += '<robot name="hexapod">\n' + materials
    text += link("base", BODY_MASS, box_inertia(BODY_MASS, *BODY_SIZE), box(BODY_SIZE))
    for name, (hip_xy, yaw_deg) in LEGS.items():
        text += leg(name, hip_xy, yaw_deg, tuning)
    return text + "</robot>\n"


def write_variant(out_dir, changes):
    """Write a variant robot (hexapod.urdf and card hexapod.yaml) into ``out_dir``.

    ``changes``: {name: number} of Tuning fields and CARD_FIELDS. The card's neutral foot
    centres move with the foot radius, so the foot's lowest point stays where it was.
    """
    here = pathlib.Path(__file__).resolve().parent
    unknown = set(changes) - {f.name for f in dataclasses.fields(Tuning)} - set(CARD_FIELDS)
    if unknown:
        raise SystemExit(f"make_hexapod.py --variant: unknown field(s) {sorted(unknown)}; expected Tuning "
                         f"fields or {CARD_FIELDS}")
    tuning = Tuning(**{k: v for k, v in changes.items() if k not in CARD_FIELDS})
    card = yaml.safe_load((here / "hexapod.yaml").read_text())
    card.update({k: v for k, v in changes.items() if k in CARD_FIELDS})
    for spec in card["legs"]:
        spec["neutral_foot_xyz"][2] = round(spec["neutral_foot_xyz"][2] + tuning.foot_radius - Tuning.foot_radius, 6)
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "hexapod.urdf").write_text(urdf(tuning))
    (out_dir / "hexapod.yaml").write_text(yaml.safe_dump(card, sort_keys=False))
    return out_dir / "hexapod.yaml"


if __name__ == "__main__":
    if sys.argv[1:2] == ["--variant"]:
        pairs = dict(arg.split("=", 1) for arg in sys.argv[3:])
        values = {k: None if v == "none" else float(v) for k, v in pairs.items()}  # none: no <contact> block
        print(f"wrote {write_variant(sys.argv[2], values)}")
    else:
        out = pathlib.Path(__file__).resolve().parent / "hexapod.urdf"
        out.write_text(urdf())
        print(f"wrote {out}")
