"""Building the PyBullet world of a scenario: ground, obstacles and the robot at its start pose."""

import math

import numpy as np
import pybullet as p

from legbot.errors import UserError
from legbot.sim.world import World


def _ellipsoid_mesh(size, rings=8, segments=16):
    """Vertices and triangle indices of an ellipsoid with full extents ``size`` (m)."""
    a, b, c = (s / 2 for s in size)
    vertices = [(0.0, 0.0, c)]
    for i in range(1, rings):
        theta = math.pi * i / rings
        for j in range(segments):
            phi = 2 * math.pi * j / segments
            vertices.append((a * math.sin(theta) * math.cos(phi), b * math.sin(theta) * math.sin(phi),
                             c * math.cos(theta)))
    vertices.append((0.0, 0.0, -c))
    indices = []
    bottom = len(vertices) - 1
    for j in range(segments):
        indices += [0, 1 + j, 1 + (j + 1) % segments]
    for i in range(rings - 2):
        row, nxt = 1 + i * segments, 1 + (i + 1) * segments
        for j in range(segments):
            k = (j + 1) % segments
            indices += [row + j, nxt + j, nxt + k, row + j, nxt + k, row + k]
    last = 1 + (rings - 2) * segments
    for j in range(segments):
        indices += [bottom, last + (j + 1) % segments, last + j]
    return vertices, indices


def _obstacle_shapes(obstacle, client):
    """(collision shape id, visual shape id) of one scenario obstacle."""
    sx, sy, sz = obstacle.size
    if obstacle.type == "box":
        half = [sx / 2, sy / 2, sz / 2]
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=obstacle.color, physicsClientId=client)
    elif obstacle.type == "cylinder":
        col = p.createCollisionShape(p.GEOM_CYLINDER, radius=sx / 2, height=sz, physicsClientId=client)
        vis = p.createVisualShape(p.GEOM_CYLINDER, radius=sx / 2, length=sz, rgbaColor=obstacle.color,
                                  physicsClientId=client)
    else:  # ellipsoid: PyBullet has no such primitive; a convex hull of a fine mesh stands in
        vertices, indices = _ellipsoid_mesh(obstacle.size)
        col = p.createCollisionShape(p.GEOM_MESH, vertices=vertices, physicsClientId=client)
        vis = p.createVisualShape(p.GEOM_MESH, vertices=vertices, indices=indices, rgbaColor=obstacle.color,
                                  physicsClientId=client)
    return col, vis


PARKED_Z_M = -50.0  # a sudden obstacle waits this far below the ground until it appears


def obstacle_pose(obstacle, parked=False):
    """(position, quaternion) of a scenario obstacle in place, or parked below the ground."""
    x, y = obstacle.position
    z = PARKED_Z_M if parked else obstacle.center_z
    return [x, y, z], p.getQuaternionFromEuler([0, 0, math.radians(obstacle.yaw_deg)])


def add_obstacles(obstacles, client):
    """Create every obstacle (a sudden one parked below the ground); returns their body ids in
    scenario order."""
    ids = []
    for obstacle in obstacles:
        col, vis = _obstacle_shapes(obstacle, client)
        position, orientation = obstacle_pose(obstacle, parked=obstacle.appear_at_s is not None)
        body = p.createMultiBody(baseMass=obstacle.mass_kg, baseCollisionShapeIndex=col,
                                 baseVisualShapeIndex=vis, basePosition=position,
                                 baseOrientation=orientation, physicsClientId=client)
        p.changeDynamics(body, -1, lateralFriction=obstacle.friction, physicsClientId=client)
        ids.append(body)
    return ids


def add_ground(terrain, client):
    """A flat, infinite ground plane at z = 0 with the terrain's friction."""
    col = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=client)
    # PyBullet draws no plane visuals: a thin 100 m square just below z = 0 shows the ground to cameras
    vis = p.createVisualShape(p.GEOM_BOX, halfExtents=[50, 50, 0.0005], visualFramePosition=[0, 0, -0.0005],
                              rgbaColor=[0.85, 0.85, 0.85, 1], physicsClientId=client)
    ground = p.createMultiBody(0, col, vis, physicsClientId=client)
    p.changeDynamics(ground, -1, lateralFriction=terrain.friction, restitution=terrain.restitution,
                     physicsClientId=client)
    return ground


def _name_maps(robot_id, client):
    base = p.getBodyInfo(robot_id, physicsClientId=client)[0].decode()
    links, joints = {base: -1, "base": -1}, {}  # "base" always names the root link
    for index in range(p.getNumJoints(robot_id, physicsClientId=client)):
        info = p.getJointInfo(robot_id, index, physicsClientId=client)
        links[info[12].decode()] = index
        if info[2] != p.JOINT_FIXED:
            joints[info[1].decode()] = index
    return links, joints


def add_robot(card, start, client):
    """Load the robot URDF standing in its neutral posture at the start pose; a UserError when
    PyBullet refuses a URDF that legbot's checks passed (a package:// mesh it cannot find, say)."""
    yaw = math.radians(start.yaw_deg)
    orientation = p.getQuaternionFromEuler([0, 0, yaw])
    try:
        robot_id = p.loadURDF(str(card.urdf_path), [start.x, start.y, card.standing_height_m], orientation,
                              flags=p.URDF_USE_INERTIA_FROM_FILE, physicsClientId=client)
    except p.error as exc:
        raise UserError(f"{card.urdf_path}: PyBullet cannot load the URDF ({exc}); check the mesh files it "
                        f"names (package:// ones are not checked before the run)") from None
    links, joints = _name_maps(robot_id, client)
    for name, angle in card.neutral_joint_positions().items():
        if name not in joints:
            raise UserError(f"{card.urdf_path}: joint {name!r} named by the robot card is not in the URDF")
        p.resetJointState(robot_id, joints[name], angle, physicsClientId=client)
    return robot_id, links, joints


def build_world(scenario, card):
    """A new PyBullet DIRECT session holding the scenario's world; returns a World."""
    client = p.connect(p.DIRECT)
    physics = scenario.physics
    try:
        p.setPhysicsEngineParameter(fixedTimeStep=physics.timestep_s, numSolverIterations=physics.solver_iterations,
                                    deterministicOverlappingPairs=1, physicsClientId=client)
        p.setGravity(0, 0, -physics.gravity_mps2, physicsClientId=client)
        ground = add_ground(scenario.terrain, client)
        obstacle_ids = add_obstacles(scenario.obstacles, client)
        robot_id, links, joints = add_robot(card, scenario.robot.start, client)
    except BaseException:
        p.disconnect(client)  # a sweep runs on in this process
        raise
    return World(client=client, robot_id=robot_id, card=card, links=links, joints=joints, ground_id=ground,
                 obstacle_ids=obstacle_ids)


def base_state(world):
    """Base position (m), quaternion (x, y, z, w) and roll, pitch, yaw (rad) in the world frame."""
    position, orientation = world.base_com_pose()
    return np.array(position), orientation, p.getEulerFromQuaternion(orientation)
