# poise-ga steps --check TABLE --config tools/ga/steps_side_sizes_closed.yaml: a step table's
# side answers over a range of push sizes at the side of the shoulder (R9) and of the knee (R10),
# from the left and from the right (the table's mirror), played by poise in the closed loop
# (closed_loop, docs/ga.md), each push meeting the answer the policy picks.
# steps_side_sizes.yaml is the same open loop, from the left.
sim: ../../config/sim/tigerbot_sim.yaml             # relative to this file
estimator: ../../config/estimators/tigerbot_estimator.yaml   # the gyro's axes and sign
policy: ../../config/policy/poise.yaml              # the joint limiter's settings
sway_preload_rad: 0.005  # the stance the answers play on (docs/policy.md, "The sway preload")
settle_s: 12.0
closed_loop: true
evals: 600             # per answer
seed: 1
cmaes_sigma0: 0.3      # fraction of each parameter's range
cmaes_population: 12   # CMA-ES lambda, about 4 + 3 ln(24)
cmaes_initial_sample: 60
trigger_radps: 0.35    # the policy's rule, written into the table
early_radps: 0.05     # the rise time runs from the last cycle the rate was below this
trigger_window_s: 0.05 # from the push's start here; from its detection (~15 ms later) in poise
after_s: 3.5           # each run ends this long after the push's start
end_weight: 0.8        # a robot up but out of the stance scores up to this much worse
end_apart_m: 0.01      # the campaign's stance test (soles' distance apart within 1 cm)
score: {window_s: 0.5, gyro_limit_radps: 2.0, current_ref_A: 10.0, current_weight: 0.1}
timing:                # bounds of the four durations, s
  lunge_s: [0.03, 0.15]    # standing -> the lunge
  hold_s: [0.05, 0.8]      # the lunge held (landing)
  recover_s: [0.1, 0.8]    # -> the recovering pose
  stand_s: [0.2, 1.2]      # -> the standing pose
# The ten leg joints, absolute bounds in rad (tools/ga/poses.yaml's); hip yaws and waist stay.
joints:
  l_hip_roll:    [-0.35, 0.35]
  l_hip_pitch:   [-1.0, 0.4]
  l_knee:        [0.0, 1.5]
  l_ankle_pitch: [-0.9, 0.4]
  l_ankle_roll:  [-0.35, 0.35]
  r_hip_roll:    [-0.35, 0.35]
  r_hip_pitch:   [-1.0, 0.4]
  r_knee:        [0.0, 1.5]
  r_ankle_pitch: [-0.9, 0.4]
  r_ankle_roll:  [-0.35, 0.35]
answers:
  - {group: side_shoulder, direction: from_left, rise_s: [0, 1], pushes: ["R9:14Nm@1.5,from=left", "R9:15Nm@1.5,from=left", "R9:16Nm@1.5,from=left", "R9:17Nm@1.5,from=left", "R9:18Nm@1.5,from=left", "R9:19Nm@1.5,from=left", "R9:20Nm@1.5,from=left", "R9:21Nm@1.5,from=left", "R9:22Nm@1.5,from=left", "R9:24Nm@1.5,from=left", "R9:26Nm@1.5,from=left", "R9:28Nm@1.5,from=left"]}
  - {group: side_shoulder, direction: from_right, rise_s: [0, 1], pushes: ["R9:14Nm@1.5,from=right", "R9:15Nm@1.5,from=right", "R9:16Nm@1.5,from=right", "R9:17Nm@1.5,from=right", "R9:18Nm@1.5,from=right", "R9:19Nm@1.5,from=right", "R9:20Nm@1.5,from=right", "R9:21Nm@1.5,from=right", "R9:22Nm@1.5,from=right", "R9:24Nm@1.5,from=right", "R9:26Nm@1.5,from=right", "R9:28Nm@1.5,from=right"]}
  - {group: side_knee, direction: from_left, rise_s: [0, 1], pushes: ["R10:14Nm@1.5,from=left", "R10:15Nm@1.5,from=left", "R10:16Nm@1.5,from=left", "R10:17Nm@1.5,from=left", "R10:18Nm@1.5,from=left", "R10:19Nm@1.5,from=left", "R10:20Nm@1.5,from=left", "R10:21Nm@1.5,from=left", "R10:22Nm@1.5,from=left", "R10:24Nm@1.5,from=left", "R10:26Nm@1.5,from=left", "R10:28Nm@1.5,from=left"]}
  - {group: side_knee, direction: from_right, rise_s: [0, 1], pushes: ["R10:14Nm@1.5,from=right", "R10:15Nm@1.5,from=right", "R10:16Nm@1.5,from=right", "R10:17Nm@1.5,from=right", "R10:18Nm@1.5,from=right", "R10:19Nm@1.5,from=right", "R10:20Nm@1.5,from=right", "R10:21Nm@1.5,from=right", "R10:22Nm@1.5,from=right", "R10:24Nm@1.5,from=right", "R10:26Nm@1.5,from=right", "R10:28Nm@1.5,from=right"]}
