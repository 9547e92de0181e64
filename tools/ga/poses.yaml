# poise-ga poses: the pose table's cells, optimised in the simulated TigerBot (docs/ga.md).
sim: ../../config/sim/tigerbot_sim.yaml   # relative to this file
settle_s: 1.0          # standing still before time 0 (the sim's own 3 s is for the controller)
algo: cmaes            # thesis | cmaes | sga | de | pso
evals: 300             # per cell (6 generations of 50)
seed: 1
cmaes_sigma0: 0.3      # CMA-ES first step, fraction of each joint range (pagmo default 0.5)
cmaes_population: 10   # CMA-ES lambda, its textbook 4 + 3 ln(10) (thesis GA, sga, de, pso: 50)
cmaes_initial_sample: 50 # evaluate this many first (standing + random), start from the best
base_table: ../../config/policy/pose_table.yaml   # the policy's table; entries not optimised stay

timeline:
  react_s: 0.03        # push start -> first move (the estimator's detection time)
  ramp_s: 0.3          # standing -> pose, linear
  hold_s: 2.0          # the run ends this long after the push starts
score:                 # tools/ga/pose_score.hpp
  window_s: 0.5        # the settling window at the end of the run
  gyro_limit_radps: 2.0
  current_ref_A: 10.0
  current_weight: 0.1

# true: list only left-leg joints (l_*); the right leg follows them mirrored through the
# sagittal plane (pitch equal, roll negated), in the sim and in the table: symmetric poses.
mirror_legs: false

# The ten leg joints (docs/method.md §11; hip yaws and waist stay at standing), absolute
# bounds in rad, inside the URDF's limits.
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

# The policy's table entries (config/policy/pose_table.yaml, docs/policy.md) to optimise, each
# with the push that stands for it: a region of the entry's group (chest R1, shoulder R2, thigh
# R6, shin R7 -- the left side, the loader mirrors them -- side_shoulder R9, side_knee R10), from
# the entry's direction, with a peak torque about the feet inside the entry's bin of the base
# table (sagittal soft < 0.8 <= medium < 1.6 <= hard N·m, coronal 0.5 and 1.0). Soft and medium
# stand for their bins; hard is 8 N·m, where the standing robot falls from a chest push from the
# front. Pushes start 0.2 s into the run. `--cells NAME,...` picks some (NAME = group_direction_
# magnitude, e.g. chest_front_hard).
cells:
  - {group: chest, direction: front, magnitude: soft, push: "R1:0.6Nm@0.2,from=front"}
  - {group: chest, direction: front, magnitude: medium, push: "R1:1.2Nm@0.2,from=front"}
  - {group: chest, direction: front, magnitude: hard, push: "R1:8Nm@0.2,from=front"}
  - {group: chest, direction: behind, magnitude: soft, push: "R1:0.6Nm@0.2,from=back"}
  - {group: chest, direction: behind, magnitude: medium, push: "R1:1.2Nm@0.2,from=back"}
  - {group: chest, direction: behind, magnitude: hard, push: "R1:8Nm@0.2,from=back"}
  - {group: shoulder, direction: front, magnitude: soft, push: "R2:0.6Nm@0.2,from=front"}
  - {group: shoulder, direction: front, magnitude: medium, push: "R2:1.2Nm@0.2,from=front"}
  - {group: shoulder, direction: front, magnitude: hard, push: "R2:8Nm@0.2,from=front"}
  - {group: shoulder, direction: behind, magnitude: soft, push: "R2:0.6Nm@0.2,from=back"}
  - {group: shoulder, direction: behind, magnitude: medium, push: "R2:1.2Nm@0.2,from=back"}
  - {group: shoulder, direction: behind, magnitude: hard, push: "R2:8Nm@0.2,from=back"}
  - {group: thigh, direction: front, magnitude: soft, push: "R6:0.6Nm@0.2,from=front"}
  - {group: thigh, direction: front, magnitude: medium, push: "R6:1.2Nm@0.2,from=front"}
  - {group: thigh, direction: front, magnitude: hard, push: "R6:8Nm@0.2,from=front"}
  - {group: thigh, direction: behind, magnitude: soft, push: "R6:0.6Nm@0.2,from=back"}
  - {group: thigh, direction: behind, magnitude: medium, push: "R6:1.2Nm@0.2,from=back"}
  - {group: thigh, direction: behind, magnitude: hard, push: "R6:8Nm@0.2,from=back"}
  - {group: shin, direction: front, magnitude: soft, push: "R7:0.6Nm@0.2,from=front"}
  - {group: shin, direction: front, magnitude: medium, push: "R7:1.2Nm@0.2,from=front"}
  - {group: shin, direction: front, magnitude: hard, push: "R7:8Nm@0.2,from=front"}
  - {group: shin, direction: behind, magnitude: soft, push: "R7:0.6Nm@0.2,from=back"}
  - {group: shin, direction: behind, magnitude: medium, push: "R7:1.2Nm@0.2,from=back"}
  - {group: shin, direction: behind, magnitude: hard, push: "R7:8Nm@0.2,from=back"}
  - {group: side_shoulder, direction: from_left, magnitude: soft, push: "R9:0.4Nm@0.2,from=left"}
  - {group: side_shoulder, direction: from_left, magnitude: medium, push: "R9:0.8Nm@0.2,from=left"}
  - {group: side_shoulder, direction: from_left, magnitude: hard, push: "R9:8Nm@0.2,from=left"}
  - {group: side_knee, direction: from_left, magnitude: soft, push: "R10:0.4Nm@0.2,from=left"}
  - {group: side_knee, direction: from_left, magnitude: medium, push: "R10:0.8Nm@0.2,from=left"}
  - {group: side_knee, direction: from_left, magnitude: hard, push: "R10:8Nm@0.2,from=left"}
