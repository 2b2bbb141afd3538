"""Sensors against worlds with known answers: a box robot with feet, a plate and two joints."""

import dataclasses
import math

import numpy as np
import pybullet as p
import pybullet_data
import pytest

from legbot import config
from legbot.errors import UserError
from legbot.sensors import SENSORS
from legbot.sensors.base import Mount
from legbot.sim.world import World

BASE_HALF = (0.2, 0.1, 0.05)
FOOT_RADIUS = 0.03
FOOT_DROP = 0.08
MASSES = {"base": 4.0, "foot": 0.25, "plate": 0.05, "arm": 0.1}
ROBOT_MASS = MASSES["base"] + 4 * MASSES["foot"] + MASSES["plate"] + 2 * MASSES["arm"]


def _link(name, mass, geometry, rgba="0.5 0.5 0.5 1"):
    inertia = '<inertia ixx="1e-3" iyy="1e-3" izz="1e-3" ixy="0" ixz="0" iyz="0"/>'
    return (f'<link name="{name}"><inertial><mass value="{mass}"/>{inertia}</inertial>'
            f'<visual><geometry>{geometry}</geometry><material name="{name}_m"><color rgba="{rgba}"/>'
            f'</material></visual><collision><geometry>{geometry}</geometry></collision></link>')


def _joint(name, kind, child, xyz):
    axis = '<axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="5"/>'
    return (f'<joint name="{name}" type="{kind}"><parent link="base"/><child link="{child}"/>'
            f'<origin xyz="{xyz}"/>{axis if kind == "revolute" else ""}</joint>')


def robot_urdf():
    """A 0.4 x 0.2 x 0.1 m box on four sphere feet, a front plate and two small arms on top."""
    hx, hy, hz = BASE_HALF
    parts = [_link("base", MASSES["base"], f'<box size="{2 * hx} {2 * hy} {2 * hz}"/>')]
    for foot, (sx, sy) in {"LF": (1, 1), "RF": (1, -1), "LH": (-1, 1), "RH": (-1, -1)}.items():
        parts.append(_link(f"{foot}_foot", MASSES["foot"], f'<sphere radius="{FOOT_RADIUS}"/>'))
        parts.append(_joint(f"{foot}_fixed", "fixed", f"{foot}_foot",
                            f"{sx * (hx - 0.03)} {sy * (hy - 0.03)} {-FOOT_DROP}"))
    parts.append(_link("front_tactile", MASSES["plate"], '<box size="0.01 0.15 0.08"/>'))
    parts.append(_joint("plate_fixed", "fixed", "front_tactile", f"{hx + 0.005} 0 0"))
    for arm, x in (("left_arm", 0.1), ("right_arm", -0.1)):
        parts.append(_link(arm, MASSES["arm"], '<box size="0.02 0.02 0.1"/>'))
        parts.append(_joint(f"{arm}_joint", "revolute", arm, f"{x} 0 {hz + 0.06}"))
    return '<robot name="testbot">' + "".join(parts) + "</robot>"


@pytest.fixture
def session(tmp_path):
    """A DIRECT PyBullet session with gravity and a ground plane; disconnected afterwards."""
    client = p.connect(p.DIRECT)
    p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=client)
    p.setGravity(0, 0, -9.81, physicsClientId=client)
    ground = p.loadURDF("plane.urdf", physicsClientId=client)
    urdf = tmp_path / "testbot.urdf"
    urdf.write_text(robot_urdf())
    yield {"client": client, "ground": ground, "urdf": str(urdf)}
    p.disconnect(client)


def make_world(session, position=(0.0, 0.0, 0.5), yaw=0.0, fixed=True, obstacles=()):
    """Load the test robot at ``position`` (m) and ``yaw`` (rad) and wrap it in a World."""
    client = session["client"]
    robot = p.loadURDF(session["urdf"], position, p.getQuaternionFromEuler([0, 0, yaw]),
                       useFixedBase=fixed, physicsClientId=client)
    links = {p.getBodyInfo(robot, physicsClientId=client)[0].decode(): -1}
    joints = {}
    for i in range(p.getNumJoints(robot, physicsClientId=client)):
        info = p.getJointInfo(robot, i, physicsClientId=client)
        links[info[12].decode()] = i
        if info[2] != p.JOINT_FIXED:
            joints[info[1].decode()] = i
    return World(client, robot, None, links, joints, session["ground"], list(obstacles))


