# poised: TigerBot (docs/method.md §1). Paths relative to this file; each part validates its own.
robot: robots/tigerbot/tigerbot.yaml      # URDF + servo channels, current-sense map, poses
sim: sim/tigerbot_sim.yaml                # the simulated robot (--driver sim)
hw: hw/tigerbot_hw.yaml                   # serial boards and IMU (--driver hw, docs/hardware.md)
estimator: estimators/tigerbot_estimator.yaml
estimator_kind: current                   # current | imu (the IMU-only baseline)
policy: policy/poise.yaml                 # pose table and response laws
# poise | thesis | passive | ankle | hip. The default balances: poise survives larger chest
# pushes (R1) than passive from the front and from behind (docs/results.md 5.1), as large side
# pushes (R9, R10) in 7 of 8 sweep cells and 0.75 N·m less in one (docs/policy.md), returns
# without a second swing, fell on 119 of 300 hard low pushes against hold's 131, and its push
# estimate holds under its own motion:
# seed 2, 100 pushes, region 99 %, class 100 % and 8.9 % RMS magnitude error under poise on the
# thesis board (100 %, 100 %, 6.0 % under hold), 98 %, 100 % and 6.5 % on the fast board;
# seed 3, 150 pushes, region 98.0 % (thesis board) and 99.3 % (fast board) under poise; the
# current detector's latency 1.14-1.17 x the IMU-only one's on the thesis board, 0.42 on the
# fast board (docs/estimation.md, "Training across controllers"). Not yet shown: poise driven
# by the IMU-only estimate survives the same chest pushes as on the currents (0.95-1.00 on
# both boards; 1.11-1.21 at the side knee: docs/estimation.md, "The value of current
# sensing"). --controller passive holds the stance.
controller: poise
telemetry: dds/telemetry.yaml             # DDS topics, QoS, decimation

rate_hz: 1000
rt:
  priority: 80          # SCHED_FIFO 1..99 (0: the normal scheduler)
  cpu: 1                # pin the RT thread; -1: no pinning
  lock_memory: true
  prefault_stack_kib: 256
  telemetry_priority: 60  # SCHED_FIFO of the thread draining the telemetry ring, below the
                          # loop's (0: the normal scheduler; docs/realtime.md)
safety:
  max_consecutive_overruns: 5   # this many missed deadlines in a row: safe stance
  recover_hold_s: 0.5           # reasons gone this long before following the policy again
health:                         # what a sensor can hide (rt/sensor_health.hpp, docs/faults.md)
  current_frozen_frames: 8      # every current channel off the rails repeats exactly: frozen
  imu_frozen_samples: 4         # the IMU's six values repeat exactly: frozen
  limp_learn_s: 1.0             # each channel's standing draw, learned over the first second
  limp_min_load_A: 0.1          # only channels standing this far over idle are judged (not the
                                # roll servos: 0.01 A, 0.07 A with the sway preload's squeeze)
  limp_idle_margin_A: 0.012     # within this of the idle draw a channel is at idle (4 counts)
  limp_partner_rise_A: 0.03     # its partner (the other leg's same joint) loaded: this much more
  limp_hold_s: 0.75             # at idle this long where the joint must carry load (below), the
  limp_partner_share: 0.5       # partner loaded in this share of the frames at least, and carrying
  limp_partner_take: 0.5        # on average this share of the servo's standing draw more: limp
  limp_gap_s: 0.02              # (a break this short does not end the spell)
  limp_model_load_A: 0.03       # must carry load: the model's gravity torque on the joint asks this,
  limp_leg_load_share: 0.5      # or the rest of its leg draws this share of its standing load
  noise_window: 8               # noise: RMS of the second differences over the last 8 frames ...
  current_noise_A: 2.0          # ... of the current channels, as the change of load their
                                # filter passes in a frame, beyond 2 A (pushes: <= 1.02 A) ...
  current_noise_sigma_A: 0.04   # ... or the noise's own sigma in the readings (how successive
                                # differences cancel, lower quartile of the channels) beyond 0.04 A
  gyro_noise_radps: 0.25        # ... or of the gyro's axes beyond 0.25 rad/s (pushes: <= 0.03)
telemetry_ring: 4096
record_ring: 8192
record_flush_ms: 100    # --record syncs to the disk this often: a power cut loses at most this
