// The simulated robot as a RobotIo: it stands, it is deterministic, its RT path allocates
// nothing, pushes are logged, blow-ups are fault values, bad configuration is a ConfigError.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "rt/alloc_counter.hpp"
#include "rt/config_error.hpp"
#include "tests/drivers_sim/sim_test_support.hpp"

namespace poise::sim::test {
namespace {

// A one-body MJCF with no sensors, in the temp folder.
std::string write_model_without_sensors() {
  const auto p = std::filesystem::temp_directory_path() / "poise_no_sensors.xml";
  std::ofstream(p) << "<mujoco><worldbody><body><freejoint/><geom size='0.1'/></body>"
                      "</worldbody></mujoco>";
  return p.string();
}

JointCommand standing_command(const SimRobot& robot) {
  JointCommand cmd;
  cmd.n_joints = static_cast<uint16_t>(robot.n_joints());
  for (int j = 0; j < robot.n_joints(); ++j) cmd.q_rad[j] = robot.standing_q_rad()[j];
  return cmd;
}

TEST(SimRobot, model_is_built_from_the_urdf_with_a_free_base_floor_and_sensors) {
  SimRobot robot(shipped_config());
  const mjModel* m = robot.model();
  EXPECT_EQ(m->njnt, 14);  // the URDF's 13 revolute joints + the free base
  EXPECT_EQ(m->jnt_type[mj_name2id(m, mjOBJ_JOINT, kRootJoint)], mjJNT_FREE);
  EXPECT_NEAR(mj_getTotalmass(m), 4.31, 1e-9);
  EXPECT_GE(mj_name2id(m, mjOBJ_GEOM, kFloorGeom), 0);
  EXPECT_GE(mj_name2id(m, mjOBJ_SENSOR, kImuGyro), 0);
  EXPECT_GE(mj_name2id(m, mjOBJ_SENSOR, kImuAccel), 0);
  for (int r = 1; r <= kPushRegions; ++r) {
    EXPECT_GE(mj_name2id(m, mjOBJ_SITE, push_site_name(r, false).c_str()), 0) << r;
  }
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.001);
  EXPECT_EQ(robot.n_channels(), 11);
  // Both feet flat on the floor: 4 corners each.
  EXPECT_EQ(robot.data()->ncon, 8);
}

TEST(SimRobot, stands_5s_without_falling) {
  SimRobot robot(shipped_config());
  const JointCommand cmd = standing_command(robot);
  SensorFrame f;
  for (int k = 0; k <= 5000; ++k) {
    robot.read(int64_t{k} * 1'000'000, f);
    robot.write(int64_t{k} * 1'000'000, cmd);
  }
  EXPECT_FALSE(robot.fault().active) << robot.fault().where.data();
  EXPECT_FALSE(robot.ground_truth().fallen);
  EXPECT_LT(robot.ground_truth().max_tilt_deg, 5.0);
  EXPECT_NEAR(robot.ground_truth().t_s, 5.0, 1e-9);
  EXPECT_EQ(f.current.flags, 0u);
  EXPECT_EQ(f.imu.flags, 0u);
  // Standing still: the accelerometer reads gravity, the gyro almost nothing.
  EXPECT_NEAR(std::hypot(f.imu.accel_mps2[0], f.imu.accel_mps2[1], f.imu.accel_mps2[2]), 9.81, 0.8);
  EXPECT_LT(std::abs(f.imu.gyro_radps[1]), 0.1);
  // The joints are where they were told to be, within the servos' sag under load.
  for (int j = 0; j < robot.n_joints(); ++j) {
    EXPECT_NEAR(f.joints.q_rad[j], robot.standing_q_rad()[j], 0.05) << j;
  }
}

// The very first frame, before any step, already reads a standing robot: an accelerometer
// reading 0 g there would tell an estimator the robot lies at a random angle.
TEST(SimRobot, first_frame_reads_gravity_before_any_step) {
  SimRobot robot(shipped_config());
  SensorFrame f;
  robot.read(0, f);
  EXPECT_NEAR(std::hypot(f.imu.accel_mps2[0], f.imu.accel_mps2[1], f.imu.accel_mps2[2]), 9.81, 0.8);
  EXPECT_GT(f.imu.accel_mps2[2], 9.0);
}

TEST(SimRobot, write_sends_calibrated_pulses_clamped_to_the_servo_range) {
  SimRobot robot(shipped_config());
  const RobotYaml& r = shipped_config().robot;
  JointCommand cmd = standing_command(robot);
  const int knee = r.joint_index("r_knee");  // sign -1
  cmd.q_rad[knee] = 0.6;
  cmd.q_rad[0] = 10.0;  // far beyond the pulse range
  robot.write(0, cmd);
  EXPECT_DOUBLE_EQ(robot.joint_pulse_us(knee), std::round(1500.0 - 636.62 * 0.6));
  EXPECT_DOUBLE_EQ(robot.joint_pulse_us(0), r.joints[0].pulse.max_us);
  EXPECT_EQ(robot.pulse_stats().clamped, 1u);
  // A NaN holds the last pulse (as the SSC-32 driver does), counted.
  cmd.q_rad[knee] = std::nan("");
  robot.write(0, cmd);
  EXPECT_DOUBLE_EQ(robot.joint_pulse_us(knee), std::round(1500.0 - 636.62 * 0.6));
  EXPECT_EQ(robot.pulse_stats().held, 1u);
}

// MuJoCo's allocations outstanding (mju_malloc minus mju_free), counted through its hooks.
std::atomic<long> g_mj_live{0};
void* counting_malloc(size_t n) {
  ++g_mj_live;
  return std::aligned_alloc(64, (n + 63) / 64 * 64);
}
void counting_free(void* p) {
  if (p) --g_mj_live;
  std::free(p);
}

TEST(SimRobot, a_constructor_that_throws_frees_the_mujoco_model_and_data) {
  SimConfig cfg = shipped_config();
  cfg.settle_s = 0.05;
  cfg.unstable_speed = 1e-9;  // any motion is a "blow-up": the settle throws after the model is built
  mju_user_malloc = counting_malloc;
  mju_user_free = counting_free;
  const long before = g_mj_live.load();
  bool threw = false;
  try {
    SimRobot robot(cfg);
  } catch (const ConfigError& e) {
    threw = true;
    EXPECT_NE(std::string(e.what()).find("does not stand still"), std::string::npos) << e.what();
  }
  const long after = g_mj_live.load();
  mju_user_malloc = nullptr;
  mju_user_free = nullptr;
  ASSERT_TRUE(threw);
  EXPECT_EQ(after, before) << "MuJoCo blocks left allocated by a throwing constructor";
}

TEST(SimRobot, a_sensor_the_model_lacks_is_a_config_error) {
  char err[256] = "";
  mjModel* m = mj_loadXML(write_model_without_sensors().c_str(), nullptr, err, sizeof err);
  ASSERT_NE(m, nullptr) << err;
  MjModelPtr owner(m);
  try {
    sensor_adr(m, kImuGyro, "sim.yaml");
    ADD_FAILURE() << "no error for a missing sensor";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "sim.yaml");
    EXPECT_NE(e.reason().find(kImuGyro), std::string::npos) << e.what();
  }
}

