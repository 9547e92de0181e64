# Controller settings for the balance policy (docs/policy.md). Paths relative to this file.
# Absent fields keep their defaults (policy/balance/policy_config.hpp); unknown ones are errors.
robot: ../robots/tigerbot/tigerbot.yaml
pose_table: pose_table.yaml
controller: poise            # poise | thesis | passive | ankle | hip | imu_step

limits:
  servo_speed_radps: 9.5     # RS-1270: 60 deg / 0.11 s
  max_dt_s: 0.02             # a late cycle moves no further than one of 20 ms
  margin_rad: 0.0            # inside the URDF limits

# The thesis's Mult law (docs/method.md §8.2), in summed counts over the standing baseline.
thesis:
  forward_counts: 350        # falling forwards (pushed from behind), TigerBot
  backward_counts: 1000      # falling backwards (pushed from the front): heavy feet
  coronal_counts: 350
  a: 1.0                     # Mult = a*sqrt(rise) + b*present
  b: 0.01
  in_scale: 0.004            # progress per Mult per cycle, rising
  out_scale: 0.001           # ... falling (slower)
  steady_counts: 5
  counts_to_Nm: 0.0021       # 3.05 mA/count * 0.69 N·m/A, for the magnitude bin

# poise's damped law (default).
damped:
  onset_Nm: 1.0              # external torque that starts countering: ~14x the quiet-standing
                             # peak of the plane sums in the sim (0.04-0.07 N·m, 8 seeds)
  full_Nm: 50                # torque for the full pose: shallow poses (0.3 of the table at
                             # 15 N·m); deeper ones (10, 5) survived no more and returned less
  omega_in_radps: 25.0       # critically damped going in
  omega_out_radps: 5.0       # ... and coming back (slower)
  gyro_ff_s: 0.4             # progress rate per rad/s of fall rate
  still_radps: 0.25          # the body is still below this gyro rate
  rising_Nmps: 0.5
  release_fraction: 0.5
  again_fraction: 1.0        # holding/returning: a new push must exceed the last one's peak
  hold_min_s: 0.15
  hold_max_s: 1.5

# poise's body feedback (docs/policy.md): offsets on both legs in every state but safe and the
# last approach to the stance. URDF joint senses, pitch about +y, roll about +x: positive
# gains are stabilising. tilt against the standing tilt (low-passed while standing).
feedback:
  ankle_kp_pitch: 0.0        # rad per rad of tilt
  ankle_kd_pitch: 0.2        # rad per rad/s of pitch rate
  hip_kd_pitch: 0.1
  ankle_kp_roll: 0.0
  ankle_kd_roll: 0.0
  hip_kd_roll: 0.0
  max_rad: 0.35
  tilt_ref_tau_s: 0.5
  deadband_radps: 0.05       # gyro rates within this count as still
  push_ankle_kd_pitch: 0.4   # extra ankle damping for boost_s after the currents show a push
  boost_s: 0.2
  # A push low on the body (legs, pelvis: the torso turns against its shove, push_height.hpp)
  # is damped with these pitch gains instead, judged over the first low_push_window_s after its
  # detection and kept until the robot stands again; no boost. Ankle damping on a low push
  # tipped the robot: it damps the torso's turn, which is not the body's fall there.
  low_push_window_s: 0.01
  low_ankle_kd_pitch: 0.0
  low_hip_kd_pitch: 0.1

# IMU PD baselines: offset = clamp(kp*(tilt - standing tilt) + kd*rate, +-max_rad), URDF joint
# senses (pitch about +y, roll about +x): positive gains are stabilising.
# ankle: a pure damper. A P term on the tilt (kp_pitch 1.0) turns the torso it measures one
# for one, and with the servos' lag and play the settled robot falls over by itself within
# 2 s. kd_pitch 0.2 survives half a N·m more in the R1 sweep but is not still: in quiet standing
# it sways at 0.07 rad/s and after 4-6 s at 1.5 rad/s; 0.1 stays as still as holding, and comes
# back to standing after the pushes it survives (docs/policy.md, Baselines).
ankle: {kp_pitch: 0.0, kd_pitch: 0.1, kp_roll: 0.0, kd_roll: 0.05, max_rad: 0.35}
hip: {kp_pitch: 1.5, kd_pitch: 0.08, kp_roll: 1.0, kd_roll: 0.05, max_rad: 0.5}

