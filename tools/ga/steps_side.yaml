# poise-ga steps: the step table's side answers (policy/balance/step_table.hpp), optimised in
# the simulated TigerBot (docs/ga.md, "poise-ga steps"); tools/ga/steps.yaml finds the chest ones.
# Each answer is played by poise itself in the closed loop (closed_loop: the push estimator on the
# simulated sensors, the policy's decision on the roll rate, countering and feedback before it)
# and scored over several push sizes at once: the size is not known when the answer starts.
# Written for pushes from the left; the table mirrors them, and a push from the right meets the
# mirror here as in the policy.
sim: ../../config/sim/tigerbot_sim.yaml             # relative to this file
estimator: ../../config/estimators/tigerbot_estimator.yaml   # the gyro's axes and sign
policy: ../../config/policy/poise.yaml              # the joint limiter's settings
sway_preload_rad: 0.005  # the stance the answers play on (docs/policy.md, "The sway preload")
settle_s: 12.0         # the sim's own: a robot settled shorter still moves, and the estimator
                       # reads its settling as pushes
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
end_weight: 0.5        # a robot up but out of the stance scores up to this much worse
swing_weight: 0.39     # ... and one that swings back past upright (the campaign's second swing:
swing_fraction: 0.2    # beyond the larger of 20 % of the first swing and 1 degree)
swing_min_deg: 1.0
end_apart_m: 0.01      # the campaign's stance test (soles' distance apart within 1 cm)
end_tilt_deg: 1.0      # ... and its return test (the base's tilt back within 1 degree)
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
# Pushes at the side of the shoulder (R9) and of the knee (R10), the sweep's half-sine 0.1 s at
# 1.5 s (the estimator learns its standing baseline first), from both sides, from what poise's
# stance no longer holds towards twice passive's (14 N·m at R9, 15 at R10); one answer a band of
# rise times (step_table.hpp): the faster the body tips, the larger the push. In the closed loop
# on seed 1 (with the sway preload, so that both sides rise alike; `--check` with
# steps_side_sizes_closed.yaml prints each rise) 14 / 15 / 16 / 17 / 18 / 19 / 20 / 21 / 22 / 24 /
# 26 N·m at the shoulder rise in 29 / 27 / 24-27 / 23-24 / 23-24 / 21-23 / 21-22 / 21-22 / 20-21 /
# 19-20 / 18 ms, at the knee in 26-27 / 19-23 / 20-21 / 18 / 16-17 / 15-17 / 14-15 / 14-15 / 13-14 /
# 12-14 / 12-13 ms, and the stance alone holds 14 at the shoulder and 16 at the knee. With
# --start, each search starts from that table's answer for its group.
answers:
  - {group: side_shoulder, direction: from_left, rise_s: [0.0235, 0.028],
     pushes: ["R9:16Nm@1.5,from=left", "R9:16Nm@1.5,from=right", "R9:18Nm@1.5,from=left", "R9:18Nm@1.5,from=right"]}
  - {group: side_shoulder, direction: from_left, rise_s: [0.0, 0.0235],
     pushes: ["R9:20Nm@1.5,from=left", "R9:20Nm@1.5,from=right", "R9:22Nm@1.5,from=left", "R9:22Nm@1.5,from=right", "R9:24Nm@1.5,from=left"]}
  - {group: side_knee, direction: from_left, rise_s: [0.0145, 0.0195],
     pushes: ["R10:17Nm@1.5,from=left", "R10:17Nm@1.5,from=right", "R10:19Nm@1.5,from=left", "R10:19Nm@1.5,from=right", "R10:21Nm@1.5,from=left"]}
  - {group: side_knee, direction: from_left, rise_s: [0.0, 0.0145],
     pushes: ["R10:22Nm@1.5,from=left", "R10:22Nm@1.5,from=right", "R10:24Nm@1.5,from=left", "R10:24Nm@1.5,from=right", "R10:26Nm@1.5,from=left"]}
