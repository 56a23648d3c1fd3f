# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""A rosbag2-compatible bag: a directory with ``<name>_0.mcap`` (MCAP, ROS 2 profile:
schema encoding ``ros2msg``, message encoding ``cdr``, each channel's offered QoS in its
metadata) and ``metadata.yaml`` in Jazzy's rosbag2 format (version 9).

Crash safety: messages go into chunks of ``chunk_size`` bytes; each finished chunk is
written and flushed to the OS at once, so after SIGKILL everything up to the last
finished chunk is on disk, readable with ``mcap``'s non-seeking reader (the summary and
index at the end are then missing). ``close()`` writes the summary, the indexes and
``metadata.yaml``; its ``custom_data`` holds each topic's gap report (``gaps.py``) and,
for the numbered streams, what was published, recorded and lost (``seq.py``).
"""
import json
import pathlib

import yaml
from mcap.well_known import MessageEncoding, Profile, SchemaEncoding
from mcap.writer import CompressionType, Writer

from .gaps import gap_report
from .seq import SeqCounter, seq_of

ROSBAG2_VERSION = 9


class BagError(ValueError):
    """A bag that cannot be read or used; the message names the file and what is wrong."""


class _FlushingFile:
    """A file whose every write is flushed to the OS (not fsync'd): a killed process
    loses nothing it wrote; a power cut may lose what the OS had not written back."""

    def __init__(self, path):
        self.f = open(path, "wb")

    def write(self, b):
        n = self.f.write(b)
        self.f.flush()
        return n

    def tell(self):
        return self.f.tell()

    def close(self):
        self.f.close()


class BagWriter:
    def __init__(self, directory, chunk_size=64 * 1024, compression=CompressionType.NONE):
        self.dir = pathlib.Path(directory)
        self.dir.mkdir(parents=True, exist_ok=False)
        self.name = self.dir.name
        self.file_name = f"{self.name}_0.mcap"
        self.out = _FlushingFile(self.dir / self.file_name)
        self.w = Writer(self.out, chunk_size=chunk_size, compression=compression)
        self.w.start(profile=Profile.ROS2, library="adrc_attitude")
        self.schemas = {}          # type -> schema id
        self.channels = {}         # topic -> (channel id, type, qos yaml)
        self.counts = {}
        self.seq = {}
        self.times = {}           # topic -> receive times [ns], for the gap report
        self.seqs = {}            # topic -> SeqCounter of the publishers' sequence numbers
        self.first_ns = None
        self.last_ns = None
        self.closed = False

    def add_topic(self, topic, type_name, definition, offered_qos_yaml=""):
        if topic in self.channels:
            return
        sid = self.schemas.get(type_name)
        if sid is None:
            sid = self.w.register_schema(name=type_name, encoding=SchemaEncoding.ROS2,
                                         data=definition.encode())
            self.schemas[type_name] = sid
        cid = self.w.register_channel(topic=topic, message_encoding=MessageEncoding.CDR,
                                      schema_id=sid,
                                      metadata={"offered_qos_profiles": offered_qos_yaml})
        self.channels[topic] = (cid, type_name, offered_qos_yaml)
        self.counts[topic] = 0
        self.seq[topic] = 0
        self.times[topic] = []
        self.seqs[topic] = SeqCounter()

    def write(self, topic, data: bytes, log_time_ns: int, publish_time_ns: int = None):
        cid, type_name, _ = self.channels[topic]
        self.seqs[topic].add(seq_of(type_name, data))
        self.w.add_message(channel_id=cid, log_time=log_time_ns, data=data,
                           publish_time=log_time_ns if publish_time_ns is None
                           else publish_time_ns, sequence=self.seq[topic])
        self.seq[topic] += 1
        self.counts[topic] += 1
        self.times[topic].append(log_time_ns)
        if self.first_ns is None:
            self.first_ns = log_time_ns
        self.last_ns = log_time_ns

    def close(self):
        if self.closed:
            return
        self.closed = True
        self.w.finish()
        self.out.close()
        (self.dir / "metadata.yaml").write_text(yaml.safe_dump(self.metadata(), sort_keys=False))

    def metadata(self):
        start = self.first_ns or 0
        dur = (self.last_ns - self.first_ns) if self.first_ns is not None else 0
        total = sum(self.counts.values())
        topics = [{"topic_metadata": {"name": t, "type": ty, "serialization_format": "cdr",
                                      "offered_qos_profiles": q, "type_description_hash": ""},
                   "message_count": self.counts[t]}
                  for t, (_, ty, q) in self.channels.items()]
        return {"rosbag2_bagfile_information": {
            "version": ROSBAG2_VERSION, "storage_identifier": "mcap",
            "duration": {"nanoseconds": dur},
            "starting_time": {"nanoseconds_since_epoch": start},
            "message_count": total, "topics_with_message_count": topics,
            "compression_format": "", "compression_mode": "",
            "relative_file_paths": [self.file_name],
            "files": [{"path": self.file_name, "starting_time": {"nanoseconds_since_epoch": start},
                       "duration": {"nanoseconds": dur}, "message_count": total}],
            "custom_data": {**{f"adrc_attitude.gaps.{t}": json.dumps(gap_report(v))
                               for t, v in self.times.items()},
                            **{f"adrc_attitude.sequence.{t}": json.dumps(c.report())
                               for t, c in self.seqs.items() if c.recorded}},
            "ros_distro": "jazzy"}}

    def gaps(self):
        """``{topic: gap_report}`` of what was received so far, with the sequence count
        (published, recorded, lost: ``seq.SeqCounter``) of numbered topics."""
        out = {t: gap_report(v) for t, v in self.times.items()}
        for t, c in self.seqs.items():
            if c.recorded:
                out[t]["sequence"] = c.report()
        return out
