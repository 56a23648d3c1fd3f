# Phase 1: conventional attitude setting (paper Table 2; docs/SCENARIOS.md "Phase 1").
# The enhanced controller's gains are the ones `tune` found (each line marked "tuned",
# with the value of the paper's file, config/paper/phase1_attitude_setting.yaml, beside it):
#   tune config/paper/phase1_attitude_setting.yaml --controller enhanced --trials 200 --seed 0 --timing config/timing_live_2core.json --set observer_input=applied --wide 32 --max-switching 5 --min-wide 0.5
# Why they ship: docs/tools.md "Tuning" and results/LIVE.md. Everything else is the
# paper's file.
# Load with: ros2 run adrc_attitude <node> --ros-args --params-file <this file>
# Angles in degrees, accelerations in deg/s^2 (the paper's units); SI on the topics.
controller:
  ros__parameters:
    axes: [rx, rz]
    inertia_kgm2: [50.0, 50.0]          # model inertia: torque = I * a_c * u
    rate_hz: 500.0                      # what the Python graph holds on 2 cores (README)
    feedback_timeout_s: 0.05
    setpoint_min_deg: -30.0
    setpoint_max_deg: 30.0
    controller_type: enhanced
    a_c_deg_s2: 5.0                     # Table 2
    r_deg_s2: 2.68148  # tuned; the paper's file: 3.0 (Table 2 gives 5 (= a_c): r < a_c - |a_d| is needed to follow the profile; braking margin (README, "Test phases"))
    h0: 0.118861  # tuned; the paper's file: 0.1 (Table 2)
    e_max_deg: 0.01                     # Table 2
    theta_d0_deg: 0.00358534  # tuned; the paper's file: 0.001 (Table 2)
    k_d_deg_per_deg_s2: 0.01            # Table 2
    theta_d_max_deg: 0.004              # project's clamp (docs/MATH.md s5, adaptive.py)
    beta01: -20.0                       # Table 2
    beta02: -300.0                      # Table 2
    beta03: -20.0                       # Table 2
    delta_deg: 0.0131824  # tuned; the paper's file: 0.01 (not in the paper: 20x the sensor noise RMS; 0.005 left no margin for the live timing (README))
    switching_tau_s: 0.200982  # tuned; the paper's file: 0.12 (s = e + tau*e_dot (docs/MATH.md s5))
    neso_omega_o_rad_s: 14.9812  # tuned; not in the paper (0: the Table betas)
    fine_omega_c_rad_s: 11.3493  # tuned; not in the paper (0: none, the relay alone; docs/MATH.md 5c)
    observer_input: applied   # not in the paper (which integrates the command as computed:
    #                           sent): the drive's report in JointState.effort; docs/MATH.md 4
plant:
  ros__parameters:
    axes: [rx, rz]
    inertia_kgm2: [50.0, 50.0]
    torque_limit_nm: [4.3633, 4.3633]   # I * a_c = 50 * 5 deg/s^2
    relay_torque_nm: [4.3633, 4.3633]
    plant_rate_hz: 2500.0
    seed: 1
    disturbance_axes: [rx, rz]
    bias_deg_s2: 0.2
    sine_amp_deg_s2: 0.2
    sine_freq_hz: 0.2
    noise_rms_deg_s2: 0.05
    noise_bandwidth_hz: 5.0
    coulomb_deg_s2: 0.05
    sensor_rate_hz: 500.0
    sensor_noise_deg: 0.0005
    sensor_quantisation_deg: 0.0001
sequencer:
  ros__parameters:
    axes: [rx, rz]
    duration_s: 15.0
    times_s: [1.0, 8.0]
    targets_deg:
      rx: [5.0, 0.0]
      rz: [-4.0, 0.0]
scoring:
  ros__parameters:
    tolerance_deg: 0.01
    settle_limit_s: 3.0
    overshoot_limit_deg: 0.01
