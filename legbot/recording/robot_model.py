"""The robot's visual geometry as a foxglove.SceneUpdate that follows /tf (channel /robot/model).

One entity per URDF link (id ``link/<name>``, frame_id = the link, ``frame_locked``), holding
the link's <visual> shapes at their URDF origins: box -> cube, cylinder -> cylinder (both along
z), sphere -> sphere, mesh -> a model primitive carrying the mesh file's bytes. Foxglove's 3D
panel then draws the robot wherever /tf puts its links, with no URDF layer to configure.
"""

import pathlib
import xml.etree.ElementTree as ET

import pybullet as p
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate

_DEFAULT_RGBA = (0.7, 0.7, 0.7, 1.0)
_MESH_MEDIA_TYPES = {".stl": "model/stl", ".obj": "model/obj", ".dae": "model/vnd.collada+xml",
                     ".glb": "model/gltf-binary"}


def _floats(text, default):
    return tuple(float(v) for v in text.split()) if text else default


def _materials(root):
    """Material name -> RGBA of the URDF's top-level <material> elements."""
    colours = {}
    for material in root.findall("material"):
        colour = material.find("color")
        if colour is not None:
            colours[material.get("name")] = _floats(colour.get("rgba"), _DEFAULT_RGBA)
    return colours


def _rgba(visual, colours):
    material = visual.find("material")
    if material is None:
        return _DEFAULT_RGBA
    colour = material.find("color")
    if colour is not None:
        return _floats(colour.get("rgba"), _DEFAULT_RGBA)
    return colours.get(material.get("name"), _DEFAULT_RGBA)


def _set_pose(pose, origin):
    xyz = _floats(origin.get("xyz"), (0.0, 0.0, 0.0)) if origin is not None else (0.0, 0.0, 0.0)
    rpy = _floats(origin.get("rpy"), (0.0, 0.0, 0.0)) if origin is not None else (0.0, 0.0, 0.0)
    pose.position.x, pose.position.y, pose.position.z = xyz
    q = pose.orientation
    q.x, q.y, q.z, q.w = p.getQuaternionFromEuler(rpy)


def _add_shape(entity, geometry, origin, rgba, urdf_dir):
    """Add the primitive of one <geometry> to ``entity``; False for a shape it cannot draw."""
    shape = next(iter(geometry), None)
    if shape is None:
        return False
    if shape.tag == "box":
        primitive = entity.cubes.add()
        primitive.size.x, primitive.size.y, primitive.size.z = _floats(shape.get("size"), (0.0,) * 3)
    elif shape.tag == "cylinder":
        primitive = entity.cylinders.add(bottom_scale=1.0, top_scale=1.0)
        diameter = 2.0 * float(shape.get("radius"))
        primitive.size.x, primitive.size.y, primitive.size.z = diameter, diameter, float(shape.get("length"))
    elif shape.tag == "sphere":
        primitive = entity.spheres.add()
        diameter = 2.0 * float(shape.get("radius"))
        primitive.size.x = primitive.size.y = primitive.size.z = diameter
    elif shape.tag == "mesh":
        path = urdf_dir / shape.get("filename", "").removeprefix("file://")
        media_type = _MESH_MEDIA_TYPES.get(path.suffix.lower())
        if media_type is None or not path.is_file():
            return False
        primitive = entity.models.add(media_type=media_type, data=path.read_bytes())
        primitive.scale.x, primitive.scale.y, primitive.scale.z = _floats(shape.get("scale"), (1.0,) * 3)
    else:
        return False
    _set_pose(primitive.pose, origin)
    primitive.color.r, primitive.color.g, primitive.color.b, primitive.color.a = rgba
    return True


def robot_model(urdf_path, ns=0):
    """(SceneUpdate of every link's visuals, names of links with a visual it could not draw)."""
    urdf_path = pathlib.Path(urdf_path)
    root = ET.parse(urdf_path).getroot()
    colours = _materials(root)
    message = SceneUpdate()
    skipped = []
    for link in root.iter("link"):
        visuals = link.findall("visual")
        if not visuals:
            continue
        name = link.get("name")
        entity = message.entities.add(frame_id=name, id=f"link/{name}", frame_locked=True)
        entity.timestamp.seconds, entity.timestamp.nanos = divmod(ns, 1_000_000_000)
        for visual in visuals:
            geometry = visual.find("geometry")
            if geometry is None or not _add_shape(entity, geometry, visual.find("origin"),
                                                  _rgba(visual, colours), urdf_path.parent):
                skipped.append(name)
    return message, skipped
