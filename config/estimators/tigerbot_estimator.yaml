# The push estimator and the IMU-only baseline detector for TigerBot (docs/estimation.md).
# The current-sense chain's nominal values (ADC bits, reference, INA196 gain, shunt, RC constant,
# K, idle current) and the channel → joint map come from the robot YAML; per-channel
# calibration below overrides them where a board differs.

robot: ../robots/tigerbot/tigerbot.yaml   # relative to this file

current:
  undo_filter_lag: true      # invert the 47 ms RC low-pass with a lead-lag ...
  lag_smoothing_s: 0.008     # ... whose smoothing constant sets the new corner (~20 Hz)
  saturation_margin_counts: 0  # counts >= 1023 - margin are saturated
  max_age_s: 0.05            # older current samples are stale
  calibration: []            # e.g. - {channel: 3, offset_counts: 1.5, shunt_ohm: 0.081}

baseline:
  learn_s: 0.5               # standing currents learned over the first half second
  track_tau_s: 20.0          # then followed slowly while nothing happens
  relearn:                   # learned again once the robot stands somewhere new (docs/estimation.md,
    enabled: true            # "A new stance"): only after the legs' command moved ...
    after_move_rad: 0.1      # ... this far from the pose the baseline was learned in ...
    at_pose_rad: 0.02        # ... and came back within this (a step and its return, a pose answer)
    still_s: 0.3             # then still this long: rates below still_radps, no window open,
    still_radps: 0.05        # nothing saturated (the onset statistic may stay high) ...
    learn_s: 0.2             # ... the mean over this long
    steady_Nm: 0.02          # refused if the window's halves differ by more on a channel (growing)
    max_shift_Nm: 0.5        # or a channel's baseline would move further (a push leant on it)

# The planes' joint sets (docs/method.md §5.2): the knees left out, as in thesis §13.2.
planes:
  sagittal: [LAL, RAL, LH, RH]
  coronal: [LAR, RAR, LLR, RLR]

imu:                         # base-frame rates from the IMU's axes (x forward, y left, z up)
  pitch_axis: 1
  pitch_sign: 1
  roll_axis: 0
  roll_sign: 1
  max_age_s: 0.05
  tilt_tau_s: 1.0

detector:
  kind: ramp_fit             # lead_lag | ramp_fit (docs/estimation.md, "Onset detection")
  ramp:                      # ramp_fit: the RC's step response fitted per channel ...
    window_samples: 10       # ... to the last 10 raw samples ...
    reference_samples: 20    # ... against the mean of the 20 before them
    sample_period_s: 0.001   # the board's sample period
    onset_roll_Nm: 0.1       # the roll channels' threshold (trained: tuned.onset_roll_Nm)
  onset_Nm: 0.12             # lead_lag: leg channels' external torque sum over its floor ...
                             # ramp_fit: the pitch channels' fitted torque change (trained)
  onset_rate_Nmps: 2.0       # lead_lag: ... rising at least this fast ...
  onset_samples: 1           # ... for this many samples in a row
  end_Nm: 0.06
  end_s: 0.15
  classify_s: 0.2            # region, class and N·m decided this long after the onset
  rate_smoothing_s: 0.01

own_motion:                  # what the commanded motion draws, subtracted (docs/estimation.md)
  enabled: false             # off: from the command it predicts the currents worse than gravity alone (docs/estimation.md)
  tracking_lag_s: 0.03       # the servo's output lags the command: derivative_s 0.02 + 0.1 rad / 9.5 rad/s
  mechanical_lag_s: 0.005    # and the limbs' inertia a little more
  noload_A: 0.145            # RS-1270 "operating 150 mA" less idle: a turning motor's current ...
  noload_full_speed_radps: 0.5   # ... reached from this speed up
  max_torque_Nm: 3.43        # the predicted effort capped at the RS-1270's stall torque

magnitude:                   # classes on the estimated peak torque about the feet
  soft_max_Nm: 2.75
  medium_max_Nm: 5.5

not_a_push:
  fall_tilt_rad: 0.5
  fall_rate_radps: 2.5
  slip_roll_Nm: 0.4
  slip_gyro_radps: 0.15
  off_centre_share: 0.65
  rebound_fraction: 1.0      # until the body has settled (rates below settled_radps and the
  settled_radps: 0.05        # onset statistic below its threshold for settled_s, or rebound_max_s
  settled_s: 0.3             # after the last push's onset), an event no larger than this × the
  rebound_max_s: 3.0         # last push is its rebound: withdrawn

imu_only:                    # the baseline detector, tuned to the same false-alarm rate
  gyro_radps: 0.1
  accel_mps2: 0.6
  samples: 3
  # Its estimate for a controller (docs/estimation.md, "The IMU-only estimate"): the body's
  # angular acceleration, the gyro differenced and low-passed over alpha_smoothing_s; high or
  # low on the body judged over height_window_s from the onset.
  alpha_smoothing_s: 0.02
  height_window_s: 0.01
  # Its torque in the current estimator's plane-sum scale (the median ratio of their peaks
  # over the push window, tuning seed, hold and poise; docs/estimation.md).
  plane_sum_scale: 0.42

classifier:
  kind: logistic             # rules | lda | logistic (the rules and the trained one always run;
                             # this one is reported). lda / logistic: how --train fits the linear
                             # classifier (the loop scores it alike)
  trained_file: tigerbot_trained.yaml   # written by poise-campaign --train
  training:                  # poise-campaign --train's settings
    lda_shrinkage: 0.05      # kind lda: pooled covariance shrunk this far to its diagonal
    logistic_l2: 0.001       # kind logistic: L2 penalty on the standardised weights ...
    logistic_iterations: 3000  # ... full-batch gradient steps from zero ...
    logistic_step: 0.5       # ... of this size (deterministic)
    magnitude_ridge: 0.1     # the magnitude regression's ridge, on standardised inputs
  rules:                     # docs/method.md §7.3's trends, ratios tuned on training seeds
    coronal_ratio: 0.5
    one_leg_ratio: 1.2
    thigh_hip_ratio: 0.6
    pelvis_hip_ratio: 0.1
    side_ratio: 1.2
    yaw_side_ratio: 0.05
    knee_roll_ratio: 0.6
