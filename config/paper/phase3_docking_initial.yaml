# Phase 3: docking, establish the initial Rx, Rz (paper Table 4; docs/SCENARIOS.md "Phase 3").
# A gains file: layered over the phase file config/phase3_docking_initial.yaml (later wins):
#   ros2 run adrc_attitude <node> --ros-args --params-file config/phase3_docking_initial.yaml \
#     --params-file config/paper/phase3_docking_initial.yaml
# and in every tool: PHASE --gains config/paper/phase3_docking_initial.yaml
controller:
  ros__parameters:
    axes: [rx, rz]
    inertia_kgm2: [50.0, 50.0]
    rate_hz: 500.0                      # what the Python graph holds on 2 cores (README)
    feedback_timeout_s: 0.05
    setpoint_min_deg: -30.0
    setpoint_max_deg: 30.0
    controller_type: enhanced
    a_c_deg_s2: 10.0                    # Table 4
    r_deg_s2: 0.5                       # Table 4
    h0: 0.1                             # Table 4
    e_max_deg: 0.01                     # Table 4
    theta_d0_deg: 0.001                 # Table 4
    k_d_deg_per_deg_s2: 0.01            # Table 4
    theta_d_max_deg: 0.004              # project's clamp
    beta01: -40.0                       # Table 4
    beta02: -1000.0                     # Table 4
    beta03: -40.0                       # Table 4
    delta_deg: 0.005                    # not in the paper: 10x the sensor noise RMS
    switching_tau_s: 0.12
    observer_input: sent                # the paper's: the observer integrates the command computed
    fine_omega_c_rad_s: 0.0  # the default, stated: the phase file's value must not show through
    neso_omega_o_rad_s: 0.0  # the default, stated: the phase file's value must not show through
