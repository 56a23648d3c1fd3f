# Tuned by: tune config/phase2_separation_hold.yaml --gains config/paper/phase2_separation_hold.yaml --controller literal --trials 200 --seed 0 --timing config/timing_live_2core.json
# study 'phase2_separation_hold-literal-s0' (NSGA-II, population 20), 200 complete trials (200 asked), chosen trial #122
# design: 8 nominal + 16 mild-joint runs, controller ticks from the timing model config/timing_live_2core.json; objectives of the chosen trial: pass 0.542, switching 19.81 /s (4.56x floor), effort 10.636, settle 0.000 s
# held-out design (48 runs, other seeds and draws): pass 0.646, switching 24.28 /s, settle 0.000 s
# search wall time 0 s with 1 worker(s)
#
# Phase 2: separation test, hold the connector's yaw (paper Table 3; docs/SCENARIOS.md "Phase 2").
# A gains file: layered over the phase file config/phase2_separation_hold.yaml (later wins):
#   ros2 run adrc_attitude <node> --ros-args --params-file config/phase2_separation_hold.yaml \
#     --params-file config/tuned/literal/phase2_separation_hold.yaml
# and in every tool: PHASE --gains config/tuned/literal/phase2_separation_hold.yaml
controller:
  ros__parameters:
    axes: [ry]
    inertia_kgm2: [200.0]
    rate_hz: 500.0                      # what the Python graph holds on 2 cores (README)
    feedback_timeout_s: 0.05
    setpoint_min_deg: -30.0
    setpoint_max_deg: 30.0
    controller_type: literal  # tuned (phase2_separation_hold-literal-s0 #122); was enhanced
    a_c_deg_s2: 14.0                    # Table 3
    r_deg_s2: 5.20746  # tuned (phase2_separation_hold-literal-s0 #122); was 1.0
    h0: 0.0169108  # tuned (phase2_separation_hold-literal-s0 #122); was 0.1
    e_max_deg: 0.01                     # Table 3
    theta_d0_deg: 0.000517377  # tuned (phase2_separation_hold-literal-s0 #122); was 0.001
    k_d_deg_per_deg_s2: 0.01            # Table 3
    theta_d_max_deg: 0.004              # project's clamp
    beta01: -60.0                       # Table 3
    beta02: -1000.0                     # Table 3
    beta03: -60.0                       # Table 3
    delta_deg: 0.0213438  # tuned (phase2_separation_hold-literal-s0 #122); was 0.005
    switching_tau_s: 0.12
    neso_omega_o_rad_s: 38.314  # tuned (phase2_separation_hold-literal-s0 #122)
    fine_omega_c_rad_s: 0.0  # the default, stated: the phase file's value must not show through
    observer_input: applied  # the default, stated: the phase file's value must not show through
    pulse_filter_s: 0.0  # the default, stated: the phase file's value must not show through
    pulse_omega_o_rad_s: 0.0  # the default, stated: the phase file's value must not show through