std::vector<SensorFrame> record(const SimConfig& cfg, const std::vector<std::string>& pushes,
                                int cycles) {
  SimRobot robot(cfg);
  for (const auto& p : pushes) robot.schedule_push(parse_push_spec(p));
  const JointCommand cmd = standing_command(robot);
  std::vector<SensorFrame> frames(cycles);
  for (int k = 0; k < cycles; ++k) {
    robot.read(int64_t{k} * 1'000'000, frames[k]);
    robot.write(int64_t{k} * 1'000'000, cmd);
  }
  return frames;
}

TEST(SimRobot, lockstep_same_config_seed_and_pushes_give_identical_frames) {
  const auto a = record(shipped_config(), {"R1:medium@0.2", "R9:soft@0.6"}, 1000);
  const auto b = record(shipped_config(), {"R1:medium@0.2", "R9:soft@0.6"}, 1000);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(std::memcmp(&a[k], &b[k], sizeof(SensorFrame)), 0) << "cycle " << k;
  }
  SimConfig other = shipped_config();
  other.seed = 2;
  const auto c = record(other, {"R1:medium@0.2", "R9:soft@0.6"}, 1000);
  int differing = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    differing += std::memcmp(&a[k].current, &c[k].current, sizeof(CurrentCounts)) != 0;
  }
  EXPECT_GT(differing, 500) << "another seed must give other noise";
}

