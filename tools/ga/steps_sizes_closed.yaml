# poise-ga steps --check TABLE --config tools/ga/steps_sizes_closed.yaml: a step table's answers
# over a range of chest push sizes from the front and from behind (docs/policy.md, "Step
# answers"), played by poise in the closed loop (closed_loop, as tools/ga/steps.yaml), each push
# meeting the answer the policy picks. steps_sizes.yaml is the same open loop.
sim: ../../config/sim/tigerbot_sim.yaml             # relative to this file
estimator: ../../config/estimators/tigerbot_estimator.yaml   # the gyro's axes and sign
policy: ../../config/policy/poise.yaml              # the joint limiter's settings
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
  - {direction: front, rise_s: [0, 1], pushes: ["R1:6Nm@1.5,from=front", "R1:8Nm@1.5,from=front", "R1:9Nm@1.5,from=front", "R1:10Nm@1.5,from=front", "R1:11Nm@1.5,from=front", "R1:12Nm@1.5,from=front", "R1:13Nm@1.5,from=front", "R1:14Nm@1.5,from=front", "R1:15Nm@1.5,from=front", "R1:16Nm@1.5,from=front", "R1:17Nm@1.5,from=front", "R1:18Nm@1.5,from=front", "R1:20Nm@1.5,from=front", "R1:22Nm@1.5,from=front"]}
  - {direction: behind, rise_s: [0, 1], pushes: ["R1:9Nm@1.5,from=back", "R1:12Nm@1.5,from=back", "R1:14Nm@1.5,from=back", "R1:15Nm@1.5,from=back", "R1:16Nm@1.5,from=back", "R1:17Nm@1.5,from=back", "R1:18Nm@1.5,from=back", "R1:20Nm@1.5,from=back", "R1:22Nm@1.5,from=back", "R1:24Nm@1.5,from=back", "R1:26Nm@1.5,from=back", "R1:28Nm@1.5,from=back"]}
