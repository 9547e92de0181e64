# poise-ga steps: the step table's side answers (policy/balance/step_table.hpp), optimised in
# the simulated TigerBot (docs/ga.md, "poise-ga steps"); tools/ga/steps.yaml finds the chest ones.
# Each answer is played open loop from the policy's decision (the roll rate the way the push tips
# the torso beyond trigger_radps) and scored over several push sizes at once: the size is not
# known when the answer starts. Written for pushes from the left; the table mirrors them.
sim: ../../config/sim/tigerbot_sim.yaml             # relative to this file
estimator: ../../config/estimators/tigerbot_estimator.yaml   # the gyro's axes and sign
policy: ../../config/policy/poise.yaml              # the joint limiter's settings
settle_s: 1.0
evals: 800             # per answer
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
# Pushes at the side of the shoulder (R9) and of the knee (R10), from the left (the sweep's
# half-sine 0.1 s), from what the stance no longer holds towards twice passive's (14 N·m at R9,
# 15 at R10); one answer a band of rise times (step_table.hpp): the faster the body tips, the
# larger the push. Pushes start 0.4 s in (the gyro's bias is learned over the 0.3 s before). No
# `start`: the search starts from the standing pose. table_rise_s: the band the policy plays each
# answer for, set from the closed loop one push size at a time on seed 1 (poise-campaign
# --step-push, docs/policy.md "Step answers"): poise counters from the push's detection, which
# tips the torso faster after a push at the knee than here (R10 from the left 16 / 20 / 24 N·m:
# 25 / 18 / 11 ms open loop). The knee's answer stands at 18-24 N·m in the closed loop and falls
# at 16-17, which the stance alone holds up to 16: its band plays it from 18 N·m on.
answers:
  - {group: side_shoulder, direction: from_left, rise_s: [0.0, 0.026], table_rise_s: [0.0235, 0.028],
     pushes: ["R9:16Nm@0.4,from=left", "R9:18Nm@0.4,from=left", "R9:20Nm@0.4,from=left"]}
  - {group: side_shoulder, direction: from_left, rise_s: [0.0, 0.0225], table_rise_s: [0.0, 0.0235],
     pushes: ["R9:20Nm@0.4,from=left", "R9:24Nm@0.4,from=left", "R9:28Nm@0.4,from=left"]}
  - {group: side_knee, direction: from_left, rise_s: [0.0, 0.026], table_rise_s: [0.0, 0.0145],
     pushes: ["R10:16Nm@0.4,from=left", "R10:20Nm@0.4,from=left", "R10:24Nm@0.4,from=left"]}