def add_box(session, center, half_extents, mass=0.0, rgba=(0.6, 0.6, 0.6, 1)):
    """A box obstacle (static when mass is 0); returns its body id."""
    client = session["client"]
    shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=half_extents, physicsClientId=client)
    visual = p.createVisualShape(p.GEOM_BOX, halfExtents=half_extents, rgbaColor=rgba,
                                 physicsClientId=client)
    return p.createMultiBody(mass, shape, visual, center, physicsClientId=client)


def make_sensor(world, kind, params=None, link="base", xyz=(0, 0, 0), rpy=(0, 0, 0), seed=0):
    """A sensor built the way the step loop builds it, from plain params data."""
    cls = SENSORS.get(kind)
    return cls(kind, config.build(cls.Params, params or {}), Mount(link, xyz, rpy), world,
               np.random.default_rng(seed))


def step(world, n):
    for _ in range(n):
        p.stepSimulation(physicsClientId=world.client)


def to_world(reading, points):
    """Sensor-frame points (N, 3) to world coordinates using the pose in reading.values."""
    rotation = np.array(p.getMatrixFromQuaternion(reading.values["orientation"])).reshape(3, 3)
    return points @ rotation.T + np.array(reading.values["position"])


@pytest.mark.parametrize("kind", SENSORS.names())
def test_every_sensor_has_documented_defaults(kind):
    cls = SENSORS.get(kind)
    assert cls.kind == kind
    config.build(cls.Params, {})
    for f in dataclasses.fields(cls.Params):
        assert f.metadata["doc"], f.name


def test_params_reject_bad_values():
    problems = config.Problems()
    params = SENSORS.get("ultrasonic").Params
    config.build(params, {"min_range_m": 1.0, "max_range_m": 0.5}, ("sonar",), problems)
    config.build(params, {"cone_deg": -3}, ("sonar",), problems)
    assert len(problems.lines) == 2
    assert "max_range_m" in problems.lines[0] and "sonar.cone_deg" in problems.lines[1]


def test_unknown_mount_link_is_a_user_error(session):
    world = make_world(session)
    with pytest.raises(UserError, match="did you mean 'front_tactile'"):
        make_sensor(world, "imu", link="front_tactil")


def test_ultrasonic_sees_wall_through_its_own_body(session):
    # Mounted inside the base, 0.1 m behind its front face: the rays first hit the robot.
    wall = add_box(session, (0.1 + 0.40 + 0.05, 0, 0.5), (0.05, 1.0, 1.0))
    world = make_world(session, obstacles=[wall])
    sonar = make_sensor(world, "ultrasonic", xyz=(0.1, 0, 0))
    reading = sonar.read(0.0)
    assert reading.values["hit"] is True
    assert reading.values["distance"] == pytest.approx(0.40, abs=0.01)


def test_ultrasonic_reports_no_hit_beyond_max_range(session):
    wall = add_box(session, (0.1 + 0.70 + 0.05, 0, 0.5), (0.05, 1.0, 1.0))
    world = make_world(session, obstacles=[wall])
    reading = make_sensor(world, "ultrasonic", {"max_range_m": 0.6}, xyz=(0.1, 0, 0)).read(0.0)
    assert reading.values == {"distance": 0.6, "hit": False}


def test_ultrasonic_cone_sees_off_axis_wall_nearer_than_its_axis(session):
    # A wall turned 10 deg: the nearest echo comes from the cone's edge, not its axis.
    yaw = math.radians(10)
    wall = p.createMultiBody(0, p.createCollisionShape(p.GEOM_BOX, halfExtents=(0.01, 1, 1)),
                             basePosition=(0.5, 0, 0.5),
                             baseOrientation=p.getQuaternionFromEuler([0, 0, yaw]))
    world = make_world(session, obstacles=[wall])
    params = {"cone_deg": 30, "n_rays": 200, "range_noise_std_m": 0.0}
    reading = make_sensor(world, "ultrasonic", params, xyz=(0.21, 0, 0)).read(0.0)
    perpendicular = (0.5 - 0.01 / math.cos(yaw) - 0.21) * math.cos(yaw)
    assert reading.values["distance"] == pytest.approx(perpendicular, abs=0.005)


