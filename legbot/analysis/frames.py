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


def _numbers(tf):
    """(x, y, z, w, tx, ty, tz): a FrameTransform's rotation quaternion and translation."""
    r, p = tf.rotation, tf.translation
    return r.x, r.y, r.z, r.w, p.x, p.y, p.z


def _matrices(numbers):
    """(N, 4, 4) matrices of N FrameTransforms' _numbers: _matrix's products and sums, the
    same IEEE operations elementwise, so the same bits."""
    x, y, z, w, tx, ty, tz = np.array(numbers, dtype=float).reshape(-1, 7).T
    m = np.zeros((len(numbers), 4, 4))
    m[:, 0, 0], m[:, 0, 1], m[:, 0, 2] = 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)
    m[:, 1, 0], m[:, 1, 1], m[:, 1, 2] = 2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)
    m[:, 2, 0], m[:, 2, 1], m[:, 2, 2] = 2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)
    m[:, 0, 3], m[:, 1, 3], m[:, 2, 3], m[:, 3, 3] = tx, ty, tz, 1.0
    return m


def _chain_positions(chains):
    """(N, 3) root-frame positions of N chains of FrameTransforms' _numbers (leaf first), composed as
    FrameTree.matrix_in_root does (m = local @ m from the leaf up, starting at the identity),
    one stacked matmul per chain level instead of one 4x4 product per sample and level."""
    positions = np.empty((len(chains), 3))
    by_length = {}
    for i, chain in enumerate(chains):
        by_length.setdefault(len(chain), []).append(i)
    for length, rows in by_length.items():
        m = np.tile(np.eye(4), (len(rows), 1, 1))
        for level in range(length):
            m = _matrices([chains[i][level] for i in rows]) @ m
        positions[rows] = m[:, :3, 3]
    return positions


def frame_positions(messages, frames):
    """Frame -> (times (N,) s, positions (N, 3) m in world) after each /tf message.

    ``messages``: (topic, t s, FrameTransforms) in log order from /tf_static and /tf; a frame
    is sampled at every /tf message once it resolves to ``world``. The same numbers as
    FrameTree.position after each message, with the matrix products batched (_chain_positions).
    """
    parent, latest, numbers = {}, {}, {}  # child -> parent frame, latest transform, its _numbers
    tree = FrameTree()
    tree.parent = parent  # chain() and root() walk the same parents
    samples = {frame: ([], []) for frame in frames}
    for topic, t, message in messages:
        for tf in message.transforms:
            parent[tf.child_frame_id] = tf.parent_frame_id
            latest[tf.child_frame_id] = tf
        numbers.clear()  # read from a transform when a chain first needs it
        if topic != channels.TF.topic:
            continue
        for frame in frames:
            if frame in parent:
                chain = tree.chain(frame)
                if chain[-1] == "world":
                    for link in chain[:-1]:
                        if link not in numbers:
                            numbers[link] = _numbers(latest[link])
                    samples[frame][0].append(t)
                    samples[frame][1].append([numbers[link] for link in chain[:-1]])
    return {frame: (np.array(ts, dtype=float), _chain_positions(chains).reshape(-1, 3))
            for frame, (ts, chains) in samples.items() if ts}


def log_frame_positions(log, frames):
    """frame_positions of an open log's /tf_static and /tf, computed once per log and list of
    frames (collisions and gaits both ask for the feet); the arrays are shared, not copies."""
    def compute():
        return frame_positions(log.messages((channels.TF_STATIC.topic, channels.TF.topic)), frames)
    return log.derived(("frame_positions", tuple(frames)), compute)
