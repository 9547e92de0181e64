# poise-campaign: hard pushes low on the body (docs/policy.md, "Low pushes"): the estimation
# campaign (../estimators/tigerbot_campaign.yaml) with its hard class raised to 8-14 N·m,
# where the standing robot falls on about 4 in 10 pushes. Run with --regions R4,R5,R6,R7,R8
# --magnitudes hard --controllers poise,hold. Paths are relative to this file.
sim: ../sim/tigerbot_sim.yaml                 # relative to this file
estimator: ../estimators/tigerbot_estimator.yaml

rate_hz: 1000                 # one estimator + controller step per simulated millisecond
push_time_s: [1.0, 1.5]       # push start drawn uniformly here (the baseline learns over 0.5 s)
after_push_s: 1.5
quiet_trial_s: 10.0           # quiet-standing trials (false alarms per minute)
direction_jitter_deg: 20.0    # around front/back (sagittal regions) or left/right (R9, R10)
duration_s: [0.08, 0.12]      # half-sine push length
# Peak torque about the feet per magnitude class (uniform within), N·m. The classes' bounds in
# the estimator (soft <= 2.75 < medium <= 5.5 < hard) sit between these ranges.
magnitudes:
  soft:   {sagittal_Nm: [1.0, 2.0], coronal_Nm: [1.0, 2.0]}
  medium: {sagittal_Nm: [3.5, 5.0], coronal_Nm: [3.5, 5.0]}
  hard:   {sagittal_Nm: [8.0, 14.0], coronal_Nm: [8.0, 14.0]}
saturation_Nm: 5.0            # the standing robot's feet tip above this (docs/sim.md)
# Where within its region a push lands (a point drawn at random within the region's area): an
# offset from the sim's point for the region (config/sim/tigerbot_sim.yaml), in that link's frame,
# drawn uniformly per axis (m). The areas do not overlap and stay on the link's surface patch the
# region names (torso 0.10 × 0.16 × 0.20 m, thigh and shin 0.15 m long, pelvis 0.06 m tall).
# Sagittal pushes vary across (y) and up-down (z), coronal ones fore-aft (x) and up-down (z).
push_areas:
  R1:  {y: [-0.03, 0.03], z: [-0.03, 0.02]}    # chest: torso z 0.10 .. 0.15, |y| <= 0.03
  R2:  {y: [-0.03, 0.0],  z: [-0.02, 0.02]}    # left shoulder: y 0.05 .. 0.08, z 0.15 .. 0.19
  R3:  {y: [0.0, 0.03],   z: [-0.02, 0.02]}    # right shoulder: mirrored
  R4:  {y: [-0.015, 0.015], z: [-0.025, 0.03]} # right thigh: 0.02 .. 0.075 m above the knee
  R5:  {y: [-0.015, 0.015], z: [-0.03, 0.02]}  # right shin: 0.02 .. 0.07 m below the knee
  R6:  {y: [-0.015, 0.015], z: [-0.025, 0.03]} # left thigh
  R7:  {y: [-0.015, 0.015], z: [-0.03, 0.02]}  # left shin
  R8:  {y: [-0.04, 0.04], z: [-0.02, 0.02]}    # pelvis
  R9:  {x: [-0.03, 0.03], z: [-0.02, 0.02]}    # shoulder, coronal (side the push comes from)
  R10: {x: [-0.015, 0.015], z: [-0.02, 0.02]}  # knee, coronal
