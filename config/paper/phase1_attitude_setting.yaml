# Phase 1: conventional attitude setting (paper Table 2; docs/SCENARIOS.md "Phase 1").
# A gains file: layered over the phase file config/phase1_attitude_setting.yaml (later wins):
#   ros2 run adrc_attitude <node> --ros-args --params-file config/phase1_attitude_setting.yaml \
#     --params-file config/paper/phase1_attitude_setting.yaml
# and in every tool: PHASE --gains config/paper/phase1_attitude_setting.yaml
# Angles in degrees, accelerations in deg/s^2 (the paper's units); SI on the topics.
controller:
  ros__parameters:
    axes: [rx, rz]
    inertia_kgm2: [50.0, 50.0]          # model inertia: torque = I * a_c * u
    rate_hz: 500.0                      # what the Python graph holds on 2 cores (README)
    feedback_timeout_s: 0.05
    setpoint_min_deg: -30.0
    setpoint_max_deg: 30.0
    controller_type: enhanced
    a_c_deg_s2: 5.0                     # Table 2
    r_deg_s2: 3.0                       # Table 2 gives 5 (= a_c): r < a_c - |a_d| is needed to follow the profile; braking margin (README, "Test phases")
    h0: 0.1                             # Table 2
    e_max_deg: 0.01                     # Table 2
    theta_d0_deg: 0.001                 # Table 2
    k_d_deg_per_deg_s2: 0.01            # Table 2
    theta_d_max_deg: 0.004              # project's clamp (docs/MATH.md s5, adaptive.py)
    beta01: -20.0                       # Table 2
    beta02: -300.0                      # Table 2
    beta03: -20.0                       # Table 2
    delta_deg: 0.01                     # not in the paper: 20x the sensor noise RMS; 0.005 left no margin for the live timing (README)
    switching_tau_s: 0.12               # s = e + tau*e_dot (docs/MATH.md s5)
    observer_input: sent                # the paper's: the observer integrates the command computed
    fine_omega_c_rad_s: 0.0  # the default, stated: the phase file's value must not show through
    neso_omega_o_rad_s: 0.0  # the default, stated: the phase file's value must not show through
