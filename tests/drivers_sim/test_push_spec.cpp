// The --push grammar (drivers/sim/push_spec.hpp): what parses, and that every malformed spec
// is a ConfigError naming the command line, the option and the reason.
#include <gtest/gtest.h>

#include <string>

#include "drivers/sim/push_spec.hpp"
#include "rt/config_error.hpp"

namespace poise::sim {
namespace {

TEST(PushSpec, parses_region_preset_and_time) {
  const PushSpec p = parse_push_spec("R1:medium@1.0");
  EXPECT_EQ(p.region, 1);
  EXPECT_EQ(p.kind, PushMagnitude::kPreset);
  EXPECT_EQ(p.preset, "medium");
  EXPECT_DOUBLE_EQ(p.t_s, 1.0);
  EXPECT_FALSE(p.has_from);
  EXPECT_FALSE(p.has_shape);
  EXPECT_LE(p.duration_s, 0.0);
  EXPECT_EQ(parse_push_spec("R10:soft@3s").region, 10);
}

TEST(PushSpec, parses_torque_force_and_options) {
  const PushSpec t = parse_push_spec("R9:2.5Nm@0.5");
  EXPECT_EQ(t.region, 9);
  EXPECT_EQ(t.kind, PushMagnitude::kTorqueNm);
  EXPECT_DOUBLE_EQ(t.value, 2.5);
  EXPECT_DOUBLE_EQ(t.t_s, 0.5);

  const PushSpec f = parse_push_spec("R9:12N@2,from=right,dur=0.05,shape=rect");
  EXPECT_EQ(f.kind, PushMagnitude::kForceN);
  EXPECT_DOUBLE_EQ(f.value, 12.0);
  EXPECT_TRUE(f.has_from);
  EXPECT_DOUBLE_EQ(f.from_deg, 270.0);
  EXPECT_DOUBLE_EQ(f.duration_s, 0.05);
  EXPECT_EQ(f.shape, PushShape::kRect);

  EXPECT_DOUBLE_EQ(parse_push_spec("R1:1Nm@0,from=back").from_deg, 180.0);
  EXPECT_DOUBLE_EQ(parse_push_spec("R1:1Nm@0,from=45").from_deg, 45.0);
  EXPECT_DOUBLE_EQ(parse_push_spec("R1:1Nm@0,from=-30deg").from_deg, -30.0);
}

void expect_rejected(const std::string& spec, const std::string& reason_part) {
  try {
    parse_push_spec(spec);
    ADD_FAILURE() << spec << " was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "command line") << spec;
    EXPECT_EQ(e.field(), "--push") << spec;
    EXPECT_NE(e.reason().find(reason_part), std::string::npos) << spec << ": " << e.reason();
  }
}

TEST(PushSpec, parses_a_point_offset_within_the_region) {
  const PushSpec p = parse_push_spec("R1:1.5Nm@1.0,off=0.01/-0.02/0.005");
  EXPECT_DOUBLE_EQ(p.offset_B[0], 0.01);
  EXPECT_DOUBLE_EQ(p.offset_B[1], -0.02);
  EXPECT_DOUBLE_EQ(p.offset_B[2], 0.005);
  EXPECT_DOUBLE_EQ(parse_push_spec("R1:soft@1").offset_B[1], 0.0);
  EXPECT_THROW(parse_push_spec("R1:soft@1,off=0.01/0.02"), ConfigError);
  EXPECT_THROW(parse_push_spec("R1:soft@1,off=0.01/0.02/0.03/0.04"), ConfigError);
  EXPECT_THROW(parse_push_spec("R1:soft@1,off=a/0/0"), ConfigError);
  EXPECT_THROW(parse_push_spec("R1:soft@1,off=1/0/0"), ConfigError);  // off the robot
}

TEST(PushSpec, unknown_region_is_a_config_error) {
  expect_rejected("R11:soft@1", "unknown region 'R11'");
  expect_rejected("R0:soft@1", "unknown region");
  expect_rejected("chest:soft@1", "unknown region");
  expect_rejected("r1:soft@1", "unknown region");
}

TEST(PushSpec, malformed_specs_are_config_errors) {
  expect_rejected("R1", "expected REGION:MAGNITUDE@TIME");
  expect_rejected("R1:soft", "expected '@TIME'");
  expect_rejected("R1:soft@", "time");
  expect_rejected("R1:soft@x", "time");
  expect_rejected("R1:soft@-1", "negative");
  expect_rejected("R1:hard@1", "magnitude");
  expect_rejected("R1:2@1", "magnitude");
  expect_rejected("R1:Nm@1", "magnitude");
  expect_rejected("R1:-2Nm@1", "positive");
  expect_rejected("R1:0N@1", "positive");
  expect_rejected("R1:2Nm@1,from=up", "direction");
  expect_rejected("R1:2Nm@1,dur=0", "duration");
  expect_rejected("R1:2Nm@1,shape=square", "shape");
  expect_rejected("R1:2Nm@1,speed=3", "unknown option");
  expect_rejected("R1:2Nm@1,from", "key=value");
}

TEST(PushSpec, push_at_or_after_the_runs_end_is_a_config_error) {
  EXPECT_NO_THROW(check_push_in_run(parse_push_spec("R1:soft@4.9"), 5.0));
  EXPECT_THROW(check_push_in_run(parse_push_spec("R1:soft@5"), 5.0), ConfigError);
  EXPECT_THROW(check_push_in_run(parse_push_spec("R1:soft@7.5"), 5.0), ConfigError);
}

}  // namespace
}  // namespace poise::sim
