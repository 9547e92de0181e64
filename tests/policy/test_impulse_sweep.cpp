#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "tools/campaign/impulse_sweep.hpp"

namespace {

const std::string kCampaign =
    std::string(POISE_SOURCE_DIR) + "/config/estimators/tigerbot_campaign.yaml";

int run(const std::string& args) {
  const std::string cmd =
      std::string(POISE_CAMPAIGN_BIN) + " " + args + " --no-progress > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(ImpulseSweep, half_sine_impulse_is_two_peak_times_duration_over_pi) {
  EXPECT_NEAR(poise::campaign::push_impulse_Nms(5.0, 0.1), 2 * 5.0 * 0.1 / 3.141592653589793,
              1e-12);
}

TEST(ImpulseSweep, bisects_each_region_and_direction_and_writes_the_summary) {
  const auto out = std::filesystem::temp_directory_path() / "poise_sweep_test.json";
  ASSERT_EQ(run("--config " + kCampaign +
                " --controllers passive,poise --regions R1 --sweep impulse "
                "--sweep-iterations 2 --json " +
                out.string()),
            0);
  nlohmann::json j;
  std::ifstream(out) >> j;
  std::filesystem::remove(out);
  const auto& cells = j["sweep"]["cells"];
  ASSERT_EQ(cells.size(), 4u);  // 2 controllers x front/back
  for (const auto& c : cells) {
    EXPECT_GE(c["largest_survived_Nm"].get<double>(), 0.0);
    EXPECT_LE(c["largest_survived_Nm"].get<double>(), 16.0);
    EXPECT_GE(c["trials"].get<int>(), 1);
    EXPECT_LE(c["trials"].get<int>(), 3);
  }
  EXPECT_TRUE(j["sweep"]["ratios"].contains("R1/front"));
}

// The value of current sensing: poise and poise@imu meet the same pushes, and the summary has
// the ratio of their largest survived pushes.
TEST(ImpulseSweep, a_controller_and_its_imu_estimate_pairing_get_the_current_over_imu_ratio) {
  const auto out = std::filesystem::temp_directory_path() / "poise_sweep_imu_test.json";
  ASSERT_EQ(run("--config " + kCampaign +
                " --controllers poise,poise@imu --regions R1 --sweep impulse "
                "--sweep-iterations 1 --json " +
                out.string()),
            0);
  nlohmann::json j;
  std::ifstream(out) >> j;
  std::filesystem::remove(out);
  ASSERT_EQ(j["sweep"]["cells"].size(), 4u);
  std::map<std::string, double> best;
  for (const auto& c : j["sweep"]["cells"])
    best[c["controller"].get<std::string>() + "/" + c["direction"].get<std::string>()] =
        c["largest_survived_Nm"].get<double>();
  for (const char* dir : {"front", "back"}) {
    const auto& r = j["sweep"]["ratios"]["R1/" + std::string(dir)];
    ASSERT_TRUE(r.contains("poise_current_over_imu")) << dir;
    EXPECT_DOUBLE_EQ(r["poise_current_over_imu"].get<double>(),
                     best["poise/" + std::string(dir)] / best["poise@imu/" + std::string(dir)]);
  }
  EXPECT_EQ(run("--config " + kCampaign +
                " --json /dev/null --controllers poise@currents --sweep impulse"),
            2);
}

TEST(ImpulseSweep, unknown_sweep_is_a_command_line_error) {
  EXPECT_EQ(run("--config " + kCampaign + " --json /dev/null --sweep energy"), 2);
}

}  // namespace
