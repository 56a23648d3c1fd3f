# Tuned by: tune config/phase3_docking_initial.yaml --gains config/paper/phase3_docking_initial.yaml --controller relay --trials 200 --seed 0 --timing config/timing_live_2core.json
# study 'phase3_docking_initial-relay-s0' (NSGA-II, population 20), 200 complete trials (200 asked), chosen trial #92
# design: 8 nominal + 16 mild-joint runs, controller ticks from the timing model config/timing_live_2core.json; objectives of the chosen trial: pass 0.000, switching 1.65 /s (1.05x floor), effort 17.978, settle 6.000 s
# held-out design (48 runs, other seeds and draws): pass 0.000, switching 1.73 /s, settle 6.000 s
# search wall time 0 s with 1 worker(s)
#
# Phase 3: docking, establish the initial Rx, Rz (paper Table 4; docs/SCENARIOS.md "Phase 3").
# A gains file: layered over the phase file config/phase3_docking_initial.yaml (later wins):
#   ros2 run adrc_attitude <node> --ros-args --params-file config/phase3_docking_initial.yaml \
#     --params-file config/tuned/relay/phase3_docking_initial.yaml
# and in every tool: PHASE --gains config/tuned/relay/phase3_docking_initial.yaml
controller:
  ros__parameters:
    axes: [rx, rz]
    inertia_kgm2: [50.0, 50.0]
    rate_hz: 500.0                      # what the Python graph holds on 2 cores (README)
    feedback_timeout_s: 0.05
    setpoint_min_deg: -30.0
    setpoint_max_deg: 30.0
    controller_type: relay  # tuned (phase3_docking_initial-relay-s0 #92); was enhanced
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
    relay_theta_d_deg: 0.00253782  # tuned (phase3_docking_initial-relay-s0 #92)
    relay_h: 0.545754  # tuned (phase3_docking_initial-relay-s0 #92)
    fine_omega_c_rad_s: 0.0  # the default, stated: the phase file's value must not show through
    neso_omega_o_rad_s: 0.0  # the default, stated: the phase file's value must not show through
    observer_input: applied  # the default, stated: the phase file's value must not show through
