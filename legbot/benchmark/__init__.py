"""The cross-method benchmark: a suite of courses sized to each robot, sensor kits that live
with the robots, a catalogue of methods, and the (method, robot, course) cells built from them.

legbot.benchmark.suite loads a suite file, legbot.benchmark.cells turns one cell and a seed into
a scenario mapping (or the one-line reason the method cannot run there).
"""
