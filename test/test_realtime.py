# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Real-time scheduling of the loop nodes' processes (adrc_attitude/base/realtime.py,
docs/realtime.md): the request validated, granted where the OS allows it (every thread,
later ones too), refused cleanly where it does not, and a runaway thread at priority put
back at normal priority (or killed) by the kernel's RLIMIT_RTTIME."""
import os
import resource
import subprocess
import sys
import textwrap
import time

import pytest

from adrc_attitude.base.realtime import RUNAWAY_KILL_S, RUNAWAY_S, ParameterError, Realtime

pytestmark = pytest.mark.tool


def _may_raise_priority():
    """Root (CAP_SYS_NICE), or an rtprio limit that allows the default priority."""
    soft, _ = resource.getrlimit(resource.RLIMIT_RTPRIO)
    return os.geteuid() == 0 or soft == resource.RLIM_INFINITY or soft >= 50


# root without the capabilities that let it raise a priority or lock memory, as a user
# without the grant of docs/realtime.md is (util-linux's setpriv)
UNPRIVILEGED = ["setpriv", "--inh-caps=-sys_nice,-ipc_lock",
                "--bounding-set=-sys_nice,-ipc_lock", "--"]


def _child(code, unprivileged=False, timeout=30):
    """Run ``code`` in a fresh interpreter (without CAP_SYS_NICE and CAP_IPC_LOCK if
    ``unprivileged``)."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    return subprocess.run((UNPRIVILEGED if unprivileged else []) +
                          [sys.executable, "-c", textwrap.dedent(code)], env=env,
                          capture_output=True, text=True, timeout=timeout)


@pytest.mark.parametrize("values, name", [
    ({"thread_priority": 120}, "thread_priority"),
    ({"thread_priority": -1}, "thread_priority"),
    ({"thread_priority": 5.0}, "thread_priority"),
    ({"thread_priority": True}, "thread_priority"),
    ({"lock_memory": "yes"}, "lock_memory"),
    ({"cpu_affinity": [os.cpu_count() or 1]}, "cpu_affinity"),
    ({"cpu_affinity": [-1]}, "cpu_affinity"),
])
def test_a_bad_request_is_refused_with_its_name(values, name):
    with pytest.raises(ParameterError) as exc:
        Realtime.from_mapping(values)
    assert exc.value.name == name


def test_a_phase_file_may_carry_it_and_a_bad_value_names_the_section(tmp_path):
    import yaml
    from adrc_attitude.sim.phase import PhaseFileError, config_dir, load_phase
    doc = yaml.safe_load((config_dir() / "phase3_docking_initial.yaml").read_text())
    doc["controller"]["ros__parameters"].update(thread_priority=0, lock_memory=False)
    doc["plant"]["ros__parameters"]["cpu_affinity"] = [0]
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump(doc))
    assert load_phase(path).controller.core == load_phase(
        config_dir() / "phase3_docking_initial.yaml").controller.core
    doc["plant"]["ros__parameters"]["thread_priority"] = 100
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(PhaseFileError, match="plant: parameter 'thread_priority'"):
        load_phase(path)


STATE_OF_THREADS = """
import os, threading, time
from adrc_attitude.base import realtime
started = threading.Event()
before = threading.Thread(target=lambda: started.wait(5.0)); before.start()
state = realtime.apply(realtime.Realtime(thread_priority=PRIO, lock_memory=True))
after = threading.Thread(target=lambda: started.wait(5.0)); after.start()
time.sleep(0.1)
tids = [int(t) for t in os.listdir(f"/proc/{os.getpid()}/task")]
policies = sorted({(os.sched_getscheduler(t) & 0xff, os.sched_getparam(t).sched_priority)
                   for t in tids})
started.set()
print(repr((state["policy"], state["memory_locked"], len(tids), policies, state["notes"])))
"""


@pytest.mark.skipif(not _may_raise_priority(), reason="this user may not raise its priority "
                    "(docs/realtime.md says how to grant it); the refusal test covers it")
def test_granted_every_thread_runs_at_the_priority_and_so_do_later_ones():
    r = _child(STATE_OF_THREADS.replace("PRIO", "50"))
    assert r.returncode == 0, r.stderr[-2000:]
    policy, locked, n, policies, notes = eval(r.stdout.strip().splitlines()[-1])
    assert policy == "SCHED_FIFO" and locked and notes == [], (policy, locked, notes)
    assert n >= 3 and policies == [(os.SCHED_FIFO, 50)], policies


def test_refused_it_says_so_and_runs_at_normal_priority():
    import shutil
    soft, _ = resource.getrlimit(resource.RLIMIT_RTPRIO)
    if soft == resource.RLIM_INFINITY or soft >= 50:
        pytest.skip("the rtprio limit here lets any process raise it: no refusal to see")
    if os.geteuid() == 0 and not shutil.which("setpriv"):
        pytest.skip("root, and no setpriv to run a process without CAP_SYS_NICE")
    r = _child(STATE_OF_THREADS.replace("PRIO", "50"), unprivileged=os.geteuid() == 0)
    assert r.returncode == 0, r.stderr[-2000:]
    policy, _, _, policies, notes = eval(r.stdout.strip().splitlines()[-1])
    assert policy == "normal" and policies == [(os.SCHED_OTHER, 0)], (policy, policies)
    assert any("thread_priority 50 refused" in n and "docs/realtime.md" in n
               for n in notes), notes


RUNAWAY = """
import os, sys, time
from adrc_attitude.base import realtime
said = []
realtime.apply(realtime.Realtime(thread_priority=10, lock_memory=False), on_demote=said.append)
t0 = time.monotonic()
while realtime.STATE["policy"] == "SCHED_FIFO" and time.monotonic() - t0 < 10.0:
    pass                                            # a runaway: never blocks
print(repr((time.monotonic() - t0, os.sched_getscheduler(0), said)))
"""


@pytest.mark.skipif(not _may_raise_priority(), reason="this user may not raise its priority")
def test_a_runaway_python_loop_at_priority_is_put_back_at_normal_priority():
    r = _child(RUNAWAY)
    assert r.returncode == 0, r.stderr[-2000:]
    spun, policy, said = eval(r.stdout.strip().splitlines()[-1])
    # RLIMIT_RTTIME counts the CPU time run without blocking: at least RUNAWAY_S of it,
    # and well before the 10 s the loop would spin for
    assert RUNAWAY_S * 0.9 <= spun < RUNAWAY_KILL_S + 1.0, spun
    assert policy == os.SCHED_OTHER
    assert said and "put back at normal priority" in said[0], said


@pytest.mark.skipif(not _may_raise_priority(), reason="this user may not raise its priority")
def test_a_runaway_that_python_cannot_interrupt_is_killed_by_the_kernel():
    code = """
    from adrc_attitude.base import realtime
    realtime.apply(realtime.Realtime(thread_priority=10, lock_memory=False))
    sum(range(10 ** 12))                    # one C call: no Python signal handler runs
    """
    t0 = time.monotonic()
    r = _child(code, timeout=60)
    took = time.monotonic() - t0
    assert r.returncode == -9, (r.returncode, r.stderr[-2000:])
    assert took < RUNAWAY_KILL_S + 10.0, took      # start-up included
