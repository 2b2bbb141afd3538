"""Write robots/centauro.urdf: a CENTAURO-like wheeled-legged robot (legs, pelvis, torso, LiDAR head).

Run ``python robots/make_centauro.py`` after changing a number below; the URDF is committed.

Where the numbers come from (../shared/ROBOT-FACTS.md, "CENTAURO", which read them from the
public IIT CENTAURO description package, centauro.urdf, kinematics_properties.urdf.xacro,
head.urdf.xacro and the srdf "home" pose):
- link masses: pelvis 26.6 kg, torso 12.6 kg, per leg hip-yaw link 2.34, hip-pitch (thigh)
  3.46, knee (shank) 2.12, ankle-pitch 1.40, ankle-yaw (fork) 1.77, wheel 1.11 kg (a legs-and-
  torso model without the arms: 88 kg; the published robot weighs 93 kg with its arms).
- pelvis box 0.61 x 0.36 x 0.29 m (mesh bounds).
- hip-yaw axes at (+-0.25, +-0.125, -0.0566) m in the pelvis frame; hip pitch at (0, +-0.1146,
  -0.0625) m from the hip yaw; thigh 0.300 m with a 0.118 m lateral offset; shank 0.200 m with a
  0.100 m lateral offset; ankle pitch -> ankle yaw 0.139 m; ankle yaw -> wheel axle 0.0984 m;
  wheel radius 0.078 m, width 0.11 m.
- joint limits (rad): hip yaw -2.03..2.51 (mirrored for the right legs), hip pitch +-2.02,
  knee +-2.40, ankle pitch +-2.4, ankle yaw +-2.55; torque/speed: hip and knee 304 N m /
  8.8 rad/s, ankle pitch 147 N m / 8.1 rad/s, ankle yaw and wheel 35 N m / 20 rad/s.
- home pose: pelvis 0.719 m above the ground, wheels 0.70 x 0.70 m centre to centre.
- LiDAR (VLP-16) scan frame at (0.285, 0.006, 0.694) m from the pelvis.

SIMPLIFICATIONS, said plainly:
- Lateral offsets: the description gives their sizes, not their signs along the chain. Here the
  thigh's 0.118 m offset points inwards and the shank's 0.100 m outwards, so the wheel centre
  sits 0.1146 - 0.118 + 0.100 = 0.0966 m outside the hip-yaw axis; with the legs straight the
  wheels are then 0.443 m apart (ROBOT-FACTS: 0.445 m). All offsets lie along the pitch axes,
  so the leg stays planar in its hip-yaw frame (legbot.legs.wheeled's IK relies on it).
- The wheel axle lies on the steering (ankle-yaw) axis; the real fork may offset it.
- Link shapes are boxes (the real ones are meshes); the torso is a box above the pelvis
  (ASSUMPTION: 0.25 x 0.40 x 0.45 m) and the head is only the LiDAR link on a thin mast.
- LiDAR mass 0.83 kg: Velodyne's VLP-16 data sheet (not in ROBOT-FACTS).
- No arms: the 4 x 12.2 kg legs, pelvis and torso give 88 kg (+ 0.83 kg LiDAR).
Frames: pelvis x forward, y left, z up; zero pose = legs straight down, wheels rolling along x.
"""

import pathlib

from legbot import urdf_writer
from legbot.urdf_writer import box, box_inertia, cylinder_inertia, link

PELVIS_SIZE, PELVIS_MASS = (0.61, 0.36, 0.29), 26.6
TORSO_SIZE, TORSO_MASS, TORSO_XYZ = (0.25, 0.40, 0.45), 12.6, (0.0, 0.0, 0.37)  # torso box: assumption
HIP_YAW_XYZ = (0.25, 0.125, -0.0566)  # m, per leg with the signs of the corner
HIP_PITCH_XYZ = (0.0, 0.1146, -0.0625)  # m from the hip yaw, y mirrored per side
THIGH, THIGH_LATERAL = 0.300, -0.118  # m; the sign (inwards) is the simplification above
SHANK, SHANK_LATERAL = 0.200, 0.100  # m; outwards
ANKLE = 0.139  # m, ankle pitch -> ankle yaw
FORK = 0.0984  # m, ankle yaw -> wheel axle
WHEEL_RADIUS, WHEEL_WIDTH = 0.078, 0.11  # m
MASSES = {"hip": 2.34, "thigh": 3.46, "shank": 2.12, "ankle": 1.40, "fork": 1.77, "wheel": 1.11}  # kg
LIMITS = {"hip_pitch": (-2.02, 2.02), "knee_pitch": (-2.40, 2.40), "ankle_pitch": (-2.4, 2.4),
          "ankle_yaw": (-2.55, 2.55)}
