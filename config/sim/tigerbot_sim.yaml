# The simulated TigerBot (drivers/sim, docs/sim.md). Everything about the robot itself (joints,
# pulse calibration, current-sense channels and calibration, standing pose, and through the URDF
# geometry and masses) comes from the robot YAML named here; this file holds what only the
# simulator needs: physics, the servo / current / sensing-chain / IMU models, and pushes.

robot: ../robots/tigerbot/tigerbot.yaml   # relative to this file
mode: lockstep          # lockstep | realtime
seed: 1
# Standing still before time 0. 12 s, not 3: the robot starts exactly centred in the hip and
# ankle roll servos' gear play, an unstable balance (the body is a lateral inverted pendulum held
# only by gear friction there), and the roll angles grow until the teeth meet at about 8.3 s,
# when the roll servos take the load with a jolt that every current detector read as a push.
# A real robot rests against one side of its play; after 12 s the simulated one does too
# (docs/estimation.md, "What sets the false-alarm threshold").
settle_s: 12.0

physics:
  timestep_s: 0.001     # 1 kHz; read() advances in whole steps
  servo_substeps: 1     # MuJoCo steps (and servo updates) per timestep
  foot_friction: 0.8    # rubber sole on a hard floor
  contact_solref: [0.005, 1.0]
  joint_armature_kgm2: 0.001    # RS-1270 rotor reflected through its gear train
  joint_frictionloss_Nm: 0.0    # (the servo model has the gear friction)
  joint_damping_Nms: 0.0        # the servo's damping is its motor's back-EMF (servo model)

# RS-1270 (pulse mapping from the robot YAML's servo block).
servo:
  stall_torque_Nm: 3.43
  noload_speed_radps: 9.5
  full_duty_error_rad: 0.1    # proportional band: full drive at 5.7 degrees of error
  deadband_us: 2.0
  derivative_s: 0.02          # digital servo's D term (damps the standing sway)
  backlash_rad: 0.0105        # 0.6 degrees of gear play ("leeway")
  gear_friction_Nm: 0.05
  friction_speed_radps: 0.1

# Supply current (idle and K from the robot YAML's current_sense block).
current:
  noload_A: 0.145             # "operating 150 mA": turning, unloaded
  noload_full_speed_radps: 0.5

# Shunt, gain, ADC bits and reference from the robot YAML; the parts below only the sim needs.
sensing_chain:
  filter_R_ohm: 1000.0
  filter_C_F: 47.0e-6
  adc_noise_V: 0.0024         # ~0.5 count, one sigma
  pwm_hz: 2000.0              # servo drive PWM at the amplifier output
  full_duty_A: 3.1            # the pulse train is DC from here up
  min_duty: 0.02
  amp_vmax_V: 5.0

imu:
  gyro:     # ITG-3200: 14.375 LSB/(deg/s), +-2000 deg/s, 0.38 deg/s rms, DLPF 98 Hz
    lsb: 0.0012141
    range: 34.9066
    noise_sigma: 0.0066
    bias_sigma: 0.0087
    scale_sigma: 0.02
    bandwidth_hz: 98.0
  accel:    # ADXL345 full resolution: 3.9 mg/LSB, +-16 g, ~1.1 LSB noise, 50 Hz bandwidth
    lsb: 0.038259
    range: 156.9064
    noise_sigma: 0.042
    bias_sigma: 0.2
    scale_sigma: 0.01
    bandwidth_hz: 50.0

ground_truth:
  fall_tilt_deg: 45.0
  fall_height_frac: 0.6
  unstable_speed: 200.0

pushes:
  duration_s: 0.1           # default for <x>Nm and <x>N pushes
  shape: halfsine
  # Peak torque about the feet. Calibration in docs/sim.md.
  presets:
    soft:   {sagittal_Nm: 1.5, coronal_Nm: 2.0, duration_s: 0.1}
    medium: {sagittal_Nm: 5.0, coronal_Nm: 5.0, duration_s: 0.1}
  # Points in the named link's frame (URDF frames: x forward, y left, z up). A horizontal
  # force's moment does not depend on where along its line it acts, so the points sit on the
  # links' centre lines; from: the default direction the push comes from.
  regions:
    R1:  {plane: sagittal, body: torso,   point: [0.0, 0.0, 0.13],    from: front}  # chest
    R2:  {plane: sagittal, body: torso,   point: [0.0, 0.08, 0.17],   from: front}  # left shoulder
    R3:  {plane: sagittal, body: torso,   point: [0.0, -0.08, 0.17],  from: front}  # right shoulder
    R4:  {plane: sagittal, body: r_thigh, point: [0.0, 0.0, -0.11],   from: front}  # right thigh
    R5:  {plane: sagittal, body: r_shin,  point: [0.0, 0.0, -0.04],   from: front}  # right shin
    R6:  {plane: sagittal, body: l_thigh, point: [0.0, 0.0, -0.11],   from: front}  # left thigh
    R7:  {plane: sagittal, body: l_shin,  point: [0.0, 0.0, -0.04],   from: front}  # left shin
    R8:  {plane: sagittal, body: pelvis,  point: [0.0, 0.0, 0.0],     from: front}  # pelvis (ours)
    R9:                                                                              # shoulder
      plane: coronal
      from: left
      left:  {body: torso, point: [0.0, 0.08, 0.17]}
      right: {body: torso, point: [0.0, -0.08, 0.17]}
    R10:                                                                             # knee
      plane: coronal
      from: left
      left:  {body: l_shin, point: [0.0, 0.0, 0.0]}
      right: {body: r_shin, point: [0.0, 0.0, 0.0]}

# as_built: (optional) how this simulated robot differs from its description — per-channel K,
# idle current and amplifier offset, the IMU board's mounting, reversed servos — as a real robot
# does until it is calibrated (docs/sim.md, "As built"; poise-calibrate's tests use it).
