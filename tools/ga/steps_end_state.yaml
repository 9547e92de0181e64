# poise-ga steps --config tools/ga/steps_end_state.yaml: the step table's chest answers
# (policy/balance/step_table.hpp), optimised in the
# simulated TigerBot (docs/ga.md, "poise-ga steps"). Each answer is played by poise itself in the
# closed loop (closed_loop: the push estimator on the simulated sensors, the policy's decision,
# countering and feedback before it) and scored over several push sizes at once: the size is not
# known when the answer starts.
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
# The chest answers again, each scored over its band's pushes and the next sizes past them that
# the sweeps reach (docs/policy.md, "Step answers": the first sets left 13-14 N·m from behind off
# their standing distance apart, and 20-23 N·m swinging back past upright): tools/ga/steps.yaml's
# settings, three of its four answers (the one for 10-14 N·m from the front is left as it is),
# four pushes each. Run with --start the table to improve; an answer no candidate beats stays.
# `start`: without --start, the first candidate's lunge (tools/ga/steps.yaml's).
lunge_front: &lunge_front {l_ankle_pitch: -0.3697, l_ankle_roll: 0.1111, l_hip_pitch: -0.6455, l_hip_roll: -0.0079, l_knee: 0.6255, r_ankle_pitch: -0.7857, r_ankle_roll: -0.1327, r_hip_pitch: -0.9631, r_hip_roll: 0.1301, r_knee: 0.1459}
lunge_behind: &lunge_behind {l_ankle_pitch: -0.6382, l_ankle_roll: 0.1172, l_hip_pitch: -0.8187, l_hip_roll: -0.0350, l_knee: 1.4599, r_ankle_pitch: -0.1090, r_ankle_roll: -0.1549, r_hip_pitch: 0.1977, r_hip_roll: 0.0172, r_knee: 1.5000}
answers:
  - {direction: front, rise_s: [0.0, 0.0215], start: *lunge_front,
     pushes: ["R1:16Nm@1.5,from=front", "R1:18Nm@1.5,from=front", "R1:20Nm@1.5,from=front", "R1:21Nm@1.5,from=front"]}
  - {direction: behind, rise_s: [0.0155, 0.0175], table_rise_s: [0.0155, 0.0185], start: *lunge_behind,
     pushes: ["R1:14Nm@1.5,from=back", "R1:15Nm@1.5,from=back", "R1:16Nm@1.5,from=back", "R1:17Nm@1.5,from=back"]}
  - {direction: behind, rise_s: [0.0, 0.0155], start: *lunge_behind,
     pushes: ["R1:18Nm@1.5,from=back", "R1:20Nm@1.5,from=back", "R1:22Nm@1.5,from=back", "R1:23Nm@1.5,from=back"]}
