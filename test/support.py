# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""What the tests share that is not a fixture: the repository's paths and phase files, a
ROS domain id of the test process's own, and the ``--ros-args`` of a parameter file.
Importing it keeps DDS on this host and gives this process the project's Fast DDS profile,
as every process the tests start has."""
import os
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
CONFIG = ROOT / "config"
PHASE_FILES = sorted(CONFIG.glob("phase*.yaml"))
TUNED_ENHANCED = sorted((CONFIG / "tuned" / "enhanced").glob("phase*.yaml"))
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
# this process is a DDS participant too (probes, injectors): it takes the project's Fast DDS
# profile (config/dds/), as the processes it starts do
from adrc_attitude.base.dds import use_dds_profile  # noqa: E402
use_dds_profile()

_domain = [0]


def next_domain_id():
    """A ROS_DOMAIN_ID of this test process's own: pytest-xdist workers or parallel runs of
    the suite do not hear each other (base from the pid, then one per call). The
    shared-memory ports a killed participant left on it go first (as ``ros_env`` does)."""
    from adrc_attitude.base.dds import remove_stale_shm
    _domain[0] += 1
    domain = 10 + (os.getpid() * 7 + _domain[0]) % 80
    remove_stale_shm(domain)
    return domain


def params_args(path):
    return ["--ros-args", "--params-file", str(path)]


# variants of each law the simulators must agree on (test_batch.py, test_timed_batch.py)
LAW_VARIANTS = {"sign_ntd": {"ntd_mode": "sign"}, "relay_out": {"output_mode": "relay"},
                "no_compensation": {"compensate": False},
                "sent_input": {"observer_input": "sent"},
                "no_fine_stage": {"fine_omega_c_rad_s": 0.0},
                "pulses": {"relay_stage": "pulses", "pulse_band_deg": 0.004}}
# the pulses are the enhanced controller's stage (the others refuse relay_stage: pulses)
LAW_CASES = [(k, v) for k in ("enhanced", "literal", "ladrc", "pid") for v in sorted(LAW_VARIANTS)
             if v != "pulses" or k == "enhanced"]
