# Tuned by: tune config/phase2_separation_hold.yaml --gains config/paper/phase2_separation_hold.yaml --controller enhanced --trials 200 --seed 0 --timing config/timing_live_2core.json --set observer_input=applied --wide 32 --max-switching 5 --min-wide 0.45
# study 'phase2_separation_hold-enhanced-s0' (NSGA-II, population 10), 200 complete trials (200 asked), chosen trial #148
# design: 8 nominal + 16 mild-joint runs + 32 wide-joint runs, controller ticks from the timing model config/timing_live_2core.json; objectives of the chosen trial: pass 1.000, wide pass 0.562, switching 0.78 /s (0.18x floor; nominal 0.69 /s), effort 1.475, settle 0.000 s
# held-out design (80 runs, other seeds and draws): pass 1.000, wide pass 0.469, switching 0.75 /s (nominal 0.70 /s), settle 0.000 s
# search wall time 37 s with 1 worker(s)
#
# Phase 2: separation test, hold the connector's yaw (paper Table 3; docs/SCENARIOS.md "Phase 2").
# A gains file: layered over the phase file config/phase2_separation_hold.yaml (later wins):
#   ros2 run adrc_attitude <node> --ros-args --params-file config/phase2_separation_hold.yaml \
#     --params-file config/tuned/enhanced/phase2_separation_hold.yaml
# and in every tool: PHASE --gains config/tuned/enhanced/phase2_separation_hold.yaml
controller:
  ros__parameters:
    axes: [ry]
    inertia_kgm2: [200.0]
    rate_hz: 500.0                      # what the Python graph holds on 2 cores (README)
    feedback_timeout_s: 0.05
    setpoint_min_deg: -30.0
    setpoint_max_deg: 30.0
    controller_type: enhanced  # tuned (phase2_separation_hold-enhanced-s0 #148); was enhanced
    a_c_deg_s2: 14.0                    # Table 3
    r_deg_s2: 8.17694  # tuned (phase2_separation_hold-enhanced-s0 #148); was 1.0
    h0: 0.476005  # tuned (phase2_separation_hold-enhanced-s0 #148); was 0.1
    e_max_deg: 0.01                     # Table 3
    theta_d0_deg: 0.00353398  # tuned (phase2_separation_hold-enhanced-s0 #148); was 0.001
    k_d_deg_per_deg_s2: 0.01            # Table 3
    theta_d_max_deg: 0.004              # project's clamp
    beta01: -60.0                       # Table 3
    beta02: -1000.0                     # Table 3
    beta03: -60.0                       # Table 3
    delta_deg: 0.002412  # tuned (phase2_separation_hold-enhanced-s0 #148); was 0.005
    switching_tau_s: 0.0212286  # tuned (phase2_separation_hold-enhanced-s0 #148); was 0.12
    observer_input: applied  # set by tune --set; was sent
    neso_omega_o_rad_s: 53.0245  # tuned (phase2_separation_hold-enhanced-s0 #148)
    fine_omega_c_rad_s: 12.1037  # tuned (phase2_separation_hold-enhanced-s0 #148)
    pulse_filter_s: 0.0  # the default, stated: the phase file's value must not show through
    pulse_omega_o_rad_s: 0.0  # the default, stated: the phase file's value must not show through
