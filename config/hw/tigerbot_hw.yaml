# TigerBot's hardware for `poised --driver hw` (drivers/hw, docs/hardware.md). Loaded by
# poise::hw::load_hw_robot_config(); every field is checked (an unknown key too), a bad one
# exits with code 2. The SSC-32's channels, signs, offsets, pulse scale and held servos are the
# robot description's (poised's robot:, config/robots/tigerbot/tigerbot.yaml), not set here.

device_lost_after_ms: 1000      # a board gone this long: kDriverFaultDeviceLost

current_board:                  # Arduino Mega 2560, drivers/firmware
  device: /dev/serial/by-id/usb-Arduino__www.arduino.cc__Mega_2560-if00
  baud: 115200
  protocol: framed              # framed (100 Hz stream, CRC) | legacy (the thesis's '?')
  channels: 11
  poll_hz: 100                  # legacy only
  max_age_ms: 30                # three frame periods

imu:
  source: i2c                   # i2c (Roboard's I2C bus) | serial (frames from the board)
  device: /dev/i2c-0
  gyro_address: 0x68            # ITG-3200, AD0 low
  accel_address: 0x53           # ADXL345, ALT ADDRESS low
  rate_hz: 200
  max_age_ms: 20

servos:
  kind: ssc32
  device: /dev/ttyS1            # the Roboard's second COM port
  baud: 115200
  rate_hz: 50                   # the SSC-32's own 20 ms pulse period; 13 channels fit 106 Hz
  query_every: 10               # QP read-back five times a second: a dead SSC-32 is noticed
