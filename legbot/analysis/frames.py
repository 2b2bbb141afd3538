"""World poses of logged frames from /tf_static and /tf (a parent -> child transform tree).

A log's transforms form a tree rooted at ``world``: world -> base link, link -> link per joint,
mount link -> sensor. ``FrameTree`` keeps the latest transform of every child frame and
composes the chain up to the root.
"""

import numpy as np

from legbot.recording import channels


def _matrix(tf):
    """4x4 homogeneous matrix of a foxglove FrameTransform."""
    x, y, z, w = tf.rotation.x, tf.rotation.y, tf.rotation.z, tf.rotation.w
    m = np.eye(4)
    m[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                 [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                 [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    m[:3, 3] = tf.translation.x, tf.translation.y, tf.translation.z
    return m


class FrameTree:
    """The latest parent and transform of every frame seen in FrameTransforms messages."""

    def __init__(self):
        self.parent = {}
        self._local = {}

    def add(self, message):
        """Take in every transform of a foxglove.FrameTransforms message."""
        for tf in message.transforms:
            self.parent[tf.child_frame_id] = tf.parent_frame_id
            self._local[tf.child_frame_id] = _matrix(tf)

    def chain(self, frame):
        """Frames from ``frame`` up to its root, both included (the root has no parent)."""
        chain = [frame]
        while chain[-1] in self.parent:
            if self.parent[chain[-1]] in chain:
                raise ValueError(f"frame {frame!r}: the transforms form a cycle through {chain[-1]!r}")
            chain.append(self.parent[chain[-1]])
        return chain

    def root(self, frame):
        """The root frame ``frame`` hangs from (itself when it has no parent)."""
        return self.chain(frame)[-1]

    def matrix_in_root(self, frame):
        """4x4 pose of ``frame`` in its root frame (identity for the root itself)."""
        m = np.eye(4)
        for link in self.chain(frame)[:-1]:
            m = self._local[link] @ m
        return m

    def position(self, frame):
        """(3,) position (m) of ``frame``'s origin in its root frame."""
        return self.matrix_in_root(frame)[:3, 3]


def frame_positions(messages, frames):
    """Frame -> (times (N,) s, positions (N, 3) m in world) after each /tf message.

    ``messages``: (topic, t s, FrameTransforms) in log order from /tf_static and /tf; a frame
    is sampled at every /tf message once it resolves to ``world``.
    """
    tree = FrameTree()
    samples = {frame: ([], []) for frame in frames}
    for topic, t, message in messages:
        tree.add(message)
        if topic != channels.TF.topic:
            continue
        for frame in frames:
            if frame in tree.parent and tree.root(frame) == "world":
                samples[frame][0].append(t)
                samples[frame][1].append(tree.position(frame))
    return {frame: (np.array(ts, dtype=float), np.array(ps, dtype=float).reshape(-1, 3))
            for frame, (ts, ps) in samples.items() if ts}
