// poise-monitor --labels, without a network: each typed line becomes a label stamped with the
// latest sample's loop time, in the file poise-train reads; bad lines and lines before any
// sample write nothing; undo drops only what this run added.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "rt/config_error.hpp"
#include "tools/labels/push_labels.hpp"
#include "tools/monitor/live_labels.hpp"

namespace poise {
namespace {

std::string temp_file(const std::string& stem) {
  return (std::filesystem::path(::testing::TempDir()) /
          (stem + "_" + std::to_string(getpid()) + ".yaml"))
      .string();
}

TEST(LiveLabels, typed_lines_become_labels_stamped_with_the_latest_sample_loop_time) {
  const std::string path = temp_file("live_labels");
  std::filesystem::remove(path);
  LiveLabeller l(path, "/var/lib/poise/pushes_1.rec");
  // Before any sample: no stamp, so no label.
  EXPECT_NE(l.on_line("R1 front 5", std::nullopt).find("no sample received"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_EQ(l.on_line("   ", 1'000'000'000), "");
  EXPECT_NE(l.on_line("R12 front", 1'000'000'000).find("not written"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path));

  const std::string reply = l.on_line("R1 front 5", 8'123'456'789'000);
  EXPECT_NE(reply.find("label 1: R1 from front, 5 N m at loop time 8123.457 s"), std::string::npos)
      << reply;
  l.on_line("R9 left\r", 8'130'000'000'000);  // a terminal's CR is not part of the line
  const auto read = labels::load_push_labels(path);
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].recording, "pushes_1.rec");  // the name poise-train matches on
  ASSERT_TRUE(read[0].loop_time_s);
  EXPECT_DOUBLE_EQ(*read[0].loop_time_s, 8123.456789);
  EXPECT_EQ(read[0].region, 1);
  EXPECT_EQ(read[0].from_deg, 0.0);
  EXPECT_EQ(read[0].magnitude_Nm, 5.0);
  EXPECT_EQ(read[1].region, 9);
  EXPECT_EQ(read[1].from_deg, 90.0);
  EXPECT_EQ(read[1].magnitude_Nm, 0.0);
  EXPECT_DOUBLE_EQ(*read[1].loop_time_s, 8130.0);
  EXPECT_EQ(l.added(), 2u);
  std::filesystem::remove(path);
}

TEST(LiveLabels, an_existing_file_is_kept_and_undo_drops_only_this_runs_labels) {
  const std::string path = temp_file("live_labels_keep");
  std::ofstream(path) << "pushes:\n  - {recording: old.rec, t_s: 3, region: R2, from: back}\n";
  LiveLabeller l(path, "new.rec");
  ASSERT_EQ(l.labels().size(), 1u);
  l.on_line("R4 right 1.5", 5'000'000'000);
  EXPECT_EQ(labels::load_push_labels(path).size(), 2u);
  EXPECT_NE(l.on_line("undo", 5'000'000'000).find("removed R4 from right"), std::string::npos);
  auto read = labels::load_push_labels(path);
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read[0].recording, "old.rec");
  EXPECT_NE(l.on_line("undo", 5'000'000'000).find("nothing to undo"), std::string::npos);
  EXPECT_EQ(labels::load_push_labels(path).size(), 1u);  // the file's own label stays
  std::filesystem::remove(path);
}

TEST(LiveLabels, a_file_that_is_no_labels_file_is_refused_at_start) {
  const std::string path = temp_file("live_labels_bad");
  std::ofstream(path) << "pushes:\n  - {recording: a.rec, t_s: 1, region: R77, from: front}\n";
  EXPECT_THROW(LiveLabeller(path, "a.rec"), ConfigError);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace poise
