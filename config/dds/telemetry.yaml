# poise's telemetry section, as shipped. poised reads it from its own configuration
# (`telemetry:` key); poise-telemetry-demo takes it with --config. Paths are relative to this
# file's folder. Every field is optional; these are the defaults unless noted.
telemetry:
  enabled: true
  domain_id: 0
  # Cyclone configuration. Empty (the default): POISE_DDS_CONFIG if set, else Cyclone's own
  # when CYCLONEDDS_URI is set, else the shipped loopback.xml; poise-monitor and the other
  # tools find it the same way, so they see each other with no flags. To open telemetry to the
  # robot's network set dds_config: network.xml here (and give the monitor --dds-config or
  # POISE_DDS_CONFIG), or set POISE_DDS_CONFIG=/path/to/network.xml for both.
  dds_config: ""
  topic_prefix: poise        # native topics poise/currents, poise/events, ...
  event_history: 64          # events a late-joining monitor gets
  poll_period_us: 1000       # telemetry thread's sleep when both rings are empty
  status_period_ms: 1000     # poise/status republished this often (drop counts)
  max_batch: 32              # records drained per wake-up; on SCHED_FIFO (rt.telemetry_priority)
                             # the thread sleeps poll_period after each batch, so this bounds
                             # how long it holds its CPU from normal-priority threads
  wait_for_readers_ms: 0     # poised: wait this long for a reader on every topic before the
                             # loop starts (a monitor started first sees cycle 0 on); 0: none
  decimation:                # publish every Nth cycle; 0 turns a topic off
    currents: 1
    commands: 1
    imu: 1
    estimates: 1
    state: 1
    timing: 1
  ros2:                      # ROS 2-compatible topics rt/<namespace>/...
    enabled: false
    namespace: poise
    imu_frame_id: imu_link
    joint_states: 10         # 100 Hz at a 1 kHz loop
    imu: 10
    external_torque: 10
