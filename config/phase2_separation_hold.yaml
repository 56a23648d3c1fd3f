# Phase 2: separation test, hold the connector's yaw (paper Table 3; docs/SCENARIOS.md "Phase 2").
# The enhanced controller's gains are the ones `tune` found (each line marked "tuned",
# with the value of the paper's file, config/paper/phase2_separation_hold.yaml, beside it):
#   tune config/paper/phase2_separation_hold.yaml --controller enhanced --trials 200 --seed 0 --timing config/timing_live_2core.json --set observer_input=applied --wide 32 --max-switching 5 --min-wide 0.45
# Why they ship: docs/tools.md "Tuning" and results/LIVE.md. Everything else is the
# paper's file.
# Load with: ros2 run adrc_attitude <node> --ros-args --params-file <this file>
controller:
  ros__parameters:
    axes: [ry]
    inertia_kgm2: [200.0]
    rate_hz: 500.0                      # what the Python graph holds on 2 cores (README)
    feedback_timeout_s: 0.05
    setpoint_min_deg: -30.0
    setpoint_max_deg: 30.0
    controller_type: enhanced
    a_c_deg_s2: 14.0                    # Table 3
    r_deg_s2: 8.17694  # tuned; the paper's file: 1.0 (Table 3)
    h0: 0.476005  # tuned; the paper's file: 0.1 (Table 3)
    e_max_deg: 0.01                     # Table 3
    theta_d0_deg: 0.00353398  # tuned; the paper's file: 0.001 (Table 3)
    k_d_deg_per_deg_s2: 0.01            # Table 3
    theta_d_max_deg: 0.004              # project's clamp
    beta01: -60.0                       # Table 3
    beta02: -1000.0                     # Table 3
    beta03: -60.0                       # Table 3
    delta_deg: 0.002412  # tuned; the paper's file: 0.005 (not in the paper: 10x the sensor noise RMS)
    switching_tau_s: 0.0212286  # tuned; the paper's file: 0.12
    neso_omega_o_rad_s: 53.0245  # tuned; not in the paper (0: the Table betas)
    fine_omega_c_rad_s: 12.1037  # tuned; not in the paper (0: none, the relay alone; docs/MATH.md 5c)
    pulse_omega_o_rad_s: 60.0           # not in the paper: with --actuator relay, the
    pulse_filter_s: 0.1                 # on/off actuator's observer and pulse sizing (docs/MATH.md 5b)
    observer_input: applied   # not in the paper (which integrates the command as computed:
    #                           sent): the drive's report in JointState.effort; docs/MATH.md 4
plant:
  ros__parameters:
    axes: [ry]
    inertia_kgm2: [200.0]
    torque_limit_nm: [48.869]           # I * a_c = 200 * 14 deg/s^2
    relay_torque_nm: [48.869]
    plant_rate_hz: 2500.0
    seed: 2
    disturbance_axes: [ry]
    bias_deg_s2: 0.5
    sine_amp_deg_s2: 0.3
    sine_freq_hz: 0.5
    noise_rms_deg_s2: 0.05
    noise_bandwidth_hz: 5.0
    coulomb_deg_s2: 0.05
    event_times_s: [10.0]               # separation impulse
    event_durations_s: [0.2]
    event_magnitudes_deg_s2: [5.0]
    sensor_rate_hz: 500.0
    sensor_noise_deg: 0.0005
    sensor_quantisation_deg: 0.0001
sequencer:
  ros__parameters:
    axes: [ry]
    duration_s: 20.0
    times_s: [0.0]
    targets_deg:
      ry: [0.0]
scoring:
  ros__parameters:
    tolerance_deg: 0.01
    settle_limit_s: 3.0
    overshoot_limit_deg: 0.01
    hold_window_s: [2.0, 10.0]
    recovery_events_s: [10.0]
