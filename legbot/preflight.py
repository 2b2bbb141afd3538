"""What `legbot run` would refuse, found before any world is built (no PyBullet).

`legbot validate` and `legbot run` both call ``check_runnable`` after loading a scenario, so
they print the same one-line errors. It checks, in order: the robot card and its URDF load and
the mesh files the URDF names exist; every sensor mounts on a link of the robot and its name
is not a link name (it becomes a frame in /tf_static); each sensor type's own ``check`` (e.g.
the contact links it senses); the controller class's ``check`` (the sensor kinds it needs, then
whatever its constructor refuses for this robot and these parameters: legs, reach, links).
New sensor types and controllers plug in by overriding ``check`` (or just by raising
UserError in a constructor that does not call PyBullet).
"""

import math
import os
import pathlib
from legbot.errors import UserError
from legbot.legs.urdf_file import read_urdf
from legbot.robots import load_robot
from legbot.yamlio import file_problem

#: Throughput of this kind of machine (2 cores; PLATFORM-FACTS.md): PyBullet rayTestBatch and
#: TinyRenderer RGB-D frames. Used only for the cost estimate line.
RAYS_PER_WALL_S = 0.9e6
PIXELS_PER_WALL_S = 1.6e6
#: The estimate is printed when the sensors alone need more wall time than this per sim second.
SLOW_WALL_S_PER_SIM_S = 0.5
#: Most rays one read of one sensor may cast: the largest ToF grid (1024 x 1024). Generous for
#: real sensors (a VLP-16 casts 16 x 1,800 = 28,800 per scan, a 128-beam lidar at 0.1 deg
#: 460,800) while a scan's direction and hit arrays stay below ~100 MB; a finer lidar
#: resolution would otherwise make `run` try to allocate tens of GiB.
MAX_RAYS_PER_READ = 1024 * 1024


def robot_links(urdf_path):
    """Every link name of the URDF at ``urdf_path``, plus the alias "base" of the root link."""
    root = read_urdf(urdf_path)
    return ["base"] + [link.get("name") for link in root.iter("link") if link.get("name") != "base"]


def missing_meshes(urdf_path):
    """Problem lines for mesh files the URDF names (relative or file://) that do not exist, are
    no regular file (a FIFO would block PyBullet) or are empty (PyBullet loads no shape from one)."""
    urdf_path = pathlib.Path(urdf_path)
    problems = []
    for mesh in read_urdf(urdf_path).iter("mesh"):
        name = mesh.get("filename", "")
        if "://" in name.removeprefix("file://"):
            continue  # package:// and other URIs are resolved by PyBullet's search path
        path = urdf_path.parent / name.removeprefix("file://")
        problem = file_problem(path)
        if problem is None and os.path.getsize(path) == 0:
            problem = "expected a mesh, found an empty file"
        if problem is not None:
            problems.append(f"{urdf_path}: mesh filename {name!r}: {problem}")
    return problems


def _sensor_problems(scenario, card, links):
    """One line per sensor of ``scenario`` that robot ``card`` (link names ``links``) cannot carry."""
    import legbot.sensors  # noqa: F401  (registers every sensor type)
    from legbot.sensors.base import SENSORS

    problems = []
    for spec in scenario.sensors:
        where = f"{scenario.source}: sensors.{spec.position}"
        if spec.link not in links:
            problems.append(f"{where}.link: robot has no link {spec.link!r}; expected one of {', '.join(links)}")
        if spec.name in links:
            problems.append(f"{where}.name: {spec.name!r} is a link of the robot; a sensor's name is its frame "
                            f"in /tf_static, so pick another")
        found = SENSORS.get(spec.type).check(spec.name, spec.params, card.name, links)
        problems += [f"{scenario.source}: {line}" for line in found]
    return problems + load_problems(scenario)


def _rays_per_read(sensor_type, params):
    """Rays one read casts (inf when the parameters make the count overflow)."""
    try:
        return sensor_type.load(params).get("rays", 0)
    except OverflowError:  # e.g. a resolution so small that fov / resolution is inf
        return math.inf


def load_problems(scenario):
    """One line per sensor of ``scenario`` whose one read would cast more than MAX_RAYS_PER_READ rays."""
    import legbot.sensors  # noqa: F401
    from legbot.sensors.base import SENSORS

    problems = []
    for spec in scenario.sensors:
        rays = _rays_per_read(SENSORS.get(spec.type), spec.params)
        if rays > MAX_RAYS_PER_READ:
            problems.append(f"{scenario.source}: sensors.{spec.position}: rays per read: expected at most "
                            f"{MAX_RAYS_PER_READ:,} (a VLP-16 casts 28,800), found {rays:,.0f}; "
                            f"coarsen the {spec.type}'s resolution")
    return problems


def check_runnable(scenario):
    """Raise a UserError with one line per problem that would stop ``scenario`` from running."""
    import legbot.methods  # noqa: F401  (registers every controller)
    from legbot.methods.base import CONTROLLERS

    card = load_robot(scenario.robot.name)
    links = robot_links(card.urdf_path)
    problems = missing_meshes(card.urdf_path) + _sensor_problems(scenario, card, links)
    problems += CONTROLLERS.get(scenario.controller.name).check(scenario, card)
    if problems:
        raise UserError(problems)


def sensor_cost(scenario):
    """(rays per simulated s, pixels per simulated s, wall s per simulated s) of the sensors;
    a UserError (load_problems) when a sensor casts more rays per read than a run can hold."""
    import legbot.sensors  # noqa: F401
    from legbot.sensors.base import SENSORS

    problems = load_problems(scenario)
    if problems:
        raise UserError(problems)
    rays = pixels = 0.0
    for spec in scenario.sensors:
        load = SENSORS.get(spec.type).load(spec.params)
        rays += load.get("rays", 0) * spec.rate_hz
        pixels += load.get("pixels", 0) * spec.rate_hz
    return rays, pixels, rays / RAYS_PER_WALL_S + pixels / PIXELS_PER_WALL_S


def cost_line(scenario):
    """A one-line cost estimate when the sensors will be slow, else None."""
    rays, pixels, wall = sensor_cost(scenario)
    if wall <= SLOW_WALL_S_PER_SIM_S:
        return None
    return (f"{scenario.source}: cost: the sensors cast {rays:,.0f} rays and render {pixels:,.0f} "
            f"pixels per simulated second, about {wall:.1f} s of wall time per simulated second on 2 cores "
            f"(at best {1 / wall:.2f}x real time; {scenario.duration_s:g} s takes >= "
            f"{math.ceil(wall * scenario.duration_s):,} s); lower rate_hz or the resolution to go faster")
