"""Cost of transport of a run from its log alone: the joints' mechanical work over weight x distance.

CoT = sum over samples and joints of |tau * omega| dt / (m g d): ``tau`` and ``omega`` from the
log's joint_state sensor (/sensors/<name>, values "torque" and "velocity" by joint, wheels
included), ``m`` the robot's mass summed over the links of the URDF attached to the log, ``d``
the distance covered (the caller's choice; the benchmark uses the body's net displacement).
Each sample's power is held until the next sample (the sensor's rate sets dt).
"""

import xml.etree.ElementTree as ET

import numpy as np

from legbot.recording import channels
from legbot.recording.reader import open_log

GRAVITY_MPS2 = 9.81
MIN_DISTANCE_M = 0.01  # below this the robot did not move: no finite cost of transport


def urdf_mass_kg(log):
    """Total mass (kg) of the robot URDF attached to ``log`` (a LogReader), or None without one."""
    for attachment in log.attachments:
        if attachment.name.endswith(".urdf") or attachment.media_type == "application/xml":
            root = ET.fromstring(attachment.data)
            return sum(float(mass.get("value", 0.0)) for mass in root.iter("mass"))
    return None


def joint_state_topic(log):
    """The /sensors/<name> topic of the log's first joint_state sensor, or None."""
    sensors = log.scenario().get("sensors") or []
    for sensor in sensors:
        if isinstance(sensor, dict) and sensor.get("type") == "joint_state" and sensor.get("name"):
            return channels.SENSOR_VALUES.topic_for(sensor["name"])
    return None


def mechanical_work_j(times, powers_w):
    """Work (J) of power samples ``powers_w`` (W) at ``times`` (s), each held until the next."""
    times, powers = np.asarray(times, dtype=float), np.asarray(powers_w, dtype=float)
    if len(times) < 2:
        return 0.0
    return float(np.sum(powers[:-1] * np.diff(times)))


def cost_of_transport(log_path, distance_m):
    """{"cost_of_transport", "work_j", "mass_kg", "distance_m", "topic"} of the run at
    ``log_path`` over ``distance_m`` (m); "cost_of_transport" is None when the robot moved less
    than MIN_DISTANCE_M. None when the log has no joint_state sensor or no URDF."""
    log = open_log(log_path)
    topic, mass = joint_state_topic(log), urdf_mass_kg(log)
    if topic is None or not mass:
        return None
    times, powers = [], []
    for _, t, values in log.messages([topic]):
        torque, velocity = values.get("torque") or {}, values.get("velocity") or {}
        times.append(t)
        powers.append(sum(abs((torque[j] or 0.0) * (velocity.get(j) or 0.0)) for j in torque))
    work = mechanical_work_j(times, powers)
    cot = work / (mass * GRAVITY_MPS2 * distance_m) if distance_m >= MIN_DISTANCE_M else None
    return {"cost_of_transport": cot, "work_j": work, "mass_kg": mass, "distance_m": distance_m, "topic": topic}
