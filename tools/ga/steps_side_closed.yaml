# poise-ga steps: one of the step table's side answers (policy/balance/step_table.hpp), optimised
# in the simulated TigerBot (docs/ga.md, "poise-ga steps"), as tools/ga/steps_side.yaml but in the
# closed loop; written for a push from the left, the table mirrors it.
sim: ../../config/sim/tigerbot_sim.yaml             # relative to this file
estimator: ../../config/estimators/tigerbot_estimator.yaml   # the gyro's axes and sign
policy: ../../config/policy/poise.yaml              # the joint limiter's settings
settle_s: 12.0
closed_loop: true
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
# Closed loop (closed_loop: poise's own PoseController and push estimator play the candidate, as
# in the campaign; docs/ga.md), so rise_s is the closed loop's band: the answer at the side of the
# knee for 17-19 N·m from the left, between what the stance holds (16) and where the open-loop
# answer of steps_side.yaml takes over (20). Run after steps_side.yaml, with --start
# config/policy/step_table.yaml (its knee answer is the first candidate). 16 N·m falls with it,
# so the table's band (table_rise_s) stops short of 16 N·m's rise: with it, the closed-loop check
# (steps_side_sizes_closed.yaml, seed 1) steps from 17 N·m on and not at 16.
answers:
  - {group: side_knee, direction: from_left, rise_s: [0.0135, 0.0175], table_rise_s: [0.0135, 0.0155],
     pushes: ["R10:16Nm@1.5,from=left", "R10:17Nm@1.5,from=left", "R10:19Nm@1.5,from=left"]}
