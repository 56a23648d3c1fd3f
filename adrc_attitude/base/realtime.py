# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Real-time scheduling of a loop node's process, the way ros2_control's controller_manager
does it: a SCHED_FIFO priority, memory locked, an optional CPU affinity; and a guard so a
runaway thread at that priority cannot starve the machine. No ROS import.

Every thread of the process is raised, Fast DDS's receive threads included (they deliver
the feedback the timer acts on), and threads started later inherit it (docs/realtime.md).
The guard is ``RLIMIT_RTTIME``: a thread that runs :data:`RUNAWAY_S` at real-time priority
without blocking gets SIGXCPU, and the handler puts the process back at normal priority
(and says so); one stuck where Python cannot run the handler is killed at
:data:`RUNAWAY_KILL_S`, leaving the drive to its loss action. The kernel's RT throttling
stays as a second floor. Where the OS refuses (no permission, an rtprio or memlock limit),
:func:`apply` returns what was refused and the process runs at normal priority; it never
raises for that."""
import dataclasses
import os
import resource
import signal

from .typed import ParameterError, require

DEFAULT_PRIORITY = 50       # ros2_control's controller_manager default
MAX_PRIORITY = 99
RUNAWAY_S = 0.5             # [s] at FIFO without blocking: demoted (SIGXCPU)
RUNAWAY_KILL_S = 1.5        # [s] ... and killed if the demotion could not run
MCL_CURRENT, MCL_FUTURE, MCL_ONFAULT = 1, 2, 4
PARAMS = {
    "thread_priority": (DEFAULT_PRIORITY, "SCHED_FIFO priority of the node's threads, 1-99 "
                        "(0: normal scheduling); refused by the OS: normal, said once"),
    "lock_memory": (True, "lock the process's pages in RAM as they are touched "
                    "(mlockall, MCL_ONFAULT): no page of the loop is ever swapped out"),
    "cpu_affinity": ((), "CPUs the node's threads may run on (empty: any)"),
}


@dataclasses.dataclass(frozen=True)
class Realtime:
    """What a node asks of the OS for its process."""

    thread_priority: int = DEFAULT_PRIORITY
    lock_memory: bool = True
    cpu_affinity: tuple = ()

    @classmethod
    def from_mapping(cls, values: dict) -> "Realtime":
        """Validated from parameter values (raises :class:`ParameterError` naming one)."""
        prio = values.get("thread_priority", DEFAULT_PRIORITY)
        require(isinstance(prio, int) and not isinstance(prio, bool)
                and 0 <= prio <= MAX_PRIORITY, "thread_priority",
                f"must be an integer in [0, {MAX_PRIORITY}] (0: normal scheduling)", prio)
        lock = values.get("lock_memory", True)
        require(isinstance(lock, bool), "lock_memory", "must be true or false", lock)
        cpus = tuple(values.get("cpu_affinity", ()) or ())
        ncpu = os.cpu_count() or 1
        require(all(isinstance(c, int) and not isinstance(c, bool) and 0 <= c < ncpu
                    for c in cpus), "cpu_affinity",
                f"must list CPU numbers in [0, {ncpu - 1}]", list(cpus))
        return cls(prio, lock, cpus)


def pop_realtime(values: dict) -> Realtime:
    """Take the real-time keys out of a parameter mapping (a phase file's section)."""
    return Realtime.from_mapping({k: values.pop(k) for k in list(values) if k in PARAMS})


def _tasks():
    try:
        return [int(t) for t in os.listdir(f"/proc/{os.getpid()}/task")]
    except OSError:
        return [0]


def _set_all(policy, priority, cpus=()):
    """Every thread of this process to ``policy``; the first refusal's errno, else None."""
    err = None
    for tid in _tasks():
        try:
            os.sched_setscheduler(tid, policy, os.sched_param(priority))
            if cpus:
                os.sched_setaffinity(tid, cpus)
        except ProcessLookupError:          # the thread ended meanwhile
            continue
        except OSError as exc:
            err = err or exc
    return err


def normal():
    """Every thread of this process back to normal scheduling."""
    return _set_all(os.SCHED_OTHER, 0)


def _lock_memory():
    import ctypes
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT) != 0:
        return os.strerror(ctypes.get_errno())
    return None


def _on_runaway(signum, frame):
    normal()
    state = STATE
    state["policy"] = "normal"
    state["notes"].append(f"a thread ran {RUNAWAY_S:g} s at real-time priority without "
                          "blocking: the process was put back at normal priority")
    hook = state.get("on_demote")
    if hook:
        hook(state["notes"][-1])


STATE = {"policy": "normal", "priority": 0, "memory_locked": False, "notes": []}


def apply(rt: Realtime, on_demote=None) -> dict:
    """Ask the OS for ``rt``; :data:`STATE` (``policy``, ``priority``, ``memory_locked``,
    ``notes``: each refusal in words) after it. ``on_demote(text)`` is called if the
    runaway guard ever fires."""
    notes = STATE["notes"]
    if rt.cpu_affinity and rt.thread_priority == 0:
        err = _set_all(os.SCHED_OTHER, 0, rt.cpu_affinity)
        if err:
            notes.append(f"cpu_affinity {list(rt.cpu_affinity)} refused: {err.strerror}")
    if rt.lock_memory:
        err = _lock_memory()
        STATE["memory_locked"] = err is None
        if err:
            notes.append(f"lock_memory refused ({err}): pages may be swapped out; raise "
                         "'memlock' in /etc/security/limits.conf (docs/realtime.md)")
    if rt.thread_priority == 0:
        return STATE
    try:
        resource.setrlimit(resource.RLIMIT_RTTIME,
                           (int(RUNAWAY_S * 1e6), int(RUNAWAY_KILL_S * 1e6)))
        signal.signal(signal.SIGXCPU, _on_runaway)
    except (ValueError, OSError) as exc:    # not the main thread, or no such limit
        notes.append(f"no runaway guard ({exc}): not raising the priority")
        return STATE
    STATE["on_demote"] = on_demote
    err = _set_all(os.SCHED_FIFO, rt.thread_priority, rt.cpu_affinity)
    if err is not None:
        normal()
        soft, _ = resource.getrlimit(resource.RLIMIT_RTPRIO)
        notes.append(f"thread_priority {rt.thread_priority} refused ({err.strerror}; rtprio "
                     f"limit {'unlimited' if soft == resource.RLIM_INFINITY else soft}): "
                     "running at normal priority; docs/realtime.md says how to grant it")
        return STATE
    STATE.update(policy="SCHED_FIFO", priority=rt.thread_priority)
    return STATE


def describe(state=None) -> str:
    """One line for a log or a diagnostic value."""
    s = STATE if state is None else state
    head = (f"SCHED_FIFO {s['priority']}" if s["policy"] == "SCHED_FIFO"
            else "normal priority")
    head += ", memory locked" if s["memory_locked"] else ""
    return head + "".join(f"; {n}" for n in s["notes"])


__all__ = ["Realtime", "ParameterError", "PARAMS", "apply", "describe", "normal",
           "pop_realtime"]