def test_lidar_points_land_on_box_and_ground_never_on_robot(session):
    center, half = np.array([2.0, 0.5, 0.5]), np.array([0.25, 0.25, 0.5])
    box = add_box(session, center, half)
    world = make_world(session, obstacles=[box])
    lidar = make_sensor(world, "lidar", {"range_noise_std_m": 0.0}, xyz=(0, 0, 0))
    reading = lidar.read(0.0)
    assert reading.values["n_rays"] == 16 * 1800
    points = to_world(reading, reading.points.astype(np.float64))
    on_ground = np.abs(points[:, 2]) < 1e-3
    inside_box = np.all(np.abs(points - center) <= half + 1e-3, axis=1)
    on_box_face = inside_box & np.any(np.abs(np.abs(points - center) - half) < 1e-3, axis=1)
    assert on_box_face.sum() > 100
    assert np.all(on_ground | on_box_face)
    robot_box = np.all(np.abs(points - (0, 0, 0.5)) <= (0.25, 0.15, 0.2), axis=1)
    assert not robot_box.any()


@pytest.mark.parametrize("azimuths", [1024, 1800])
def test_lidar_batches_of_16384_rays_and_more_return_points(session, azimuths):
    world = make_world(session)
    params = {"n_beams": 16, "horizontal_resolution_deg": 360 / azimuths}
    reading = make_sensor(world, "lidar", params).read(0.0)
    assert reading.values["n_rays"] == 16 * azimuths
    assert reading.points.shape[0] > 16 * azimuths // 3  # the lower beams all hit the ground


def test_tof_depth_of_flat_wall(session):
    wall = add_box(session, (0.21 + 1.2 + 0.05, 0, 0.5), (0.05, 2.0, 2.0))
    world = make_world(session, obstacles=[wall])
    tof = make_sensor(world, "tof", {"width": 32, "height": 24, "range_noise_std_m": 0.0},
                      xyz=(0.21, 0, 0))
    reading = tof.read(0.0)
    assert reading.depth.shape == (24, 32) and reading.depth.dtype == np.float32
    np.testing.assert_allclose(reading.depth, 1.2, atol=1e-3)
    assert reading.points.shape == (32 * 24, 3)
    np.testing.assert_allclose(reading.points[:, 0], 1.2, atol=1e-3)


def test_tof_rows_run_top_down_and_columns_left_to_right(session):
    # A box up and to the left of the axis: only the top-left quadrant sees it nearby.
    box = add_box(session, (1.21, 0.4, 0.9), (0.05, 0.3, 0.3))
    world = make_world(session, obstacles=[box])
    reading = make_sensor(world, "tof", {"width": 16, "height": 12, "max_range_m": 1.5},
                          xyz=(0.21, 0, 0)).read(0.0)
    near = (reading.depth > 0) & (reading.depth < 1.1)
    assert near[:6, :8].any() and not near[6:, :].any() and not near[:, 8:].any()


def test_camera_depth_of_wall_and_red_box_in_the_centre(session):
    wall = add_box(session, (0.21 + 2.0 + 0.05, 0, 0.5), (0.05, 3.0, 3.0))
    red = add_box(session, (0.21 + 1.0 + 0.05, 0, 0.5), (0.05, 0.1, 0.1), rgba=(1, 0, 0, 1))
    world = make_world(session, obstacles=[wall, red])
    camera = make_sensor(world, "camera", {"width": 160, "height": 120, "hfov_deg": 60,
                                           "vfov_deg": 40, "depth_noise_std_m": 0.0},
                         xyz=(0.21, 0, 0))
    reading = camera.read(0.0)
    assert reading.image.shape == (120, 160, 3) and reading.image.dtype == np.uint8
    r, g, b = reading.image[60, 80].astype(int)
    assert r > 100 and r > 2 * g and r > 2 * b
    assert reading.depth[60, 80] == pytest.approx(1.0, abs=0.01)
    assert reading.depth[5, 5] == pytest.approx(2.0, abs=0.02)  # the wall, off the box
    assert reading.values["fx"] == pytest.approx(80 / math.tan(math.radians(30)))
    assert reading.values["fy"] == pytest.approx(60 / math.tan(math.radians(20)))


