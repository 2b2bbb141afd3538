"""`legbot run --live`: the recorder's channels streamed to Foxglove while the run goes.

A ``LiveMirror`` is handed to the Recorder, which passes it every channel it registers and
every message it writes (the same bytes as in the log, with the same simulation-time stamps).
It republishes them through the Foxglove SDK's WebSocket server (``foxglove-sdk``, the optional
extra ``live``) on localhost. Messages written once at t = 0 (/tf_static, /robot/model,
/scene) are latched: they are sent again after every new subscription and once per wall-clock
second (a slow client's backlog may drop a message), so Foxglove can be connected after the
run started. The log is written exactly as without ``--live``.
"""

import queue
import time

from legbot.errors import UserError
from legbot.recording import channels

#: Topics whose last message is re-sent to every new subscriber.
LATCHED = (channels.TF_STATIC.topic, channels.ROBOT_MODEL.topic, channels.SCENE.topic)
#: Wall-clock seconds between two re-sends of the latched messages.
RESEND_EVERY_S = 1.0
#: Messages buffered per client before the oldest is dropped (the SDK's default is 1024, about
#: 0.3 s of a run with every sensor on).
BACKLOG = 20_000


def _foxglove():
    try:
        import foxglove
        import foxglove.websocket
    except ImportError:
        raise UserError("--live: the Foxglove SDK is not installed; expected `pip install 'legbot[live]'` "
                        "(the foxglove-sdk package)") from None
    return foxglove


def _latch_listener(foxglove, resend):
    """A server listener queuing the latched topic of every new subscription on ``resend``."""
    class Latch(foxglove.websocket.ServerListener):
        def on_subscribe(self, client, channel):
            if channel.topic in LATCHED:
                resend.put(channel.topic)
    return Latch()


class LiveMirror:
    """A Foxglove WebSocket server on ``host``:``port`` (0: a free port; see ``port``) that
    republishes what the Recorder writes."""

    def __init__(self, port, host="127.0.0.1"):
        foxglove = _foxglove()
        self._foxglove = foxglove
        self._context = foxglove.Context()
        self._resend = queue.SimpleQueue()  # topics to re-send, queued by the server's thread
        try:
            self._server = foxglove.start_server(name="legbot", host=host, port=port, context=self._context,
                                                 server_listener=_latch_listener(foxglove, self._resend),
                                                 message_backlog_size=BACKLOG)
        except RuntimeError as exc:
            raise UserError(f"--live-port {port}: cannot serve on {host}:{port}: {exc}") from None
        self.host = host
        self.port = self._server.port
        self._channels = {}
        self._latched = {}
        self._resent_at = time.monotonic()

    @property
    def url(self):
        """The ws:// address Foxglove connects to."""
        return f"ws://{self.host}:{self.port}"

    def channel(self, topic, message_encoding, schema_name, schema_encoding, schema_data):
        """Advertise a channel the Recorder registered (schema as in the log)."""
        schema = self._foxglove.Schema(name=schema_name, encoding=schema_encoding, data=schema_data)
        self._channels[topic] = self._foxglove.Channel(topic, schema=schema, message_encoding=message_encoding,
                                                       context=self._context)

    def message(self, topic, ns, data):
        """Publish one message (serialized bytes, log time ``ns``) on ``topic``."""
        again = set()
        while not self._resend.empty():
            again.add(self._resend.get())
        if time.monotonic() - self._resent_at > RESEND_EVERY_S:
            again.update(LATCHED)
            self._resent_at = time.monotonic()
        for latched in again & set(self._latched):
            self._channels[latched].log(self._latched[latched][1], log_time=self._latched[latched][0])
        if topic in LATCHED:
            self._latched[topic] = (ns, data)
        self._channels[topic].log(data, log_time=ns)

    def close(self):
        """Stop the server."""
        self._server.stop()
