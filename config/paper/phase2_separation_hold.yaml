# Phase 2: separation test, hold the connector's yaw (paper Table 3; docs/SCENARIOS.md "Phase 2").
# A gains file: layered over the phase file config/phase2_separation_hold.yaml (later wins):
#   ros2 run adrc_attitude <node> --ros-args --params-file config/phase2_separation_hold.yaml \
#     --params-file config/paper/phase2_separation_hold.yaml
# and in every tool: PHASE --gains config/paper/phase2_separation_hold.yaml
controller:
  ros__parameters:
    axes: [ry]
    inertia_kgm2: [200.0]
    rate_hz: 500.0                      # what the Python graph holds on 2 cores (README)
    feedback_timeout_s: 0.05
    setpoint_min_deg: -30.0
    setpoint_max_deg: 30.0
    controller_type: enhanced
    a_c_deg_s2: 14.0                    # Table 3
    r_deg_s2: 1.0                       # Table 3
    h0: 0.1                             # Table 3
    e_max_deg: 0.01                     # Table 3
    theta_d0_deg: 0.001                 # Table 3
    k_d_deg_per_deg_s2: 0.01            # Table 3
    theta_d_max_deg: 0.004              # project's clamp
    beta01: -60.0                       # Table 3
    beta02: -1000.0                     # Table 3
    beta03: -60.0                       # Table 3
    delta_deg: 0.005                    # not in the paper: 10x the sensor noise RMS
    switching_tau_s: 0.12
    observer_input: sent                # the paper's: the observer integrates the command computed
    fine_omega_c_rad_s: 0.0  # the default, stated: the phase file's value must not show through
    neso_omega_o_rad_s: 0.0  # the default, stated: the phase file's value must not show through
    pulse_filter_s: 0.0  # the default, stated: the phase file's value must not show through
    pulse_omega_o_rad_s: 0.0  # the default, stated: the phase file's value must not show through
