# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The loop nodes as ROS 2 managed (lifecycle) nodes, the way ros2_control and Nav2 run
theirs: ``configure`` reads and validates the parameters and makes the node's topics,
``activate`` starts its timer, ``deactivate`` stops it, ``cleanup`` and ``shutdown``
release everything (docs/ros_contract.md, "Lifecycle").

A node implements :meth:`ManagedNode.configure`, ``activate``, ``deactivate`` and
``release``; this class runs them from the standard transitions, turns a bad parameter
into a failed ``configure`` that names it, and with ``autostart`` (default true) walks to
active while it is built, so a plain start behaves as an unmanaged node.
"""
from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn

from .ros import declare, values_of
from .typed import ParameterError

SUCCESS, FAILURE, ERROR = (TransitionCallbackReturn.SUCCESS, TransitionCallbackReturn.FAILURE,
                           TransitionCallbackReturn.ERROR)
AUTOSTART_DOC = ("walk to active at start-up (configure, activate); false: stay unconfigured "
                 "until a lifecycle manager or `ros2 lifecycle set` drives it (read-only)")


class ManagedNode(LifecycleNode):
    """A lifecycle node whose parameters are declared in the constructor and whose
    configuration is built in :meth:`configure`. ``STRUCTURAL`` names parameters that
    shape the node's topics or timer: refused while active, taken at the next activate."""

    STRUCTURAL = ()

    def __init__(self, name, **kw):
        super().__init__(name, **kw)
        declare(self, "autostart", True, AUTOSTART_DOC, read_only=True)
        self.configured = False
        self.active = False
        self.finalized = False
        self.config_error = None            # the ParameterError of the last failed configure
        self._reconfigure = False           # a structural parameter changed while inactive

    # --- what a node implements ------------------------------------------------------
    def configure(self):
        """Read and validate the parameters, make topics and services (raises
        :class:`ParameterError` naming a bad one)."""

    def activate(self):
        """Start the timer (bumplessly, from the current measurement)."""

    def deactivate(self):
        """Stop the timer and put the output in its safe state at once."""

    def release(self):
        """Destroy what :meth:`configure` made (tolerates a half-made configuration)."""

    # --- the transitions -------------------------------------------------------------
    def start(self):
        """End of the constructor: with ``autostart``, configure and activate now; a bad
        parameter raises its :class:`ParameterError`, as an unmanaged node's constructor."""
        if not values_of(self, ["autostart"])["autostart"]:
            self.get_logger().info("unconfigured (autostart false): waiting for configure")
            return
        if self.trigger_configure() != SUCCESS:
            raise self.config_error or ParameterError("autostart", "configure failed")
        if self.trigger_activate() != SUCCESS:
            raise self.config_error or ParameterError("autostart", "activate failed")

    @property
    def lifecycle_state(self):
        """The state's label: unconfigured, inactive, active, finalized, or a transition."""
        return self._state_machine.current_state[1]

    def on_configure(self, state):
        self.config_error = None
        try:
            self.configure()
        except ParameterError as exc:
            self.config_error = exc
            self.get_logger().error(f"configure failed: {exc}")
            self.release()
            return FAILURE
        self.configured = True
        self._reconfigure = False
        return SUCCESS

    def on_activate(self, state):
        if self._reconfigure:               # structural parameters changed while inactive
            self.release()
            self.configured = False
            if self.on_configure(state) != SUCCESS:
                return FAILURE
        self.activate()
        self.active = True
        return SUCCESS

    def on_deactivate(self, state):
        self.active = False
        self.deactivate()
        return SUCCESS

    def on_cleanup(self, state):
        self.release()
        self.configured = False
        return SUCCESS

    def on_shutdown(self, state):
        if self.active:
            self.active = False
            self.deactivate()
        self.release()
        self.configured = False
        self.finalized = True               # spin_node returns
        return SUCCESS

    def on_error(self, state):
        self.get_logger().error(f"transition failed from {state.label}: released, "
                                "unconfigured")
        self.active = False
        self.release()
        self.configured = False
        return SUCCESS

    def structural_change(self, params):
        """None, or the reason a change of these parameters is refused now; while
        inactive a structural change is taken at the next activate."""
        names = sorted({p.name for p in params} & set(self.STRUCTURAL))
        if not names:
            return None
        if self.active:
            return (f"{', '.join(names)}: structural, changed only while inactive "
                    "(deactivate, set, activate)")
        if self.configured:
            self._reconfigure = True
        return None
