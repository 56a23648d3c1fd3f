# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The report from a bag, on bags this test writes itself: an offline simulation of the
docking phase serialized as the graph's messages, plus a topic the report does not know.
Its scores must equal the offline simulator's (an independent path: no DDS, no wire
alignment beyond identical stamps); bad bags are refused with the file named."""
import math

import pytest
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, MultiArrayDimension, String

from adrc_attitude.recording.read import read_bag
from adrc_attitude.tools import report as rep
from adrc_attitude.nodes.controller import STATE_COLUMNS
from adrc_attitude.sim.phase import load_phase
from adrc_attitude.recording.bag import BagWriter
from adrc_attitude.recording.msgdefs import message_definition
from adrc_attitude.sim.simulation import run_phase, score_run
from support import PHASE_FILES

pytestmark = pytest.mark.tool

PHASE3 = [p for p in PHASE_FILES if "phase3" in p.name][0]
T0_NS = 1_800_000_000 * 10 ** 9


def stamp(msg, t):
    ns = T0_NS + int(round(t * 1e9))
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(ns, 10 ** 9)
    return ns


def synthetic_bag(path, phase, logs):
    w = BagWriter(path)
    for topic, ty in (("/plant/truth", "sensor_msgs/msg/JointState"),
                      ("/controller/state", "std_msgs/msg/Float64MultiArray"),
                      ("/attitude/setpoint", "sensor_msgs/msg/JointState"),
                      ("/operator/notes", "std_msgs/msg/String")):
        w.add_topic(topic, ty, message_definition(ty))
    axes = list(logs)
    t = logs[axes[0]].t
    inertia = dict(zip(phase.plant.axes, phase.plant.inertia_kgm2))
    sched = phase.schedule
    for k, tk in enumerate(sched.times_s):
        m = JointState(name=list(sched.axes),
                       position=[math.radians(sched.targets_deg[a][k]) for a in sched.axes])
        ns = stamp(m, tk)
        w.write("/attitude/setpoint", serialize_message(m), ns)
    layout = [MultiArrayDimension(label="axis:" + ",".join(axes), size=len(axes)),
              MultiArrayDimension(label="field:" + ",".join(STATE_COLUMNS),
                                  size=len(STATE_COLUMNS))]
    for i in range(0, len(t), 5):
        tr = JointState(name=axes, position=[math.radians(logs[a].angle_deg[i]) for a in axes],
                        effort=[math.radians(logs[a].dist_deg_s2[i]) * inertia[a] for a in axes])
        ns = stamp(tr, t[i])
        w.write("/plant/truth", serialize_message(tr), ns)
        row = []
        for a in axes:
            lg = logs[a]
            row += [(T0_NS * 1e-9) + t[i], *lg.state[i], lg.torque_nm[i], lg.setpoint_deg[i],
                    lg.measured_deg[i], 1.0, 0.0, 1.0, 0.001, 0.0002, lg.state[i][-1]]
            # steps, sample_step, epoch, ages, the applied command (here the one sent)
        st = Float64MultiArray(data=row)
        st.layout.dim = layout
        w.write("/controller/state", serialize_message(st), ns)
        if i % 1000 == 0:
            w.write("/operator/notes", serialize_message(String(data="ok")), ns)
    w.close()


def test_report_from_a_bag_equals_the_offline_scores_and_skips_unknown_topics(tmp_path):
    phase = load_phase(PHASE3)
    logs = run_phase(phase)
    offline = score_run(phase, logs)
    synthetic_bag(tmp_path / "bag", phase, logs)
    got, scores, counts, md, _ = rep.report(tmp_path / "bag", phase_file=PHASE3)
    assert counts["/operator/notes"] > 0            # counted, left alone
    assert [s.passed for s in scores] == [s.passed for s in offline] == [True, True]
    for a, b in zip(scores, offline):
        # truth every 5 control steps (100 Hz) against every step offline: times to 5 dt
        assert a.settling_time_s == pytest.approx(b.settling_time_s, abs=5 * 0.002)
        assert a.overshoot_deg == pytest.approx(b.overshoot_deg, abs=1e-3)
    assert md.exists() and len(list(tmp_path.glob("*.png"))) == 4


def test_bad_bags_are_refused_with_the_file_named(tmp_path, capsys):
    with pytest.raises(rep.BagError, match="no .mcap"):
        read_bag(tmp_path)
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not an mcap file at all")
    with pytest.raises(rep.BagError, match="junk.mcap"):
        read_bag(junk)
    empty = tmp_path / "empty"
    w = BagWriter(empty)
    w.add_topic("/operator/notes", "std_msgs/msg/String",
                message_definition("std_msgs/msg/String"))
    w.close()
    with pytest.raises(rep.BagError, match="no setpoint"):
        rep.report(empty, phase_file=PHASE3)
    with pytest.raises(SystemExit) as exc:
        import sys
        sys.argv = ["report", str(junk), "--phase", str(PHASE3)]
        rep.entry()
    assert exc.value.code == 2
    assert "junk.mcap" in capsys.readouterr().err


def test_rerun_refuses_a_bad_bag_with_the_file_named(tmp_path):
    import subprocess
    import sys
    from support import ROOT
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"nope")
    r = subprocess.run([sys.executable, "-m", "adrc_attitude.tools.rerun", str(junk), "--phase",
                        str(PHASE3)], capture_output=True, text=True, cwd=str(ROOT), timeout=60)
    assert r.returncode == 2 and "junk.mcap" in r.stderr and "Traceback" not in r.stderr


def test_a_damaged_bag_is_reported_with_counts_not_refused(tmp_path):
    """Numbered feedback with a gap of 10, 3 duplicates, and the file cut at 60 % (a kill
    mid-write): read_bag reads what is there, and the sequence count says what is missing.
    Reference: the stream as this test wrote it."""
    from adrc_attitude.recording.seq import seq_label
    w = BagWriter(tmp_path / "bag", chunk_size=4096)
    ty = "sensor_msgs/msg/JointState"
    w.add_topic("/turntable/joint_states", ty, message_definition(ty))
    written = [n for n in range(2000) if not 500 <= n < 510]
    written[100:100] = [99, 99, 99]                           # three duplicates of 99
    for k, n in enumerate(written):
        m = JointState(name=["rx"], position=[float(n)])
        m.header.frame_id = seq_label(n)
        w.write("/turntable/joint_states", serialize_message(m), T0_NS + k * 2_000_000)
    w.close()
    f = tmp_path / "bag" / "bag_0.mcap"
    data = f.read_bytes()
    f.write_bytes(data[:int(0.6 * len(data))])
    _, counts, gaps = read_bag(tmp_path / "bag")
    got = counts["/turntable/joint_states"]
    q = gaps["/turntable/joint_states"]["sequence"]
    assert 500 < got < len(written)                           # a prefix, past the gap
    assert q["duplicates"] == 3 and q["lost"] == 10 and q["gap_ranges"] == [[500, 509]]
    assert q["recorded"] + q["duplicates"] == got
    assert q["recorded"] + q["lost"] == q["published"]
    # nothing before the damage is lost: the messages read are the first ones written
    from mcap.stream_reader import StreamReader
    import io
    n_msgs = sum(type(r).__name__ == "Message" for r in _records(io.BytesIO(f.read_bytes()),
                                                                 StreamReader))
    assert n_msgs == got


def _records(fh, StreamReader):
    try:
        yield from StreamReader(fh).records
    except Exception:          # the cut tail
        return
