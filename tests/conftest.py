"""Shared test helpers: paths, a small scenario writer and a robot loaded bare in PyBullet."""

import contextlib
import fcntl
import json
import pathlib
import shutil
import subprocess

import pytest
import yaml

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
JS_DIR = ROOT / "tests" / "js"


@contextlib.contextmanager
def fixed_base_robot(urdf_path):
    """A URDF loaded with a fixed base in a fresh PyBullet DIRECT client:
    (client, body id, link name -> index, joint name -> index); disconnected afterwards."""
    import pybullet as p

    client = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(str(urdf_path), [0, 0, 0], useFixedBase=True, physicsClientId=client)
        links, joints = {}, {}
        for i in range(p.getNumJoints(body, physicsClientId=client)):
            info = p.getJointInfo(body, i, physicsClientId=client)
            links[info[12].decode()], joints[info[1].decode()] = i, i
        yield client, body, links, joints
    finally:
        p.disconnect(client)


def posed_feet(card, robot, rng, spread):
    """Put ``robot`` (from fixed_base_robot) in the card's neutral stance plus uniform noise of
    +-``spread`` rad per joint; yields (leg, joint angles by name, PyBullet foot position)."""
    import numpy as np
    import pybullet as p

    client, body, links, joints = robot
    angles = {n: a + rng.uniform(-spread, spread) for n, a in card.neutral_joint_positions().items()}
    for name, angle in angles.items():
        p.resetJointState(body, joints[name], angle, physicsClientId=client)
    for leg in card.legs:
        state = p.getLinkState(body, links[leg.foot_link], computeForwardKinematics=True, physicsClientId=client)
        yield leg, angles, np.array(state[4])


@pytest.fixture
def write_yaml(tmp_path):
    """Write a mapping (or raw text) to tmp_path/<name> and return the path."""
    def write(content, name="scenario.yaml"):
        path = tmp_path / name
        path.write_text(content if isinstance(content, str) else yaml.safe_dump(content, sort_keys=False))
        return path
    return write


@pytest.fixture(scope="session")
def mcap_core_report():
    """Read an MCAP file with @mcap/core (the TypeScript reader Foxglove uses) via
    tests/js/mcap_check.mjs; returns its JSON report. Skips without Node.js."""
    if shutil.which("node") is None:
        pytest.skip("node is not on PATH; the @mcap/core check needs Node.js")
    npm = shutil.which("npm")
    # `make test` runs the suite in two pytest-xdist workers: one installs, the other waits.
    with open(JS_DIR / ".npm-install.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not (JS_DIR / "node_modules" / "@mcap" / "core").is_dir():
            if npm is None:
                pytest.skip("npm is not on PATH; cannot install @mcap/core")
            subprocess.run([npm, "ci", "--no-audit", "--no-fund"], cwd=JS_DIR, check=True,
                           capture_output=True, timeout=300)

    def read(path):
        out = subprocess.run(["node", str(JS_DIR / "mcap_check.mjs"), str(path)], check=True,
                             capture_output=True, text=True, timeout=60).stdout
        return json.loads(out)
    return read