HIP_YAW_LIMITS = (-2.03, 2.51)  # left legs; mirrored for the right legs
DRIVES = {"hip_yaw": (304.0, 8.8), "hip_pitch": (304.0, 8.8), "knee_pitch": (304.0, 8.8),
          "ankle_pitch": (147.0, 8.1), "ankle_yaw": (35.0, 20.0), "wheel": (35.0, 20.0)}  # N m, rad/s
DAMPING = 1.0  # N m s/rad on the leg joints (assumption)
WHEEL_FRICTION = 1.0  # rubber on the ground (assumption)
LIDAR_XYZ, LIDAR_MASS = (0.285, 0.006, 0.694), 0.83
LEGS = {"FL": (1, 1), "FR": (1, -1), "HL": (-1, 1), "HR": (-1, -1)}  # name: (x sign, y sign)
HOME_FOOT_XY = 0.35  # m: the home pose's 0.70 x 0.70 m wheel footprint
STANDING_HEIGHT = 0.719  # m: pelvis height in the home pose


def joint(name, kind, parent, child, xyz, role, axis, limits=(0.0, 0.0)):
    """A URDF joint with the drive (effort, speed) of its role."""
    effort, velocity = DRIVES[role]
    return urdf_writer.joint(name, kind, parent, child, xyz, axis=axis, limits=limits, effort=effort,
                             velocity=velocity, damping=0.0 if role == "wheel" else DAMPING)


def leg(name, sx, sy):
    """Links and joints of one leg, hip yaw to wheel, plus the fixed contact-point link."""
    m = MASSES
    lower_hip = HIP_PITCH_XYZ[2]
    parts = [
        link(f"{name}_hip", m["hip"], box_inertia(m["hip"], 0.10, 0.10, 0.10), box((0.10, 0.10, 0.10)),
             xyz=(0, sy * HIP_PITCH_XYZ[1] / 2, lower_hip / 2), color="dark"),
        link(f"{name}_thigh", m["thigh"], box_inertia(m["thigh"], 0.08, 0.08, THIGH), box((0.08, 0.08, THIGH)),
             xyz=(0, 0, -THIGH / 2)),
        link(f"{name}_shank", m["shank"], box_inertia(m["shank"], 0.07, 0.07, SHANK), box((0.07, 0.07, SHANK)),
             xyz=(0, 0, -SHANK / 2), color="dark"),
        link(f"{name}_ankle", m["ankle"], box_inertia(m["ankle"], 0.06, 0.06, ANKLE), box((0.06, 0.06, ANKLE)),
             xyz=(0, 0, -ANKLE / 2)),
        # the fork body: a short block above the wheel's top (the wheel reaches 0.0204 m below it)
        link(f"{name}_fork", m["fork"], box_inertia(m["fork"], 0.06, 0.06, 0.015), box((0.06, 0.06, 0.015)),
             xyz=(0, 0, -0.0075), color="dark"),
        link(f"{name}_wheel", m["wheel"], cylinder_inertia(m["wheel"], WHEEL_RADIUS, WHEEL_WIDTH),
             f'<cylinder radius="{WHEEL_RADIUS}" length="{WHEEL_WIDTH}"/>', rpy=(1.5707963267948966, 0, 0),
             friction=WHEEL_FRICTION, color="black"),
        link(f"{name}_contact", 0.001, box_inertia(0.001, 0.01, 0.01, 0.01), box((0.01, 0.01, 0.01)),
             collision=False, color="red"),
    ]
    hip_limits = HIP_YAW_LIMITS if sy > 0 else (-HIP_YAW_LIMITS[1], -HIP_YAW_LIMITS[0])
    parts += [
        joint(f"{name}_hip_yaw", "revolute", "pelvis", f"{name}_hip",
              (sx * HIP_YAW_XYZ[0], sy * HIP_YAW_XYZ[1], HIP_YAW_XYZ[2]), "hip_yaw", (0, 0, 1), hip_limits),
        joint(f"{name}_hip_pitch", "revolute", f"{name}_hip", f"{name}_thigh",
              (HIP_PITCH_XYZ[0], sy * HIP_PITCH_XYZ[1], HIP_PITCH_XYZ[2]), "hip_pitch", (0, 1, 0),
              LIMITS["hip_pitch"]),
        joint(f"{name}_knee_pitch", "revolute", f"{name}_thigh", f"{name}_shank",
              (0, sy * THIGH_LATERAL, -THIGH), "knee_pitch", (0, 1, 0), LIMITS["knee_pitch"]),
        joint(f"{name}_ankle_pitch", "revolute", f"{name}_shank", f"{name}_ankle",
              (0, sy * SHANK_LATERAL, -SHANK), "ankle_pitch", (0, 1, 0), LIMITS["ankle_pitch"]),
        joint(f"{name}_ankle_yaw", "revolute", f"{name}_ankle", f"{name}_fork", (0, 0, -ANKLE), "ankle_yaw",
              (0, 0, 1), LIMITS["ankle_yaw"]),
        joint(f"{name}_wheel", "continuous", f"{name}_fork", f"{name}_wheel", (0, 0, -FORK), "wheel", (0, 1, 0)),
        urdf_writer.joint(f"{name}_contact_fixed", "fixed", f"{name}_fork", f"{name}_contact",
                          (0, 0, -(FORK + WHEEL_RADIUS))),
    ]
    return "".join(parts)


