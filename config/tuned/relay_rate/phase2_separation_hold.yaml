# Tuned by: tune config/phase2_separation_hold.yaml --gains config/paper/phase2_separation_hold.yaml --controller relay_rate --trials 200 --seed 0 --timing config/timing_live_2core.json
# study 'phase2_separation_hold-relay_rate-s0' (NSGA-II, population 20), 200 complete trials (200 asked), chosen trial #148
# design: 8 nominal + 16 mild-joint runs, controller ticks from the timing model config/timing_live_2core.json; objectives of the chosen trial: pass 1.000, switching 56.57 /s (13.03x floor), effort 1.509, settle 0.000 s
# held-out design (48 runs, other seeds and draws): pass 1.000, switching 44.00 /s, settle 0.000 s
# search wall time 0 s with 1 worker(s)
#
# Phase 2: separation test, hold the connector's yaw (paper Table 3; docs/SCENARIOS.md "Phase 2").
# A gains file: layered over the phase file config/phase2_separation_hold.yaml (later wins):
#   ros2 run adrc_attitude <node> --ros-args --params-file config/phase2_separation_hold.yaml \
#     --params-file config/tuned/relay_rate/phase2_separation_hold.yaml
# and in every tool: PHASE --gains config/tuned/relay_rate/phase2_separation_hold.yaml
controller:
  ros__parameters:
    axes: [ry]
    inertia_kgm2: [200.0]
    rate_hz: 500.0                      # what the Python graph holds on 2 cores (README)
    feedback_timeout_s: 0.05
    setpoint_min_deg: -30.0
    setpoint_max_deg: 30.0
    controller_type: relay_rate  # tuned (phase2_separation_hold-relay_rate-s0 #148); was enhanced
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
    relay_theta_d_deg: 0.008773  # tuned (phase2_separation_hold-relay_rate-s0 #148)
    relay_h: 0.0622503  # tuned (phase2_separation_hold-relay_rate-s0 #148)
    relay_tau_s: 0.0957546  # tuned (phase2_separation_hold-relay_rate-s0 #148)
    rate_filter_hz: 5.40094  # tuned (phase2_separation_hold-relay_rate-s0 #148)
    fine_omega_c_rad_s: 0.0  # the default, stated: the phase file's value must not show through
    neso_omega_o_rad_s: 0.0  # the default, stated: the phase file's value must not show through
    observer_input: applied  # the default, stated: the phase file's value must not show through
    pulse_filter_s: 0.0  # the default, stated: the phase file's value must not show through
    pulse_omega_o_rad_s: 0.0  # the default, stated: the phase file's value must not show through
