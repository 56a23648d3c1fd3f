# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The loop's own topics and domain, and their public copies (no ROS import).

On the bench the controller, the plant, the recorder and the sequencer run on a ROS domain
of their own (:func:`loop_domain_id` of the public one), and the controller and the plant
exchange their high-rate messages there on hidden names under :data:`LOOP_NS`, remapped at
start by :func:`loop_remaps`. No user's tool discovers those participants, so none can
stall their writers by dying. The mirror node (``adrc_attitude/nodes/mirror.py``) is on
both domains: it republishes each loop topic on its public name on the public domain,
which is what ``ros2 topic echo`` and plotting tools read, and brings the operator's
inputs (:data:`INBOUND_TOPICS`) in. The recorder records the loop's own messages under the
public names (docs/ros_contract.md, "Isolation").
"""
LOOP_NS = "/_loop"
# what the controller and the plant publish at the loop's rate
LOOP_TOPICS = ("turntable/joint_states", "turntable/effort_command", "turntable/relay_command",
               "turntable/effort_plan", "controller/state", "plant/truth")
# copied under their own names from the loop's domain to the public one, and back
PUBLIC_TOPICS = ("/diagnostics", "/rosout")
INBOUND_TOPICS = ("/attitude/setpoint", "/plant/disturbance")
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


def loop_domain_id(public):
    """The loop's ROS domain for a bench whose public domain is ``public``: 50 away, within
    the ids that are safe on Linux (0-101) and never 0 or 1 for a public id there; for
    2-101 the rule pairs the ids (``loop_domain_id(loop_domain_id(p)) == p``)."""
    public = int(public)
    if not 0 <= public <= 232:
        raise ValueError(f"a ROS domain id is 0-232, got {public}")
    return public + 50 if public <= 51 else public - 50