TEST(SimRobot, reset_is_the_same_robot_as_a_fresh_one) {
  SimConfig cfg = shipped_config();
  cfg.seed = 11;
  const auto fresh = record(cfg, {"R1:medium@0.2"}, 600);
  SimRobot robot(shipped_config());  // seed 1
  const JointCommand cmd = standing_command(robot);
  SensorFrame f;
  robot.schedule_push(parse_push_spec("R9:medium@0.1"));
  for (int k = 0; k < 400; ++k) {  // a different trial first
    robot.read(int64_t{k} * 1'000'000, f);
    robot.write(int64_t{k} * 1'000'000, cmd);
  }
  robot.reset(11);
  EXPECT_TRUE(robot.push_log().empty());
  robot.schedule_push(parse_push_spec("R1:medium@0.2"));
  for (int k = 0; k < 600; ++k) {
    robot.read(int64_t{5'000'000'000} + int64_t{k} * 1'000'000, f);  // any time origin
    robot.write(0, cmd);
    SensorFrame expect = fresh[k];
    // Reception times follow the caller's clock; everything else must match byte for byte.
    expect.current.t_rx_ns = f.current.t_rx_ns;
    expect.imu.t_rx_ns = f.imu.t_rx_ns;
    expect.joints.t_rx_ns = f.joints.t_rx_ns;
    ASSERT_EQ(std::memcmp(&expect, &f, sizeof(SensorFrame)), 0) << "cycle " << k;
  }
}

TEST(SimRobot, read_and_write_allocate_nothing_even_while_pushed) {
  ASSERT_TRUE(rt::alloc_counting_active());
  SimRobot robot(shipped_config());
  robot.schedule_push(parse_push_spec("R1:medium@0.1"));
  robot.schedule_push(parse_push_spec("R10:3Nm@0.3,from=right"));
  const JointCommand cmd = standing_command(robot);
  SensorFrame f;
  rt::AllocScope scope;
  for (int k = 0; k < 600; ++k) {
    robot.read(int64_t{k} * 1'000'000, f);
    robot.write(int64_t{k} * 1'000'000, cmd);
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_TRUE(robot.push_log()[1].applied);
}

// config/sim/tigerbot_fastboard_sim.yaml: RC 1 ms and 16 conversions summed per 1 ms frame.
// Standing, its frames are 16 × the thesis board's counts (the same currents), allocation-free.
TEST(SimRobot, the_fast_board_streams_sums_of_16_conversions_of_the_same_currents) {
  const SimConfig fast_cfg =
      load_sim_config(std::string(POISE_SOURCE_DIR) + "/config/sim/tigerbot_fastboard_sim.yaml");
  ASSERT_EQ(fast_cfg.chain.adc_oversample, 16);
  ASSERT_NEAR(fast_cfg.chain.filter_tau_s(), 0.001, 1e-12);
  SimRobot fast(fast_cfg), thesis(shipped_config());
  const JointCommand cmd = standing_command(thesis);
  SensorFrame ff, ft;
  std::vector<double> mean_fast(ff.current.counts.size(), 0.0),
      mean_thesis(ff.current.counts.size(), 0.0);
  rt::AllocScope scope;
  for (int k = 0; k < 1000; ++k) {
    fast.read(int64_t{k} * 1'000'000, ff);
    thesis.read(int64_t{k} * 1'000'000, ft);
    fast.write(int64_t{k} * 1'000'000, cmd);
    thesis.write(int64_t{k} * 1'000'000, cmd);
    if (k >= 500)
      for (std::size_t c = 0; c < mean_fast.size(); ++c) {
        mean_fast[c] += ff.current.counts[c] / 500.0;
        mean_thesis[c] += ft.current.counts[c] / 500.0;
      }
  }
  EXPECT_EQ(scope.allocations(), 0u);
  for (int c = 0; c < ff.current.n_channels; ++c) {
    EXPECT_GT(mean_fast[c], 16.0 * mean_thesis[c] - 40.0) << c;  // 2.5 counts of 10 bits
    EXPECT_LT(mean_fast[c], 16.0 * mean_thesis[c] + 40.0) << c;
  }
  EXPECT_GT(mean_fast[2], 16.0 * 300.0);  // a knee: well above 1023, the sum's scale
}

TEST(SimRobot, push_log_has_time_region_direction_and_magnitude) {
  SimRobot robot(shipped_config());
  robot.schedule_push(parse_push_spec("R1:medium@0.5"));
  robot.schedule_push(parse_push_spec("R9:12N@0.8,from=right,dur=0.05,shape=rect"));
  robot.schedule_push(parse_push_spec("R2:soft@9"));
  const JointCommand cmd = standing_command(robot);
  SensorFrame f;
  for (int k = 0; k <= 1000; ++k) {
    robot.read(int64_t{k} * 1'000'000, f);
    robot.write(0, cmd);
  }
  const auto& log = robot.push_log();
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log[0].region, "R1");
  EXPECT_EQ(log[0].direction, "front");
  EXPECT_DOUBLE_EQ(log[0].t_s, 0.5);
  EXPECT_TRUE(log[0].applied);
  EXPECT_NEAR(log[0].magnitude_Nm, shipped_config().medium.sagittal_Nm, 1e-9);
  EXPECT_NEAR(log[0].force_N * log[0].height_m, log[0].magnitude_Nm, 1e-9);
  EXPECT_GT(log[0].height_m, 0.4);  // the chest
  EXPECT_EQ(log[1].direction, "right");
  EXPECT_EQ(log[1].body, "torso");
  EXPECT_DOUBLE_EQ(log[1].force_N, 12.0);
  EXPECT_EQ(log[1].shape, PushShape::kRect);
  EXPECT_DOUBLE_EQ(log[1].duration_s, 0.05);
  EXPECT_FALSE(log[2].applied);  // not yet
}

TEST(SimRobot, a_point_offset_moves_the_push_within_its_region) {
  // The same torque about the feet 3 cm lower on the chest: a lower point, a larger force.
  auto applied = [](const std::string& spec) {
    SimRobot robot(shipped_config());
    robot.schedule_push(parse_push_spec(spec));
    const JointCommand cmd = standing_command(robot);
    SensorFrame f;
    for (int k = 0; k <= 520; ++k) {
      robot.read(int64_t{k} * 1'000'000, f);
      robot.write(0, cmd);
    }
    return robot.push_log().front();
  };
  const PushRecord centre = applied("R1:2Nm@0.5");
  const PushRecord low = applied("R1:2Nm@0.5,off=0/0.02/-0.03");
  ASSERT_TRUE(centre.applied && low.applied);
  EXPECT_NEAR(centre.height_m - low.height_m, 0.03, 2e-3);  // the torso stands upright
  EXPECT_NEAR(low.force_N * low.height_m, 2.0, 1e-9);
  EXPECT_GT(low.force_N, centre.force_N);
  EXPECT_DOUBLE_EQ(low.offset_B[1], 0.02);
}

TEST(SimRobot, push_direction_sets_which_way_the_robot_leans) {
  // Pushed from the front, the robot rocks backwards: a negative pitch rate (about +y, with x
  // forward) in the gyro's first 50 ms after the push; from the back, the opposite.
  auto first_pitch_rate = [](const std::string& spec) {
    SimRobot robot(shipped_config());
    robot.schedule_push(parse_push_spec(spec));
    const JointCommand cmd = standing_command(robot);
    SensorFrame f;
    double sum = 0.0;
    for (int k = 0; k <= 150; ++k) {
      robot.read(int64_t{k} * 1'000'000, f);
      robot.write(0, cmd);
      if (k > 100) sum += f.imu.gyro_radps[1];
    }
    return sum;
  };
  const double front = first_pitch_rate("R1:soft@0.1,from=front");
  const double back = first_pitch_rate("R1:soft@0.1,from=back");
  EXPECT_LT(front, 0.0);
  EXPECT_GT(back, 0.0);
}

TEST(SimRobot, realtime_mode_never_runs_more_than_its_catchup_in_one_read) {
  SimConfig cfg = shipped_config();
  cfg.mode = SimMode::kRealTime;
  SimRobot robot(cfg);
  SensorFrame f;
  robot.read(int64_t{1'000'000'000}, f);  // time origin
  robot.read(int64_t{3'000'000'000}, f);  // the caller stalled for 2 s
  EXPECT_NEAR(robot.ground_truth().t_s, cfg.realtime_max_catchup_s, 1e-9);
  EXPECT_NEAR(robot.realtime_slip_s(), 2.0 - cfg.realtime_max_catchup_s, 1e-9);
  robot.read(int64_t{3'005'000'000}, f);  // then on time again
  EXPECT_NEAR(robot.ground_truth().t_s, cfg.realtime_max_catchup_s + 0.005, 1e-9);
}

TEST(SimRobot, numerical_blowup_is_a_fault_value_with_time_and_place) {
  SimConfig cfg = shipped_config();
  cfg.settle_s = 0.0;
  // Absurdly stiff, strong servos at 1 ms: the explicit servo loop goes unstable.
  cfg.servo.stall_torque_Nm = 1e7;
  cfg.servo.full_duty_error_rad = 1e-4;
  SimRobot robot(cfg);
  JointCommand cmd = standing_command(robot);
  cmd.q_rad[3] += 0.2;
  SensorFrame f;
  for (int k = 0; k <= 500 && !robot.fault().active; ++k) {
    robot.write(int64_t{k} * 1'000'000, cmd);
    robot.read(int64_t{k} * 1'000'000, f);
  }
  ASSERT_TRUE(robot.fault().active);
  EXPECT_GT(std::strlen(robot.fault().where.data()), 5u);
  EXPECT_LT(robot.fault().t_s, 0.5);
  std::printf("  fault: t=%.3f s, %s\n", robot.fault().t_s, robot.fault().where.data());
  const double t_fault = robot.ground_truth().t_s;
  robot.read(600'000'000, f);
  EXPECT_EQ(f.current.flags, static_cast<uint32_t>(kSampleCorrupt));
  EXPECT_EQ(robot.ground_truth().t_s, t_fault) << "the physics stops at the fault";
}

TEST(SimRobot, undefined_region_is_a_config_error_at_schedule_time) {
  SimConfig cfg = shipped_config();
  cfg.regions[7].defined = false;  // R8
  SimRobot robot(cfg);
  EXPECT_THROW(robot.schedule_push(parse_push_spec("R8:soft@1")), ConfigError);
  EXPECT_NO_THROW(robot.schedule_push(parse_push_spec("R1:soft@1")));
}

std::string write_temp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

TEST(SimConfigLoad, missing_file_and_bad_fields_are_config_errors) {
  EXPECT_THROW(load_sim_config("/nonexistent/sim.yaml"), ConfigError);
  std::ifstream in(kSimConfig);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Keep the robot path valid from the temp folder.
  const std::string robot_abs =
      std::string(POISE_SOURCE_DIR) + "/config/robots/tigerbot/tigerbot.yaml";
  text.replace(text.find("../robots/tigerbot/tigerbot.yaml"),
               std::strlen("../robots/tigerbot/tigerbot.yaml"), robot_abs);
  EXPECT_NO_THROW(load_sim_config(write_temp("poise_sim_ok.yaml", text)));

  auto expect_field = [&](const std::string& from, const std::string& to,
                          const std::string& field) {
    std::string bad = text;
    const size_t at = bad.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    bad.replace(at, from.size(), to);
    try {
      load_sim_config(write_temp("poise_sim_bad.yaml", bad));
      ADD_FAILURE() << "accepted " << to;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  expect_field("timestep_s: 0.001", "timestep_s: -1", "physics.timestep_s");
  expect_field("mode: lockstep", "mode: fast", "mode");
  expect_field("from: front}  # chest", "from: above}  # chest", "pushes.regions.R1.from");
  expect_field("backlash_rad: 0.0105", "backlash_rad: -1", "servo");
  // Unknown keys: a typo must not silently keep the default.
  expect_field("backlash_rad: 0.0105", "backlash: 0.0105", "servo.backlash");
  expect_field("settle_s: 12.0", "settle: 12.0", "settle");
  expect_field("timestep_s: 0.001", "time_step_s: 0.001", "physics.time_step_s");
  expect_field("from: front}  # chest", "from: front, bodyy: x}  # chest",
               "pushes.regions.R1.bodyy");
}

TEST(SimConfigLoad, region_on_a_body_the_urdf_lacks_is_a_config_error_naming_the_region) {
  SimConfig cfg = shipped_config();
  cfg.regions[0].body_left = cfg.regions[0].body_right = "no_such_link";
  try {
    SimRobot robot(cfg);
    ADD_FAILURE() << "built a robot with a push point on a missing body";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "pushes.regions.R1") << e.what();
  }
}

}  // namespace
}  // namespace poise::sim::test

namespace poise::sim::test {
namespace {

// What poise-calibrate relies on: the stand holds the pelvis where it was put (the accelerometer
// reading 1 g along the pelvis's up), with the servos' supply off every channel reads its
// amplifier's offset (as built) and nothing else, and a channel's as-built K sets its current.
TEST(SimRobot, the_stand_holds_the_pelvis_and_with_the_supply_off_a_channel_reads_its_offset) {
  SimConfig cfg = shipped_config();
  cfg.settle_s = 0.2;
  cfg.as_built.offset_V[3] = 0.03;  // about 6.1 counts
  SimRobot robot(cfg);
  robot.hold_in_stand(true, {0.0, -0.5, 0.0}, 0.75);
  robot.set_servo_power(false);
  SensorFrame f;
  JointCommand cmd = standing_command(robot);
  double sum3 = 0, sum0 = 0, ax = 0, az = 0;
  int n = 0;
  for (int64_t t = 1'000'000; t <= 1'500'000'000; t += 1'000'000) {
    robot.write(t, cmd);
    robot.read(t, f);
    if (t < 500'000'000) continue;
    sum3 += f.current.counts[3];
    sum0 += f.current.counts[0];
    ax += f.imu.accel_mps2[0];
    az += f.imu.accel_mps2[2];
    ++n;
  }
  ASSERT_FALSE(robot.fault().active);
  EXPECT_NEAR(sum3 / n + 0.5, 0.03 * 1024 / 5.0, 0.3);
  EXPECT_LT(sum0 / n, 0.1);  // no offset, no current: the ADC's floor
  // Pitched back by 0.5 rad (Ry(-0.5)): the specific force, up in the world, is
  // g (sin 0.5, 0, cos 0.5) in the imu link (aligned with the pelvis at the zero pose), within
  // the chips' bias (0.2 m/s² a run).
  EXPECT_NEAR(ax / n, 9.81 * std::sin(0.5), 0.5);
  EXPECT_NEAR(az / n, 9.81 * std::cos(0.5), 0.5);
  const int root = mj_name2id(robot.model(), mjOBJ_BODY, cfg.robot.root_link.c_str());
  EXPECT_NEAR(robot.data()->xpos[3 * root + 2], 0.75, 0.003);
}

}  // namespace
}  // namespace poise::sim::test