def test_camera_pixel_of_a_point_follows_the_intrinsics(session):
    # A small box 1 m ahead, 0.2 m left and 0.1 m up should appear at u = cx - fx*0.2, v = cy - fy*0.1.
    box = add_box(session, (1.21, 0.2, 0.6), (0.01, 0.01, 0.01), rgba=(0, 0, 1, 1))
    world = make_world(session, obstacles=[box])
    reading = make_sensor(world, "camera", {"width": 160, "height": 120, "hfov_deg": 60,
                                            "vfov_deg": 40}, xyz=(0.21, 0, 0)).read(0.0)
    r, g, b = np.moveaxis(reading.image.astype(int), -1, 0)
    v, u = np.argwhere((b > 100) & (b > 2 * r) & (b > 2 * g)).mean(axis=0) + 0.5
    values = reading.values
    assert u == pytest.approx(values["cx"] - values["fx"] * 0.2, abs=1.0)
    assert v == pytest.approx(values["cy"] - values["fy"] * 0.1, abs=1.0)


def test_tactile_free_space_then_pushed_box(session):
    world = make_world(session)
    tactile = make_sensor(world, "tactile")
    assert tactile.links == ("front_tactile",)
    step(world, 5)
    assert tactile.read(0.0).values == {"touched": {"front_tactile": False}, "any": False}
    pusher = add_box(session, (0.3, 0, 0.5), (0.04, 0.04, 0.04), mass=0.5)
    world.obstacle_ids.append(pusher)
    for _ in range(120):
        p.applyExternalForce(pusher, -1, (-10.0, 0, 4.905), (0.3, 0, 0.5), p.WORLD_FRAME)
        step(world, 1)
    reading = tactile.read(0.5)
    assert reading.values == {"touched": {"front_tactile": True}, "any": True}


def test_foot_contact_forces_carry_the_robot_weight(session):
    world = make_world(session, position=(0, 0, BASE_HALF[2] + FOOT_DROP + FOOT_RADIUS),
                       fixed=False)
    feet = make_sensor(world, "foot_contact", {"force_noise_std_n": 0.0})
    assert set(feet.links) == {"LF_foot", "RF_foot", "LH_foot", "RH_foot"}
    step(world, 240)
    values = feet.read(1.0).values
    assert sum(values["force"].values()) == pytest.approx(ROBOT_MASS * 9.81, rel=0.03)
    assert all(values["in_contact"].values())
    assert make_sensor(world, "tactile").read(1.0).values["any"] is False


def test_imu_at_rest_reads_gravity_reaction(session):
    world = make_world(session, position=(0, 0, BASE_HALF[2] + FOOT_DROP + FOOT_RADIUS),
                       fixed=False)
    step(world, 240)
    imu = make_sensor(world, "imu", xyz=(0.05, 0.02, 0.03))
    tilted = make_sensor(world, "imu", rpy=(math.pi / 2, 0, 0))
    for n, t in enumerate((1.0, 1.0 + 1 / 240)):
        if n:
            step(world, 1)
        upright, side = imu.read(t).values, tilted.read(t).values
        np.testing.assert_allclose(upright["linear_acceleration"], (0, 0, 9.81), atol=0.15)
        np.testing.assert_allclose(upright["angular_velocity"], 0, atol=0.02)
        np.testing.assert_allclose(side["linear_acceleration"], (0, 9.81, 0), atol=0.15)


