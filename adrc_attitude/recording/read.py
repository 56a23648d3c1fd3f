# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Reading a bag back: its messages as :class:`adrc_attitude.sim.wire.WireData`, every
topic counted with its gaps and sequence counts, and the phase file saved beside it.

Reads with ``mcap`` and ``mcap-ros2-support`` alone (no rclpy), front to back, so a bag a
kill cut short is read as far as it goes.
"""
import dataclasses
import pathlib
import struct

from adrc_attitude.recording.bag import BagError
from adrc_attitude.recording.gaps import gap_report
from adrc_attitude.recording.seq import SeqCounter, seq_of
from adrc_attitude.sim.phase import PhaseFileError, load_phase
from adrc_attitude.sim.wire import WireData

KNOWN = {"/plant/truth": "add_truth", "/controller/state": "add_state",
         "/attitude/setpoint": "add_setpoint", "/diagnostics": "add_diagnostics",
         "/schedule/start": "add_schedule_start"}
# topics kept with their receive time (the timing model reads them: adrc_attitude.sim.timing)
TIMED = {"/turntable/joint_states": "add_feedback", "/turntable/effort_command": "add_command"}


def mcap_file(bag_dir):
    bag_dir = pathlib.Path(bag_dir)
    if bag_dir.is_file() and bag_dir.suffix == ".mcap":
        return bag_dir
    files = sorted(bag_dir.glob("*.mcap")) if bag_dir.is_dir() else []
    if not files:
        raise BagError(f"{bag_dir}: no .mcap file (expected a bag directory or a .mcap)")
    return files[0]


def read_bag(bag_dir):
    """``(WireData, {topic: count}, {topic: gap report})`` from a bag; a truncated file (no
    summary, after a kill) is read as far as it goes. The gap report of a numbered topic
    holds its sequence count (``sequence``: published, recorded, lost, duplicates, gaps),
    read from the messages themselves."""
    from mcap.exceptions import McapError
    from mcap.reader import NonSeekingReader
    from mcap_ros2.decoder import DecoderFactory
    path = mcap_file(bag_dir)
    data, counts, times, seqs = WireData(), {}, {}, {}
    try:
        with open(path, "rb") as f:
            # front to back, not through the summary: a bag cut short by a kill has none
            # (its footer is garbage), and everything up to the cut is still read
            reader = NonSeekingReader(f, decoder_factories=[DecoderFactory()])
            for schema, channel, message, decoded in reader.iter_decoded_messages(
                    topics=None, log_time_order=False):
                counts[channel.topic] = counts.get(channel.topic, 0) + 1
                times.setdefault(channel.topic, []).append(message.log_time)
                seqs.setdefault(channel.topic, SeqCounter()).add(
                    seq_of(schema.name if schema else "", message.data))
                fn = KNOWN.get(channel.topic)
                if fn:
                    getattr(data, fn)(decoded)
                elif channel.topic in TIMED:
                    getattr(data, TIMED[channel.topic])(decoded, message.log_time * 1e-9)
    except (McapError, EOFError, ValueError, struct.error) as exc:
        if not counts:
            raise BagError(f"{path}: not a readable MCAP file: {exc}") from None
    gaps = {t: gap_report(v) for t, v in times.items()}
    for t, c in seqs.items():
        if c.recorded:
            gaps[t]["sequence"] = c.report()
    return data, counts, gaps


def send_times(bag_dir, topics):
    """``{topic: [ns]}``: each message's send time (MCAP publish_time: the writer's source
    timestamp where the recorder had it, else its receive time), in file order; a bag cut
    short is read as far as it goes."""
    from mcap.exceptions import McapError
    from mcap.reader import NonSeekingReader
    out = {t: [] for t in topics}
    with open(mcap_file(bag_dir), "rb") as f:
        try:
            for _, channel, message in NonSeekingReader(f).iter_messages(topics=list(topics)):
                out[channel.topic].append(message.publish_time)
        except (McapError, EOFError, ValueError, struct.error):
            pass
    return out


def phase_for(bag_dir, phase_file=None):
    if phase_file:
        return load_phase(phase_file)
    p = pathlib.Path(bag_dir).resolve()
    for cand in (p.parent / "phase.yaml", p / "phase.yaml"):
        if cand.is_file():
            # the bench's run folder is <phase>-<date>-<time>-<pid>: name the phase after it
            run = cand.parent.name.rsplit("-", 3)[0] if cand.parent.name.count("-") >= 3 \
                else cand.parent.name
            return dataclasses.replace(load_phase(cand), name=run)
    raise PhaseFileError(f"{bag_dir}: no phase.yaml beside the bag; name one with --phase")
