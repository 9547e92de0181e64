# The same robot served by `poise-emu --config config/tigerbot.yaml --link-dir /tmp/poise-emu`
# (the simulated TigerBot over pseudo-terminals; docs/hardware.md). Point `hw:` at this file
# to run `poised --driver hw` against the emulator unchanged.

device_lost_after_ms: 1000

current_board:
  device: /tmp/poise-emu/current_board
  baud: 115200
  protocol: framed
  channels: 11
  max_age_ms: 30

imu:
  source: serial                # the emulated board streams IMU frames
  max_age_ms: 30

servos:
  kind: ssc32
  device: /tmp/poise-emu/ssc32
  baud: 115200
  rate_hz: 50
  query_every: 10