def test_imu_measures_centripetal_acceleration(session):
    # A lone box spinning at w about z without gravity: a sensor r = 0.1 m off the axis feels
    # w^2 r towards the axis (-x in its own frame) and reads w on its z gyro.
    client, w = session["client"], 2.0
    p.setGravity(0, 0, 0, physicsClientId=client)
    box = add_box(session, (0, 0, 1.0), (0.2, 0.1, 0.05), mass=1.0)
    p.changeDynamics(box, -1, linearDamping=0, angularDamping=0, physicsClientId=client)
    p.resetBaseVelocity(box, (0, 0, 0), (0, 0, w), physicsClientId=client)
    world = World(client, box, None, {"base": -1}, {}, session["ground"], [])
    imu = make_sensor(world, "imu", {"accel_noise_std": 0.0, "gyro_noise_std": 0.0},
                      xyz=(0.1, 0, 0))
    imu.read(0.0)
    step(world, 1)
    values = imu.read(1 / 240).values
    np.testing.assert_allclose(values["linear_acceleration"], (-w * w * 0.1, 0, 0), atol=0.01)
    np.testing.assert_allclose(values["angular_velocity"], (0, 0, w), atol=1e-6)


def test_noise_is_reproducible_by_seed(session):
    wall = add_box(session, (0.8, 0, 0.5), (0.05, 1.0, 1.0))
    world = make_world(session, obstacles=[wall])
    params = {"range_noise_std_m": 0.01}

    def distances(seed):
        sonar = make_sensor(world, "ultrasonic", params, xyz=(0.21, 0, 0), seed=seed)
        return [sonar.read(0.1 * i).values["distance"] for i in range(5)]

    assert distances(1) == distances(1)
    assert distances(1) != distances(2)
    lidar_a, lidar_b = (make_sensor(world, "lidar", {"n_beams": 4}, seed=s) for s in (3, 3))
    np.testing.assert_array_equal(lidar_a.read(0).points, lidar_b.read(0).points)


def test_joint_state_names_and_positions(session):
    world = make_world(session)
    p.resetJointState(world.robot_id, world.joints["left_arm_joint"], 0.3)
    values = make_sensor(world, "joint_state").read(0.0).values
    assert set(values["position"]) == {"left_arm_joint", "right_arm_joint"}
    assert set(values["velocity"]) == set(values["torque"]) == set(values["position"])
    assert values["position"]["left_arm_joint"] == pytest.approx(0.3)
    assert values["position"]["right_arm_joint"] == pytest.approx(0.0)


def test_body_pose_reports_position_and_yaw(session):
    world = make_world(session, position=(1.0, -2.0, 0.5), yaw=0.7)
    values = make_sensor(world, "body_pose").read(0.0).values
    assert values["position"] == pytest.approx([1.0, -2.0, 0.5], abs=1e-6)
    assert values["yaw"] == pytest.approx(0.7, abs=1e-6)
    assert values["roll"] == pytest.approx(0.0, abs=1e-6)
    assert values["linear_velocity"] == pytest.approx([0, 0, 0], abs=1e-9)


def test_contact_sensors_share_one_query_per_step_and_see_each_new_step(session, monkeypatch):
    calls = []
    query = p.getContactPoints
    monkeypatch.setattr(p, "getContactPoints", lambda *a, **k: calls.append(1) or query(*a, **k))
    world = make_world(session, position=(0, 0, 0.5), fixed=False)  # in the air: no contacts yet
    feet = make_sensor(world, "foot_contact", {"force_noise_std_n": 0.0})
    plates = make_sensor(world, "tactile")
    world.step = 0
    assert not any(feet.read(0.0).values["in_contact"].values()) and plates.read(0.0).values["any"] is False
    assert len(calls) == 1  # both sensors, one query
    step(world, 480)  # fallen onto its feet
    world.step = 480
    values = feet.read(2.0).values
    assert len(calls) == 2
    assert sum(values["force"].values()) == pytest.approx(ROBOT_MASS * 9.81, rel=0.05)
    world.step = None  # outside the loop every read queries
    feet.read(2.0)
    plates.read(2.0)
    assert len(calls) == 4
