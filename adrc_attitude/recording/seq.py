# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Sequence numbers on the product's streams, and counting what a recording lost.

ROS 2 headers have no sequence number, so every stream the product publishes carries its
own, per publisher, from 0 (a restarted publisher starts again at 0):

- ``sensor_msgs/JointState`` (``turntable/joint_states``, ``attitude/setpoint``,
  ``plant/truth``): ``header.frame_id = "seq:N"`` (these joint states name no TF frame);
- ``std_msgs/*MultiArray`` (``turntable/effort_command``, ``turntable/relay_command``,
  ``controller/state``): a last layout dimension labelled ``"seq:N"`` of size 1 and stride
  1, which leaves the element count and the other dimensions as they were.

:func:`seq_of` reads the number straight from a message's CDR bytes (the recorder has no
decoded message, and decoding costs more than the write), and :class:`SeqCounter` counts
what arrived against what was sent: published, recorded, lost, duplicated, and the gaps.
"""
import struct

PREFIX = "seq:"
_U32 = struct.Struct("<I")
MAX_GAPS_LISTED = 50


def seq_label(n: int) -> str:
    return f"{PREFIX}{n}"


def parse_label(label: str):
    """The number of a ``"seq:N"`` label, else None."""
    if label.startswith(PREFIX):
        try:
            return int(label[len(PREFIX):])
        except ValueError:
            return None
    return None


def _string(data, pos):
    """A CDR string at ``pos`` (4-aligned): ``(text, position after it)``."""
    n = _U32.unpack_from(data, pos)[0]
    text = bytes(data[pos + 4:pos + 4 + max(0, n - 1)]).decode("utf-8", "replace")
    return text, pos + 4 + n


def _align4(pos):
    # CDR aligns relative to the body, which starts after the 4-byte encapsulation header
    return 4 + ((pos - 4 + 3) & ~3)


def seq_of(type_name: str, data) -> "int | None":
    """The sequence number in a serialized (CDR, little endian) message, or None (no
    number, another type, or bytes too short to hold one)."""
    try:
        if data[1] != 1:                     # big-endian CDR: not from these publishers
            return None
        if type_name == "sensor_msgs/msg/JointState":
            return parse_label(_string(data, 12)[0])       # header: stamp (8), frame_id
        if type_name.startswith("std_msgs/msg/") and type_name.endswith("MultiArray"):
            count = _U32.unpack_from(data, 4)[0]
            pos, found = 8, None
            for _ in range(min(count, 16)):
                label, pos = _string(data, pos)
                pos = _align4(pos) + 8                     # size, stride
                found = parse_label(label) if label.startswith(PREFIX) else found
            return found
    except (struct.error, IndexError):
        return None
    return None


class SeqCounter:
    """Counts one stream's sequence numbers as they arrive, in memory that grows with the
    losses, not with the stream: published (from the first number seen to the last, per
    publisher session), recorded, lost, duplicated, and the gaps. A number back at 0 after
    others is a restarted publisher (a new session); a late number that fills a gap is
    recorded out of order, not a duplicate."""

    __slots__ = ("sessions", "recorded", "duplicates", "unnumbered", "_next", "_gaps",
                 "_first")

    def __init__(self):
        self.sessions = []       # closed sessions: (first, last, gaps)
        self.recorded = 0
        self.duplicates = 0
        self.unnumbered = 0
        self._first = None
        self._next = None
        self._gaps = []          # [lo, hi] inclusive, missing in the open session

    def add(self, n):
        if n is None:
            self.unnumbered += 1
            return
        if self._next is None or (n == 0 and self._next > 1):
            if self._next is not None:
                self.sessions.append((self._first, self._next - 1, self._gaps))
            self._first, self._next, self._gaps = n, n + 1, []
            self.recorded += 1
            return
        if n == self._next:
            self._next += 1
        elif n > self._next:
            self._gaps.append([self._next, n - 1])
            self._next = n + 1
        else:
            for k, (lo, hi) in enumerate(self._gaps):
                if lo <= n <= hi:                      # a late one fills its gap
                    parts = [p for p in ([lo, n - 1], [n + 1, hi]) if p[0] <= p[1]]
                    self._gaps[k:k + 1] = parts
                    break
            else:
                self.duplicates += 1
                return
        self.recorded += 1

    def report(self):
        sessions = list(self.sessions)
        if self._next is not None:
            sessions.append((self._first, self._next - 1, self._gaps))
        published = sum(last - first + 1 for first, last, _ in sessions)
        gaps = [g for _, _, gs in sessions for g in gs]
        lost = sum(hi - lo + 1 for lo, hi in gaps)
        return {"published": published, "recorded": self.recorded, "lost": lost,
                "duplicates": self.duplicates, "sessions": len(sessions),
                "unnumbered": self.unnumbered, "gaps": len(gaps),
                "gap_ranges": [list(g) for g in gaps[:MAX_GAPS_LISTED]]}
