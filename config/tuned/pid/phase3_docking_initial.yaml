# Tuned by: tune config/phase3_docking_initial.yaml --gains config/paper/phase3_docking_initial.yaml --controller pid --trials 200 --seed 0 --timing config/timing_live_2core.json
# study 'phase3_docking_initial-pid-s0' (NSGA-II, population 20), 200 complete trials (200 asked), chosen trial #95
# design: 8 nominal + 16 mild-joint runs, controller ticks from the timing model config/timing_live_2core.json; objectives of the chosen trial: pass 1.000, switching 0.00 /s (0.00x floor), effort 1.513, settle 1.060 s
# held-out design (48 runs, other seeds and draws): pass 1.000, switching 0.00 /s, settle 1.053 s
# search wall time 0 s with 1 worker(s)
#
# Phase 3: docking, establish the initial Rx, Rz (paper Table 4; docs/SCENARIOS.md "Phase 3").
# A gains file: layered over the phase file config/phase3_docking_initial.yaml (later wins):
#   ros2 run adrc_attitude <node> --ros-args --params-file config/phase3_docking_initial.yaml \
#     --params-file config/tuned/pid/phase3_docking_initial.yaml
# and in every tool: PHASE --gains config/tuned/pid/phase3_docking_initial.yaml
controller:
  ros__parameters:
    axes: [rx, rz]
    inertia_kgm2: [50.0, 50.0]
    rate_hz: 500.0                      # what the Python graph holds on 2 cores (README)
    feedback_timeout_s: 0.05
    setpoint_min_deg: -30.0
    setpoint_max_deg: 30.0
    controller_type: pid  # tuned (phase3_docking_initial-pid-s0 #95); was enhanced
    a_c_deg_s2: 10.0                    # Table 4
    r_deg_s2: 3.0333  # tuned (phase3_docking_initial-pid-s0 #95); was 0.5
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
    rate_filter_hz: 3.08002  # tuned (phase3_docking_initial-pid-s0 #95)
    pid_omega_rad_s: 5.56274  # tuned (phase3_docking_initial-pid-s0 #95)
    fine_omega_c_rad_s: 0.0  # the default, stated: the phase file's value must not show through
    neso_omega_o_rad_s: 0.0  # the default, stated: the phase file's value must not show through
    observer_input: applied  # the default, stated: the phase file's value must not show through