# Back to the same stance every time despite backlash: last approach from approach_side.
return:
  approach_rad: 0.02
  approach_side: 1
  settle_speed_radps: 0.5
  at_stance_rad: 0.002

# The standing command holds the sideways sway from both sides (policy_config.hpp,
# StanceSettings; docs/policy.md, "The sway preload"): each leg's hip and ankle roll are commanded
# a sway of the pelvis towards that leg's side, 1.6x the roll servos' deadband (2 us at
# 636.62 us/rad: 0.00314 rad). 0 leaves the stance leaning against one edge of the band, and a
# push from that side meets stiffer legs than one from the other. Shipped at 0: the legs holding
# each other raise the currents' quiet-standing peaks (0.0251 -> 0.0295 N·m pitch, 0.0222 ->
# 0.0286 roll on 800 seed-1 trials), which costs the estimator its latency goal (current / IMU
# p50 1.20-1.21, goal <= 1.2) and gives healthy standing legs limp verdicts. The step answers
# play on 0.005 (docs/policy.md, "Step answers": the profile that turns them on sets it).
stance:
  sway_preload_rad: 0.0

# The capture step (policy/balance/capture_step.hpp, docs/policy.md): poise and the imu_step
# baseline step when the capture point (linear inverted pendulum over the soles, from the robot
# model's standing COM and soles) lies beyond the soles by more than recoverable_m. poise also
# moves the prediction by the push torque the currents measure, as if it lasted push_horizon_s.
step:
  enabled: false             # poise steps (imu_step always does); off: its capture steps do not
                             # catch a fall, and the step answers (step_table:) reach 3.0x
                             # passive from the front, 1.7-2.2x from behind, but 8 of 11 stepped
                             # survivors end standing (docs/policy.md, "Step answers")
  capture: true              # the closed-form capture step for falls the step table (a top-level
                             # step_table: FILE, written by poise-ga steps) has no answer for
  answer_high_mps2: 3.0      # an answer only if the torso's forward specific force, towards the
                             # fall, is this high at the decision: chest pushes 4.7-13, hard shoves
                             # on the legs at most 1.1 (they tip the torso as fast)
  quiet_after_s: 3.0         # standing again after a step, pushes count once the estimator has
                             # learned its baseline in the new stance (1.0-2.8 s after standing
                             # in the R1 sweeps), at the latest this long after
  answer_side_pitch_share: 0.4  # a side answer only if the pitch rate is at most this share of the
                             # roll rate at the decision: side pushes 0.25 at most, hard shoves on
                             # one leg 0.5-1.8 (they roll the torso as fast)
  recoverable_m: 0.03        # ξ this far beyond the soles before a step: the stance holds the rest
  push_horizon_s: 0.05
  margin_m: 0.02             # the stepping sole's centre lands this far beyond the capture point
  max_step_m: 0.08           # within this of the foot's standing place: what the swing reaches in time
  min_width_m: 0.08          # sole centres at least this far apart sideways: no leg crossing
  lift_m: 0.04               # the stance knee sags under the whole weight: a lower lift touches early
  press_m: 0.005
  swing_min_s: 0.12
  stance_drop_m: 0.0         # the stance knee bends: the hips come down, the swing foot reaches further
  pre_shift_m: 0.0           # before the lift the pelvis moves this far towards the stance foot,
  pre_shift_s: 0.0           # over this long (both feet down): the weight over the stance sole
  replan_until: 0.7          # the landing point follows the capture point for this share of the swing
  carry_until: 0.4           # the foot is commanded over the landing point by this share of the swing
  servo_lag_s: 0.07          # where the foot is at touchdown: its command lagged by this
  recentre_s: 0.3            # after touchdown: pelvis level and over the middle of the feet
  still_radps: 0.3
  settle_max_s: 0.8
  shift_s: 0.45              # the return: pelvis over the stance foot, and back
  return_swing_s: 0.35       # the return: the stepped foot back beside the stance foot
  second_step_m: 0.01
  max_reach_m: 0.295         # hip to ankle centre; thigh + shin = 0.30

safe:
  recover_cycles: 20
  speed_radps: 2.0
