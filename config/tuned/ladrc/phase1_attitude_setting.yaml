# Tuned by: tune config/phase1_attitude_setting.yaml --gains config/paper/phase1_attitude_setting.yaml --controller ladrc --trials 200 --seed 0 --timing config/timing_live_2core.json
# study 'phase1_attitude_setting-ladrc-s0' (NSGA-II, population 20), 200 complete trials (200 asked), chosen trial #106
# design: 8 nominal + 16 mild-joint runs, controller ticks from the timing model config/timing_live_2core.json; objectives of the chosen trial: pass 1.000, switching 0.00 /s (0.00x floor), effort 6.493, settle 2.645 s
# held-out design (48 runs, other seeds and draws): pass 1.000, switching 0.00 /s, settle 2.645 s
# search wall time 0 s with 1 worker(s)
#
# Phase 1: conventional attitude setting (paper Table 2; docs/SCENARIOS.md "Phase 1").
# A gains file: layered over the phase file config/phase1_attitude_setting.yaml (later wins):
#   ros2 run adrc_attitude <node> --ros-args --params-file config/phase1_attitude_setting.yaml \
#     --params-file config/tuned/ladrc/phase1_attitude_setting.yaml
# and in every tool: PHASE --gains config/tuned/ladrc/phase1_attitude_setting.yaml
# Angles in degrees, accelerations in deg/s^2 (the paper's units); SI on the topics.
controller:
  ros__parameters:
    axes: [rx, rz]
    inertia_kgm2: [50.0, 50.0]          # model inertia: torque = I * a_c * u
    rate_hz: 500.0                      # what the Python graph holds on 2 cores (README)
    feedback_timeout_s: 0.05
    setpoint_min_deg: -30.0
    setpoint_max_deg: 30.0
    controller_type: ladrc  # tuned (phase1_attitude_setting-ladrc-s0 #106); was enhanced
    a_c_deg_s2: 5.0                     # Table 2
    r_deg_s2: 2.6293  # tuned (phase1_attitude_setting-ladrc-s0 #106); was 3.0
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
    ladrc_omega_o_rad_s: 10.7164  # tuned (phase1_attitude_setting-ladrc-s0 #106)
    ladrc_omega_c_rad_s: 18.4376  # tuned (phase1_attitude_setting-ladrc-s0 #106)
    fine_omega_c_rad_s: 0.0  # the default, stated: the phase file's value must not show through
    neso_omega_o_rad_s: 0.0  # the default, stated: the phase file's value must not show through
    observer_input: applied  # the default, stated: the phase file's value must not show through
