# poise-ga poses: the lunge (docs/policy.md, "Step answers"): as r1_bound.yaml (reached 20 ms
# after the push starts over 50 ms, held open loop), but all ten leg joints free (no
# mirror_legs), on twice passive's R1 push (7.5 N·m from the front, 11 from behind). The poses
# found are lunges: one leg swings out and its foot lands away from where it stood. They start
# tools/ga/steps.yaml's search for the step table's answers.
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
  react_s: 0.02        # push start -> first move (the estimator's detection time)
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

# The policy's table entries (config/policy/pose_table.yaml, docs/policy.md) to optimise, each
# with the push that stands for it: a region of the entry's group (chest R1, shoulder R2, thigh
# R6, shin R7 -- the left side, the loader mirrors them -- side_shoulder R9, side_knee R10), from
# the entry's direction, with a peak torque about the feet inside the entry's bin of the base
# table (sagittal soft < 0.8 <= medium < 1.6 <= hard N·m, coronal 0.5 and 1.0). Soft and medium
# stand for their bins; hard is 8 N·m, where the standing robot falls from a chest push from the
# front. Pushes start 0.2 s into the run. `--cells NAME,...` picks some (NAME = group_direction_
# magnitude, e.g. chest_front_hard).
cells:
  - {group: chest, direction: front, magnitude: hard, push: "R1:15Nm@0.2,from=front"}
  - {group: chest, direction: behind, magnitude: hard, push: "R1:22Nm@0.2,from=back"}
