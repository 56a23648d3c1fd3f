# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The loop's own topics and their public copies (no ROS import).

On the bench the controller and the plant exchange their high-rate messages on hidden
names under :data:`LOOP_NS` (``ros2 topic list`` leaves them out), remapped at start by
:func:`loop_remaps`. No user's tool reads those writers, so none can stall them by dying.
The mirror node (``adrc_attitude/nodes/mirror.py``) republishes each on its public name,
which is what ``ros2 topic echo`` and plotting tools read; the recorder records the loop's
own messages under the public names (docs/ros_contract.md, "Isolation").
"""
LOOP_NS = "/_loop"
# what the controller and the plant publish at the loop's rate
LOOP_TOPICS = ("turntable/joint_states", "turntable/effort_command", "turntable/relay_command",
               "turntable/effort_plan", "controller/state", "plant/truth")
MIRROR_NODE = "loop_mirror"
MIRROR_NODES = (MIRROR_NODE, MIRROR_NODE + "_reader")


def loop_name(topic, ns=LOOP_NS):
    """The hidden name of a public topic: ``turntable/joint_states`` ->
    ``/_loop/turntable/joint_states``."""
    return ns.rstrip("/") + "/" + topic.lstrip("/")


def public_name(topic, ns=LOOP_NS):
    """The public name of a loop topic (``/_loop/x`` -> ``/x``); any other name as it is."""
    ns = ns.rstrip("/")
    return topic[len(ns):] if topic.startswith(ns + "/") else topic


def loop_remaps(topics=LOOP_TOPICS, ns=LOOP_NS):
    """ROS arguments that move ``topics`` under ``ns`` (give them to the controller and the
    plant alike: a rule for a topic a node does not use changes nothing)."""
    out = ["--ros-args"]
    for t in topics:
        out += ["-r", f"{t}:={loop_name(t, ns)}"]
    return out
