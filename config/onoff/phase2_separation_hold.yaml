# Tuned by: tune config/phase2_separation_hold.yaml --gains config/paper/phase2_separation_hold.yaml --controller enhanced --trials 400 --seed 0 --actuator relay --timing config/timing_live_tails.json --set pulse_omega_o_rad_s=60 --set pulse_filter_s=0.1 --set observer_input=applied --wide 32 --max-switching 9.2
# study 'phase2_separation_hold-enhanced-relay-s0' (NSGA-II, population 10), 400 complete trials, chosen trial #283
# design: 8 nominal + 16 mild-joint runs + 32 wide-joint runs, controller ticks from the timing model config/timing_live_tails.json; objectives of the chosen trial: pass 0.958, wide pass 0.406, switching 11.57 /s (2.66x floor; nominal 8.71 /s), effort 1.577, settle 0.000 s
# held-out design (80 runs, other seeds and draws): pass 0.938, wide pass 0.250, switching 10.63 /s (nominal 9.05 /s), settle 0.000 s
#
# Phase 2: separation test, hold the connector's yaw (paper Table 3; docs/SCENARIOS.md "Phase 2").
# A gains file: layered over the phase file config/phase2_separation_hold.yaml (later wins):
#   ros2 run adrc_attitude <node> --ros-args --params-file config/phase2_separation_hold.yaml \
#     --params-file config/onoff/phase2_separation_hold.yaml
# and in every tool: PHASE --gains config/onoff/phase2_separation_hold.yaml
controller:
  ros__parameters:
    axes: [ry]
    inertia_kgm2: [200.0]
    rate_hz: 500.0                      # what the Python graph holds on 2 cores (README)
    feedback_timeout_s: 0.05
    setpoint_min_deg: -30.0
    setpoint_max_deg: 30.0
    controller_type: enhanced  # tuned (phase2_separation_hold-enhanced-relay-s0 #283); was enhanced
    a_c_deg_s2: 14.0                    # Table 3
    r_deg_s2: 3.5003  # tuned (phase2_separation_hold-enhanced-relay-s0 #283); was 1.0
    h0: 0.1                             # Table 3
    e_max_deg: 0.01                     # Table 3
    theta_d0_deg: 0.001                 # Table 3
    k_d_deg_per_deg_s2: 0.01            # Table 3
    theta_d_max_deg: 0.004              # project's clamp
    beta01: -60.0                       # Table 3
    beta02: -1000.0                     # Table 3
    beta03: -60.0                       # Table 3
    delta_deg: 0.00815131  # tuned (phase2_separation_hold-enhanced-relay-s0 #283); was 0.005
    switching_tau_s: 0.12
    observer_input: applied  # set by tune --set; was sent
    neso_omega_o_rad_s: 2.41449  # tuned (phase2_separation_hold-enhanced-relay-s0 #283)
    pulse_band_deg: 0.00453405  # tuned (phase2_separation_hold-enhanced-relay-s0 #283)
    output_mode: relay  # tuned (phase2_separation_hold-enhanced-relay-s0 #283)
    pulse_omega_o_rad_s: 60.0  # set by tune --set
    pulse_filter_s: 0.1  # set by tune --set
    fine_omega_c_rad_s: 0.0  # the default, stated: the phase file's value must not show through
