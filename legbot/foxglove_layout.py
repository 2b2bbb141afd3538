"""docs/foxglove-layout.json: a Foxglove layout for legbot logs, built with the Foxglove SDK's
layout types (foxglove.layouts, the optional extra ``live``), so it is valid by construction.

Left, the 3D view in frame ``world`` following the base: the robot (/robot/model on /tf),
obstacles and goal (/scene), the LiDAR cloud. Right, tabs of the camera, its depth image and
the titan8 obstacle binarisation; plots of the body position, its velocity and the foot
forces; the decisions and the log. Sensor topics use the shipped scenarios' names
(``camera``, ``lidar``, ``pose``, ``feet``); rename them in Foxglove for other scenarios.

Regenerate with ``python -m legbot.foxglove_layout > docs/foxglove-layout.json`` (a test
checks the file is current).
"""

import json

FEET = ("LF", "LM", "LH", "RF", "RM", "RH")


def _plot(fl, title, paths):
    return fl.PlotPanel(title=title, config=fl.PlotConfig(
        paths=[fl.PlotSeries(value=value, label=label) for value, label in paths], show_legend=True))


def layout():
    """The layout as a foxglove.layouts.Layout."""
    import foxglove.layouts as fl

    three_d = fl.ThreeDeePanel(title="robot, obstacles, clouds, goal", config=fl.ThreeDeeConfig(
        fixed_frame="world", follow_tf="base", follow_mode="follow-position",
        topics={"/robot/model": fl.BaseRendererSceneUpdateTopicSettings(visible=True),
                "/scene": fl.BaseRendererSceneUpdateTopicSettings(visible=True),
                "/sensors/lidar/points": fl.BaseRendererPointCloudTopicSettings(visible=True, point_size=3,
                                                                                 color_mode="colormap",
                                                                                 color_field="z")}))
    images = fl.TabContainer(tabs=[
        fl.TabItem(title=title, content=fl.ImagePanel(title=title, config=fl.ImageConfig(
            image_mode=fl.ImageModeConfig(image_topic=topic))))
        for title, topic in (("camera", "/sensors/camera/image"), ("depth", "/sensors/camera/depth"),
                             ("obstacle (titan8)", "/sensors/camera_obstacle/image"))])
    position = _plot(fl, "body position (m)", [(f"/robot/pose.pose.position.{a}", a) for a in "xyz"])
    velocity = _plot(fl, "body velocity (m/s)", [(f"/sensors/pose.linear_velocity[{i}]", a)
                                                 for i, a in enumerate("xyz")])
    forces = _plot(fl, "foot normal forces (N)", [(f"/sensors/feet.force.{leg}_foot", leg) for leg in FEET])
    decisions = fl.RawMessagesPanel(title="decisions", config=fl.RawMessagesConfig(
        topic_path="/controller/decisions", expansion="all"))
    log = fl.LogPanel(title="log", config=fl.LogConfig(topic_to_render="/log"))

    def column(*panels):
        return fl.SplitContainer(direction="column", items=[fl.SplitItem(content=p) for p in panels])

    right = column(images, fl.TabContainer(tabs=[fl.TabItem(title="position", content=position),
                                                 fl.TabItem(title="velocity", content=velocity),
                                                 fl.TabItem(title="foot forces", content=forces)]),
                   fl.SplitContainer(direction="row", items=[fl.SplitItem(content=decisions),
                                                             fl.SplitItem(content=log)]))
    return fl.Layout(content=fl.SplitContainer(direction="row", items=[
        fl.SplitItem(proportion=3, content=three_d), fl.SplitItem(proportion=2, content=right)]))


def layout_json():
    """The layout file's text: indented JSON with a trailing newline."""
    return json.dumps(json.loads(layout().to_json()), indent=2, sort_keys=True) + "\n"


if __name__ == "__main__":
    print(layout_json(), end="")
