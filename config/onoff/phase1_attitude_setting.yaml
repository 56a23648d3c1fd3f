# Tuned by: tune config/phase1_attitude_setting.yaml --gains config/paper/phase1_attitude_setting.yaml --controller enhanced --trials 200 --seed 0 --actuator relay --timing config/timing_live_tails.json --set observer_input=applied --wide 32 --max-switching 5.4
# study 'phase1_attitude_setting-enhanced-relay-s0' (NSGA-II, population 10), 200 complete trials, chosen trial #27
# design: 8 nominal + 16 mild-joint runs + 32 wide-joint runs, controller ticks from the timing model config/timing_live_tails.json; objectives of the chosen trial: pass 0.958, wide pass 0.375, switching 6.15 /s (2.03x floor; nominal 5.00 /s), effort 7.130, settle 2.946 s
# held-out design (80 runs, other seeds and draws): pass 0.958, wide pass 0.219, switching 5.57 /s (nominal 5.18 /s), settle 2.947 s
#
# Phase 1: conventional attitude setting (paper Table 2; docs/SCENARIOS.md "Phase 1").
# A gains file: layered over the phase file config/phase1_attitude_setting.yaml (later wins):
#   ros2 run adrc_attitude <node> --ros-args --params-file config/phase1_attitude_setting.yaml \
#     --params-file config/onoff/phase1_attitude_setting.yaml
# and in every tool: PHASE --gains config/onoff/phase1_attitude_setting.yaml
# Angles in degrees, accelerations in deg/s^2 (the paper's units); SI on the topics.
controller:
  ros__parameters:
    axes: [rx, rz]
    inertia_kgm2: [50.0, 50.0]          # model inertia: torque = I * a_c * u
    rate_hz: 500.0                      # what the Python graph holds on 2 cores (README)
    feedback_timeout_s: 0.05
    setpoint_min_deg: -30.0
    setpoint_max_deg: 30.0
    controller_type: enhanced  # tuned (phase1_attitude_setting-enhanced-relay-s0 #27); was enhanced
    a_c_deg_s2: 5.0                     # Table 2
    r_deg_s2: 2.37688  # tuned (phase1_attitude_setting-enhanced-relay-s0 #27); was 3.0
    h0: 0.1                             # Table 2
    e_max_deg: 0.01                     # Table 2
    theta_d0_deg: 0.001                 # Table 2
    k_d_deg_per_deg_s2: 0.01            # Table 2
    theta_d_max_deg: 0.004              # project's clamp (docs/MATH.md s5, adaptive.py)
    beta01: -20.0                       # Table 2
    beta02: -300.0                      # Table 2
    beta03: -20.0                       # Table 2
    delta_deg: 0.00927695  # tuned (phase1_attitude_setting-enhanced-relay-s0 #27); was 0.01
    switching_tau_s: 0.12               # s = e + tau*e_dot (docs/MATH.md s5)
    observer_input: applied  # set by tune --set; was sent
    neso_omega_o_rad_s: 17.9926  # tuned (phase1_attitude_setting-enhanced-relay-s0 #27)
    pulse_band_deg: 0.00432695  # tuned (phase1_attitude_setting-enhanced-relay-s0 #27)
    output_mode: relay  # tuned (phase1_attitude_setting-enhanced-relay-s0 #27)
    fine_omega_c_rad_s: 0.0  # the default, stated: the phase file's value must not show through