def urdf():
    """The whole CENTAURO-like URDF as a string."""
    materials = "".join(f'  <material name="{n}"><color rgba="{c}"/></material>\n' for n, c in
                        [("grey", "0.72 0.72 0.75 1"), ("dark", "0.2 0.2 0.25 1"), ("black", "0.05 0.05 0.05 1"),
                         ("red", "0.85 0.15 0.1 1"), ("white", "0.95 0.95 0.95 1")])
    text = '<?xml version="1.0"?>\n<!-- generated by robots/make_centauro.py; edit that script, not this file -->\n'
    text += '<robot name="centauro">\n' + materials
    text += link("pelvis", PELVIS_MASS, box_inertia(PELVIS_MASS, *PELVIS_SIZE), box(PELVIS_SIZE))
    text += link("torso", TORSO_MASS, box_inertia(TORSO_MASS, *TORSO_SIZE), box(TORSO_SIZE), color="white")
    text += urdf_writer.joint("torso_fixed", "fixed", "pelvis", "torso", TORSO_XYZ)
    text += link("lidar_mount", LIDAR_MASS, cylinder_inertia(LIDAR_MASS, 0.052, 0.072),
                 '<cylinder radius="0.052" length="0.072"/>', collision=False, color="black")
    text += urdf_writer.joint("lidar_mount_fixed", "fixed", "pelvis", "lidar_mount", LIDAR_XYZ)
    for name, (sx, sy) in LEGS.items():
        text += leg(name, sx, sy)
    return text + "</robot>\n"


def neutral_feet():
    """Leg name -> the home pose's wheel contact point (m, pelvis frame)."""
    return {name: (sx * HOME_FOOT_XY, sy * HOME_FOOT_XY, -STANDING_HEIGHT) for name, (sx, sy) in LEGS.items()}


if __name__ == "__main__":
    out = pathlib.Path(__file__).resolve().parent / "centauro.urdf"
    out.write_text(urdf())
    print(f"wrote {out}; standing_height_m {STANDING_HEIGHT}; neutral feet " +
          ", ".join(f"{n}: {list(xyz)}" for n, xyz in neutral_feet().items()))
