# poise-ga poses: what a step can do against a push at the side (docs/policy.md, "Measured: the
# answers from the side"): as r1_lunge.yaml (all ten leg joints free, reached over 50 ms and held
# open loop) but with no delay at all (react_s 0: the pose starts with the push, as no detection
# can) on twice passive's side pushes (14 N·m at the shoulder, 15 at the knee, so 28 and 30),
# from the left. A held pose that survives them is a step this robot's legs and servos can make
# in time; none surviving bounds what any answer decided later can do.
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
  react_s: 0.0         # push start -> first move: none (no detection is this early)
  ramp_s: 0.05          # standing -> pose, linear
  hold_s: 2.0          # the run ends this long after the push starts
score:                 # tools/ga/pose_score.hpp
  window_s: 0.5        # the settling window at the end of the run
  gyro_limit_radps: 2.0
  current_ref_A: 10.0
  current_weight: 0.1

mirror_legs: false

# The ten leg joints (hip yaws and waist stay at standing), absolute bounds in rad, inside the
# URDF's limits.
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

# Pushes start 0.2 s into the run; the cells' magnitude is the base table's hard bin (coronal
# 1.0 N·m and above).
cells:
  - {group: side_shoulder, direction: from_left, magnitude: hard, push: "R9:28Nm@0.2,from=left"}
  - {group: side_knee, direction: from_left, magnitude: hard, push: "R10:30Nm@0.2,from=left"}
