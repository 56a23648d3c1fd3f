# Tuned by: tune config/phase3_docking_initial.yaml --gains config/paper/phase3_docking_initial.yaml --controller enhanced --trials 200 --seed 0 --actuator relay --timing config/timing_live_tails.json --set observer_input=applied --wide 32 --max-switching 2.8
# study 'phase3_docking_initial-enhanced-relay-s0' (NSGA-II, population 10), 200 complete trials, chosen trial #82
# design: 8 nominal + 16 mild-joint runs + 32 wide-joint runs, controller ticks from the timing model config/timing_live_tails.json; objectives of the chosen trial: pass 0.958, wide pass 0.344, switching 4.72 /s (3.00x floor; nominal 2.69 /s), effort 1.455, settle 1.358 s
# held-out design (80 runs, other seeds and draws): pass 1.000, wide pass 0.406, switching 3.88 /s (nominal 2.88 /s), settle 1.285 s
#
# Phase 3: docking, establish the initial Rx, Rz (paper Table 4; docs/SCENARIOS.md "Phase 3").
# A gains file: layered over the phase file config/phase3_docking_initial.yaml (later wins):
#   ros2 run adrc_attitude <node> --ros-args --params-file config/phase3_docking_initial.yaml \
#     --params-file config/onoff/phase3_docking_initial.yaml
# and in every tool: PHASE --gains config/onoff/phase3_docking_initial.yaml
controller:
  ros__parameters:
    axes: [rx, rz]
    inertia_kgm2: [50.0, 50.0]
    rate_hz: 500.0                      # what the Python graph holds on 2 cores (README)
    feedback_timeout_s: 0.05
    setpoint_min_deg: -30.0
    setpoint_max_deg: 30.0
    controller_type: enhanced  # tuned (phase3_docking_initial-enhanced-relay-s0 #82); was enhanced
    a_c_deg_s2: 10.0                    # Table 4
    r_deg_s2: 2.13142  # tuned (phase3_docking_initial-enhanced-relay-s0 #82); was 0.5
    h0: 0.1                             # Table 4
    e_max_deg: 0.01                     # Table 4
    theta_d0_deg: 0.001                 # Table 4
    k_d_deg_per_deg_s2: 0.01            # Table 4
    theta_d_max_deg: 0.004              # project's clamp
    beta01: -40.0                       # Table 4
    beta02: -1000.0                     # Table 4
    beta03: -40.0                       # Table 4
    delta_deg: 0.02267  # tuned (phase3_docking_initial-enhanced-relay-s0 #82); was 0.005
    switching_tau_s: 0.12
    observer_input: applied  # set by tune --set; was sent
    neso_omega_o_rad_s: 8.67536  # tuned (phase3_docking_initial-enhanced-relay-s0 #82)
    pulse_band_deg: 0.00735006  # tuned (phase3_docking_initial-enhanced-relay-s0 #82)
    output_mode: relay  # tuned (phase3_docking_initial-enhanced-relay-s0 #82)
    fine_omega_c_rad_s: 0.0  # the default, stated: the phase file's value must not show through
