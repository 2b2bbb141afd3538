"""A real log's frames: every frame_id resolves to world through /tf_static and /tf, the tree
puts the body and the sensors where the simulator had them, and /robot/model follows the links."""

import numpy as np
import pytest

from legbot.analysis.frames import FrameTree
from legbot.recording import channels
from legbot.recording.reader import open_log
from legbot.recording.robot_model import robot_model
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

from conftest import SCENARIOS


def _frame_ids(message):
    """Every frame_id / parent / child frame name inside a decoded foxglove message."""
    found = set()
    for field, value in message.ListFields():
        if field.name in ("frame_id", "parent_frame_id", "child_frame_id"):
            found.add(value)
        elif field.type == field.TYPE_MESSAGE:
            items = [value] if hasattr(value, "ListFields") else value
            for item in items:
                found |= _frame_ids(item)
    return found


@pytest.fixture(scope="module")
def demo_log(tmp_path_factory):
    """The demo scenario (every sensor family, camera and LiDAR included) for 0.2 s."""
    path = tmp_path_factory.mktemp("frames") / "demo.mcap"
    run_scenario(load_scenario(SCENARIOS / "demo.yaml", ["duration_s=0.2"]), path)
    return open_log(path)


def test_every_frame_id_in_a_real_log_resolves_to_world(demo_log):
    tree, used = FrameTree(), set()
    for topic, _, payload in demo_log.messages():
        if hasattr(payload, "ListFields"):
            used |= _frame_ids(payload)
        if topic in (channels.TF.topic, channels.TF_STATIC.topic):
            tree.add(payload)
    assert {"world", "base", "camera", "lidar", "sonar", "LF_foot"} <= used
    unresolved = {frame: tree.chain(frame) for frame in used if tree.root(frame) != "world"}
    assert unresolved == {}
    # a tree as robot_state_publisher builds it: the body hangs from world, a foot from its tibia
    assert tree.parent["base"] == "world"
    assert tree.chain("LF_foot")[:3] == ["LF_foot", "LF_tibia", "LF_femur"]
    assert tree.parent["camera"] == "base"


def test_tree_puts_body_and_sensors_where_the_simulator_had_them(demo_log):
    tree = FrameTree()
    pose = lidar = None
    for topic, t, payload in demo_log.messages([channels.TF_STATIC.topic, channels.TF.topic,
                                                channels.POSE.topic, "/sensors/lidar"]):
        if t > 0:
            break
        if topic == channels.POSE.topic:
            pose = payload.pose.position
        elif topic == "/sensors/lidar":
            lidar = payload
        else:
            tree.add(payload)
    np.testing.assert_allclose(tree.position("base"), [pose.x, pose.y, pose.z], atol=1e-6)
    np.testing.assert_allclose(tree.position("lidar"), lidar["position"], atol=1e-6)
    rotation = tree.matrix_in_root("lidar")[:3, :3]
    x, y, z, w = lidar["orientation"]
    expected = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    np.testing.assert_allclose(rotation, expected, atol=1e-6)


def test_robot_model_draws_every_visual_link_in_its_own_frame(demo_log):
    (_, _, model), = demo_log.messages([channels.ROBOT_MODEL.topic])
    entities = {e.frame_id: e for e in model.entities}
    assert all(e.frame_locked for e in entities.values())
    base = entities["base"]
    assert len(base.cubes) == 1 and base.cubes[0].size.x > 0
    assert len(entities["LF_foot"].spheres) == 1


def test_robot_model_reads_colours_and_origins_from_the_urdf(tmp_path):
    urdf = tmp_path / "r.urdf"
    urdf.write_text("""<robot name="r"><material name="blue"><color rgba="0 0 1 1"/></material>
      <link name="a"><visual><origin xyz="0.1 0 0.2" rpy="0 0 1.5707963"/>
        <geometry><cylinder radius="0.05" length="0.3"/></geometry><material name="blue"/></visual></link>
      <link name="b"><visual><geometry><mesh filename="missing.stl"/></geometry></visual></link>
      <link name="c"/></robot>""")
    update, skipped = robot_model(urdf)
    (entity,) = [e for e in update.entities if e.id == "link/a"]
    cylinder = entity.cylinders[0]
    assert (cylinder.size.x, cylinder.size.z) == pytest.approx((0.1, 0.3))
    assert (cylinder.pose.position.x, cylinder.pose.position.z) == pytest.approx((0.1, 0.2))
    assert cylinder.pose.orientation.z == pytest.approx(np.sin(np.pi / 4), abs=1e-6)
    assert (cylinder.color.b, cylinder.color.r) == (1.0, 0.0)
    assert skipped == ["b"]  # a mesh file that is not there is reported, not drawn
    assert [e.id for e in update.entities] == ["link/a", "link/b"]


def test_batched_frame_positions_are_the_trees_positions_bit_for_bit(demo_log):
    from legbot.analysis.frames import frame_positions

    messages = list(demo_log.messages([channels.TF_STATIC.topic, channels.TF.topic]))
    feet = ["LF_foot", "RH_foot", "base", "lidar"]
    tree, expected = FrameTree(), {frame: [] for frame in feet}
    for topic, _, message in messages:  # the tree composed after each /tf message, one sample at a time
        tree.add(message)
        if topic == channels.TF.topic:
            for frame in feet:
                expected[frame].append(tree.position(frame))
    found = frame_positions(messages, feet)
    assert all(found[frame][1].tobytes() == np.array(expected[frame]).tobytes() for frame in feet)
    assert len(found["LF_foot"][0]) == len(expected["LF_foot"]) > 5
