#include "rt/cli_args.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "rt/config_error.hpp"

namespace poise {
namespace {

// The field a ConfigError names for these arguments (empty: no error).
std::string error_field(const std::vector<std::string>& args) {
  try {
    CliArgs a(args, {.valued = {"--config", "--rate"}, .switches = {"--plain"}, .lists = {"--topics"}});
    return "";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "command line");
    return e.field();
  }
}

TEST(CliArgs, reads_values_switches_lists_and_help) {
  const char* argv[] = {"prog", "--config", "a.yaml", "--plain", "--topics", "imu,state",
                        "events", "--rate", "100", "-h"};
  CliArgs a(10, argv,
            {.valued = {"--config", "--rate"}, .switches = {"--plain"}, .lists = {"--topics"}});
  EXPECT_EQ(a.required("--config"), "a.yaml");
  EXPECT_TRUE(a.has("--plain"));
  EXPECT_TRUE(a.help());
  EXPECT_DOUBLE_EQ(a.real("--rate", 1, 50, 2000), 100);
  EXPECT_EQ(a.list("--topics"), (std::vector<std::string>{"imu", "state", "events"}));
  EXPECT_EQ(a.str("--missing", "x"), "x");
}

TEST(CliArgs, an_unknown_flag_a_missing_value_or_an_empty_list_names_the_flag) {
  EXPECT_EQ(error_field({"--no-such-flag"}), "--no-such-flag");
  EXPECT_EQ(error_field({"stray"}), "stray");
  EXPECT_EQ(error_field({"--config"}), "--config");
  EXPECT_EQ(error_field({"--topics", "--plain"}), "--topics");
  EXPECT_EQ(error_field({"--config", "a", "--topics", "x", "--plain"}), "");
}

TEST(CliArgs, bare_arguments_only_where_the_program_takes_them) {
  const CliArgs a(std::vector<std::string>{"a.json", "--out", "p.svg", "b.json"},
                  {.valued = {"--out"}, .positionals = true});
  EXPECT_EQ(a.positionals(), (std::vector<std::string>{"a.json", "b.json"}));
  EXPECT_THROW(CliArgs(std::vector<std::string>{"a.json"}, {.valued = {"--out"}}), ConfigError);
  EXPECT_THROW(CliArgs(std::vector<std::string>{"-x"}, {.positionals = true}), ConfigError);
}

TEST(CliArgs, numbers_out_of_range_or_malformed_name_the_flag_and_the_value) {
  CliArgs a(std::vector<std::string>{"--rate", "5000"}, {.valued = {"--rate"}});
  try {
    a.real("--rate", 1, 50, 2000);
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "--rate");
    EXPECT_NE(std::string(e.what()).find("5000"), std::string::npos) << e.what();
  }
  CliArgs b(std::vector<std::string>{"--rate", "fast"}, {.valued = {"--rate"}});
  EXPECT_THROW(b.integer("--rate", 1, 0, 10), ConfigError);
}

}  // namespace
}  // namespace poise
