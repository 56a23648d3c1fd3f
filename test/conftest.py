# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Shared fixtures, and the rule that every test module declares its tier
(``pytestmark = pytest.mark.unit``, ``tool``, ``node`` or ``live``; setup.cfg lists them).
Every process a test starts keeps DDS on this host, on a domain id of its own."""
import pytest

from support import PHASE_FILES, next_domain_id

TIERS = ("unit", "tool", "node", "live")


@pytest.fixture
def phase_files():
    return PHASE_FILES


@pytest.fixture
def ros_context():
    """A private rclpy context on a domain of its own; yields a function that makes one
    with given command-line args (e.g. --params-file)."""
    import rclpy
    from rclpy.context import Context
    made = []

    def make(args=None):
        ctx = Context()
        rclpy.init(args=args, context=ctx, domain_id=next_domain_id())
        made.append(ctx)
        return ctx
    yield make
    for ctx in made:
        rclpy.try_shutdown(context=ctx)


def pytest_collection_modifyitems(config, items):
    """A module that declares no tier, or more than one, is an error that names it."""
    wrong = set()
    for item in items:
        tiers = {m.name for m in item.iter_markers() if m.name in TIERS}
        if len(tiers) != 1:
            wrong.add(f"{item.module.__name__}: {sorted(tiers) or 'no tier'}")
    if wrong:
        raise pytest.UsageError("every test module declares one tier (pytestmark = "
                                f"pytest.mark.<{'|'.join(TIERS)}>): {sorted(wrong)}")
