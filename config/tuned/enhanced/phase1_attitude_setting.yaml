# Tuned by: tune config/phase1_attitude_setting.yaml --gains config/paper/phase1_attitude_setting.yaml --controller enhanced --trials 200 --seed 0 --timing config/timing_live_2core.json --set observer_input=applied --wide 32 --max-switching 5 --min-wide 0.5
# study 'phase1_attitude_setting-enhanced-s0' (NSGA-II, population 10), 200 complete trials (200 asked), chosen trial #135
# design: 8 nominal + 16 mild-joint runs + 32 wide-joint runs, controller ticks from the timing model config/timing_live_2core.json; objectives of the chosen trial: pass 1.000, wide pass 0.656, switching 0.02 /s (0.01x floor; nominal 0.00 /s), effort 6.486, settle 2.649 s
# held-out design (80 runs, other seeds and draws): pass 1.000, wide pass 0.500, switching 0.00 /s (nominal 0.00 /s), settle 2.650 s
# search wall time 48 s with 1 worker(s)
#
# Phase 1: conventional attitude setting (paper Table 2; docs/SCENARIOS.md "Phase 1").
# A gains file: layered over the phase file config/phase1_attitude_setting.yaml (later wins):
#   ros2 run adrc_attitude <node> --ros-args --params-file config/phase1_attitude_setting.yaml \
#     --params-file config/tuned/enhanced/phase1_attitude_setting.yaml
# and in every tool: PHASE --gains config/tuned/enhanced/phase1_attitude_setting.yaml
# Angles in degrees, accelerations in deg/s^2 (the paper's units); SI on the topics.
controller:
  ros__parameters:
    axes: [rx, rz]
    inertia_kgm2: [50.0, 50.0]          # model inertia: torque = I * a_c * u
    rate_hz: 500.0                      # what the Python graph holds on 2 cores (README)
    feedback_timeout_s: 0.05
    setpoint_min_deg: -30.0
    setpoint_max_deg: 30.0
    controller_type: enhanced  # tuned (phase1_attitude_setting-enhanced-s0 #135); was enhanced
    a_c_deg_s2: 5.0                     # Table 2
    r_deg_s2: 2.68148  # tuned (phase1_attitude_setting-enhanced-s0 #135); was 3.0
    h0: 0.118861  # tuned (phase1_attitude_setting-enhanced-s0 #135); was 0.1
    e_max_deg: 0.01                     # Table 2
    theta_d0_deg: 0.00358534  # tuned (phase1_attitude_setting-enhanced-s0 #135); was 0.001
    k_d_deg_per_deg_s2: 0.01            # Table 2
    theta_d_max_deg: 0.004              # project's clamp (docs/MATH.md s5, adaptive.py)
    beta01: -20.0                       # Table 2
    beta02: -300.0                      # Table 2
    beta03: -20.0                       # Table 2
    delta_deg: 0.0131824  # tuned (phase1_attitude_setting-enhanced-s0 #135); was 0.01
    switching_tau_s: 0.200982  # tuned (phase1_attitude_setting-enhanced-s0 #135); was 0.12
    observer_input: applied  # set by tune --set; was sent
    neso_omega_o_rad_s: 14.9812  # tuned (phase1_attitude_setting-enhanced-s0 #135)
    fine_omega_c_rad_s: 11.3493  # tuned (phase1_attitude_setting-enhanced-s0 #135)
