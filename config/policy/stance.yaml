# poise-stance: the search for the stable stance that draws the least current
# (docs/method.md §9, docs/policy.md). Stance parameters (rad), both feet flat, legs mirrored:
#   knee_rad   knee bend; ankle_rad / hip_rad: ankle and hip pitch beyond -knee/2;
#   width_rad  hip roll outwards (ankle roll back to flat).
sim: ../sim/tigerbot_sim.yaml
settle_s: 1.5          # the simulator's settling in the candidate stance
wait_s: 0.5            # then this, then the current is averaged over measure_s
measure_s: 1.0
max_tilt_deg: 1.0      # stable: the base tilt drifts less than this while measuring
max_rate_radps: 0.15   # and the gyro stays below this
check_pushes: ["R1:soft@0.3", "R1:soft@0.3,from=back"]   # finalists must survive these
check_s: 2.5
finalists: 5
refine_rounds: 4
params:
  knee_rad:  {range: [0.0, 1.2], grid: 7}
  ankle_rad: {range: [-0.06, 0.06], grid: 5}
  hip_rad:   {range: [-0.16, 0.16], grid: 5}
  width_rad: {range: [0.0, 0.1], grid: 2}
