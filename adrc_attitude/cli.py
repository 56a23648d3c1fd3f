# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Shared command-line plumbing: one way to fail with a clear message, and a SIGTERM that
stops what a tool started."""
import signal
import sys
import threading

from adrc_attitude.core.errors import ParameterError
from adrc_attitude.sim.phase import PhaseFileError
from adrc_attitude.recording.bag import BagError


def run_main(main, argv=None):
    """Call ``main(argv)``; a known input error prints one line to stderr and exits 2.
    A tool that joins the DDS graph (bench, replay, the benchmarks) does so with the
    project's Fast DDS profile (:func:`adrc_attitude.base.dds.use_dds_profile`). SIGTERM
    exits with 143 through the tool's own clean-up, so the nodes it started are stopped too
    (Python's default SIGTERM would leave them running)."""
    from adrc_attitude.base.dds import use_dds_profile
    use_dds_profile()
    own = (threading.current_thread() is threading.main_thread()
           and signal.getsignal(signal.SIGTERM) is signal.SIG_DFL)
    if own:
        signal.signal(signal.SIGTERM, _terminated)
    try:
        return main(argv)
    except (PhaseFileError, ParameterError, BagError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    finally:
        if own:
            signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _terminated(signum, _frame):
    raise SystemExit(128 + signum)


ONOFF_DEFAULT = ("the phase file's own gains; with --actuator relay, config/onoff/PHASE "
                 "where it ships")


def add_gains_argument(parser, default=ONOFF_DEFAULT):
    """``--gains FILE``: a gains file laid over the phase file (as a second
    ``--params-file`` is for the nodes)."""
    parser.add_argument("--gains", metavar="FILE",
                        help="a gains file (a controller section only) laid over the phase "
                             f"file, later wins (default: {default})")


def parse_overrides(items):
    """``["name=value", ...]`` -> ``{name: value}``, values parsed as YAML scalars."""
    import yaml
    out = {}
    for item in items or ():
        name, sep, raw = item.partition("=")
        if not sep or not name:
            raise ParameterError(item, "an override must read NAME=VALUE")
        try:
            out[name] = yaml.safe_load(raw)
        except yaml.YAMLError:
            raise ParameterError(name, "value is not a valid YAML scalar", raw) from None
    return out
