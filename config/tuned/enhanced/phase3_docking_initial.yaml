# Tuned by: tune config/phase3_docking_initial.yaml --gains config/paper/phase3_docking_initial.yaml --controller enhanced --trials 200 --seed 0 --timing config/timing_live_2core.json --set observer_input=applied --wide 32 --max-switching 5 --min-wide 0.6
# study 'phase3_docking_initial-enhanced-s0' (NSGA-II, population 10), 200 complete trials (200 asked), chosen trial #41
# design: 8 nominal + 16 mild-joint runs + 32 wide-joint runs, controller ticks from the timing model config/timing_live_2core.json; objectives of the chosen trial: pass 1.000, wide pass 0.688, switching 0.00 /s (0.00x floor; nominal 0.00 /s), effort 1.544, settle 0.892 s
# held-out design (80 runs, other seeds and draws): pass 1.000, wide pass 0.562, switching 0.00 /s (nominal 0.00 /s), settle 0.888 s
# search wall time 37 s with 1 worker(s)
#
# Phase 3: docking, establish the initial Rx, Rz (paper Table 4; docs/SCENARIOS.md "Phase 3").
# A gains file: layered over the phase file config/phase3_docking_initial.yaml (later wins):
#   ros2 run adrc_attitude <node> --ros-args --params-file config/phase3_docking_initial.yaml \
#     --params-file config/tuned/enhanced/phase3_docking_initial.yaml
# and in every tool: PHASE --gains config/tuned/enhanced/phase3_docking_initial.yaml
controller:
  ros__parameters:
    axes: [rx, rz]
    inertia_kgm2: [50.0, 50.0]
    rate_hz: 500.0                      # what the Python graph holds on 2 cores (README)
    feedback_timeout_s: 0.05
    setpoint_min_deg: -30.0
    setpoint_max_deg: 30.0
    controller_type: enhanced  # tuned (phase3_docking_initial-enhanced-s0 #41); was enhanced
    a_c_deg_s2: 10.0                    # Table 4
    r_deg_s2: 4.36412  # tuned (phase3_docking_initial-enhanced-s0 #41); was 0.5
    h0: 0.0918403  # tuned (phase3_docking_initial-enhanced-s0 #41); was 0.1
    e_max_deg: 0.01                     # Table 4
    theta_d0_deg: 0.00390446  # tuned (phase3_docking_initial-enhanced-s0 #41); was 0.001
    k_d_deg_per_deg_s2: 0.01            # Table 4
    theta_d_max_deg: 0.004              # project's clamp
    beta01: -40.0                       # Table 4
    beta02: -1000.0                     # Table 4
    beta03: -40.0                       # Table 4
    delta_deg: 0.00655942  # tuned (phase3_docking_initial-enhanced-s0 #41); was 0.005
    switching_tau_s: 0.127029  # tuned (phase3_docking_initial-enhanced-s0 #41); was 0.12
    observer_input: applied  # set by tune --set; was sent
    neso_omega_o_rad_s: 14.9812  # tuned (phase3_docking_initial-enhanced-s0 #41)
    fine_omega_c_rad_s: 11.3493  # tuned (phase3_docking_initial-enhanced-s0 #41)
