"""docs/foxglove-layout.json is current and shows only channels legbot writes."""

import json
import re

import pytest

from legbot.recording import channels

from conftest import ROOT

layouts = pytest.importorskip("legbot.foxglove_layout")
pytest.importorskip("foxglove.layouts", reason="the optional extra `live` (foxglove-sdk) is not installed")


def _strings(node):
    if isinstance(node, dict):
        for key, value in node.items():
            yield key
            yield from _strings(value)
    elif isinstance(node, list):
        for value in node:
            yield from _strings(value)
    elif isinstance(node, str):
        yield node


def test_layout_file_is_current():
    assert (ROOT / "docs" / "foxglove-layout.json").read_text() == layouts.layout_json(), \
        "docs/foxglove-layout.json is out of date: python -m legbot.foxglove_layout > docs/foxglove-layout.json"


def test_layout_topics_are_legbot_channels():
    text = json.loads((ROOT / "docs" / "foxglove-layout.json").read_text())
    topics = {re.split(r"[.\[]", s)[0] for s in _strings(text) if s.startswith("/")}
    patterns = [re.compile("^" + re.escape(ch.topic).replace(r"\{name\}", "[a-z_]+") + "$") for ch in channels.ALL]
    assert {"/robot/model", "/scene", "/sensors/lidar/points", "/controller/decisions", "/log"} <= topics
    assert [t for t in topics if not any(p.match(t) for p in patterns)] == []
