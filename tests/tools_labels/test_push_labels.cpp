// The labels file: its reader names every bad field; its writer's output reads back the same;
// the line typed live parses as the file's fields do.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "rt/config_error.hpp"
#include "tools/labels/push_labels.hpp"

namespace poise::labels {
namespace {

std::string temp_file(const std::string& stem) {
  return (std::filesystem::path(::testing::TempDir()) /
          (stem + "_" + std::to_string(getpid()) + ".yaml"))
      .string();
}

PushLabel label(const std::string& recording, int region, double from_deg, double magnitude_Nm = 0) {
  PushLabel l;
  l.recording = recording;
  l.region = region;
  l.from_deg = from_deg;
  l.magnitude_Nm = magnitude_Nm;
  l.file = "l.yaml";
  return l;
}

TEST(PushLabels, a_labels_file_reads_regions_directions_and_magnitudes_and_names_a_bad_field) {
  const std::string path = temp_file("labels_read");
  std::ofstream(path) << "pushes:\n"
                         "  - {recording: a.rec, t_s: 2.5, region: R9, from: left, magnitude_Nm: 1.5}\n"
                         "  - {recording: a.rec, t_s: 7.25, region: R10, from: 200}\n"
                         "  - {recording: b.rec, loop_time_s: 8123.25, region: R1, from: back}\n";
  const std::vector<PushLabel> l = load_push_labels(path);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0].region, 9);
  EXPECT_DOUBLE_EQ(l[0].from_deg, 90.0);
  EXPECT_DOUBLE_EQ(l[0].magnitude_Nm, 1.5);
  EXPECT_DOUBLE_EQ(l[0].t_s, 2.5);
  EXPECT_FALSE(l[0].loop_time_s.has_value());
  EXPECT_EQ(l[1].region, 10);
  EXPECT_DOUBLE_EQ(l[1].from_deg, 200.0);
  EXPECT_DOUBLE_EQ(l[1].magnitude_Nm, 0.0);  // not measured
  ASSERT_TRUE(l[2].loop_time_s.has_value());
  EXPECT_DOUBLE_EQ(*l[2].loop_time_s, 8123.25);
  EXPECT_EQ(l[2].recording, "b.rec");
  EXPECT_EQ(l[2].field, "pushes[2]");
  const auto refused = [&](const std::string& entry, const std::string& field) {
    std::ofstream(path) << "pushes:\n  - " << entry << "\n";
    try {
      load_push_labels(path);
      ADD_FAILURE() << "accepted " << entry;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_NE(e.field().find(field), std::string::npos) << e.what();
    }
  };
  refused("{recording: a.rec, t_s: 1, region: R11, from: front}", "pushes[0].region");
  refused("{recording: a.rec, t_s: 1, region: R1}", "pushes[0].from");
  refused("{recording: a.rec, t_s: 1, region: R1, from: sideways}", "pushes[0].from");
  refused("{recording: a.rec, t_s: 1, region: R1, from: front, force: 3}", "force");
  refused("{recording: a.rec, region: R1, from: front}", "pushes[0].t_s");  // no time
  refused("{recording: a.rec, t_s: 1, loop_time_s: 5, region: R1, from: front}", "pushes[0].t_s");
  refused("{recording: a.rec, loop_time_s: -1, region: R1, from: front}", "loop_time_s");
  std::filesystem::remove(path);
}

TEST(PushLabels, what_the_writer_writes_reads_back_the_same) {
  const std::string path = temp_file("labels_write");
  std::vector<PushLabel> in = {label("pushes_1.rec", 1, 0, 1.8), label("pushes_1.rec", 9, 90),
                               label("odd: \"name\", {x}.rec", 10, 37.5, 0.25),
                               label("r.rec", 4, 270)};
  in[0].t_s = 12.4;
  in[1].loop_time_s = 8123.456789123;
  in[2].loop_time_s = 0.001;
  write_push_labels(path, in);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const std::vector<PushLabel> out = load_push_labels(path);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].recording, in[i].recording) << i;
    EXPECT_EQ(out[i].t_s, in[i].t_s) << i;  // exactly: the writer's numbers round-trip
    EXPECT_EQ(out[i].loop_time_s, in[i].loop_time_s) << i;
    EXPECT_EQ(out[i].region, in[i].region) << i;
    EXPECT_EQ(out[i].from_deg, in[i].from_deg) << i;
    EXPECT_EQ(out[i].magnitude_Nm, in[i].magnitude_Nm) << i;
  }
  std::ifstream f(path);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("from: front"), std::string::npos);  // sides by name, as people write them
  EXPECT_NE(text.find("from: right"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(PushLabels, the_writer_names_the_file_it_cannot_write) {
  const std::string path = "/nonexistent_dir_for_poise_labels/labels.yaml";
  try {
    write_push_labels(path, {label("a.rec", 1, 0)});
    ADD_FAILURE() << "wrote " << path;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
  }
}

TEST(PushLabels, a_typed_line_gives_region_side_and_optional_magnitude) {
  std::string err;
  auto l = parse_typed_label("R1 front 5", err);
  ASSERT_TRUE(l) << err;
  EXPECT_EQ(l->region, 1);
  EXPECT_EQ(l->from_deg, 0.0);
  EXPECT_EQ(l->magnitude_Nm, 5.0);
  l = parse_typed_label("  r9   left ", err);
  ASSERT_TRUE(l) << err;
  EXPECT_EQ(l->region, 9);
  EXPECT_EQ(l->from_deg, 90.0);
  EXPECT_EQ(l->magnitude_Nm, 0.0);
  l = parse_typed_label("R10 135 2.5", err);
  ASSERT_TRUE(l) << err;
  EXPECT_EQ(l->from_deg, 135.0);
  EXPECT_EQ(l->magnitude_Nm, 2.5);
  for (const char* bad : {"", "R1", "R0 front", "R11 front", "X1 front", "R1 sideways",
                          "R1 front -3", "R1 front 5x", "R1 front 5 extra", "R1 900"}) {
    err.clear();
    EXPECT_FALSE(parse_typed_label(bad, err)) << bad;
    EXPECT_FALSE(err.empty()) << bad;
  }
}

TEST(PushLabels, loop_time_labels_resolve_against_their_recording_and_others_are_left_alone) {
  std::vector<PushLabel> all = {label("a.rec", 1, 0), label("a.rec", 2, 0), label("b.rec", 3, 0)};
  all[0].loop_time_s = 105.5;
  all[1].t_s = 2.0;
  all[2].loop_time_s = 9999;
  for (std::size_t i = 0; i < all.size(); ++i) all[i].field = "pushes[" + std::to_string(i) + "]";
  const std::vector<PushLabel> a = labels_of_recording(all, "a.rec", 100.0, 160.0);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_DOUBLE_EQ(a[0].t_s, 5.5);  // after the first cycle
  EXPECT_EQ(a[0].region, 1);
  EXPECT_DOUBLE_EQ(a[1].t_s, 2.0);
  try {
    labels_of_recording(all, "b.rec", 100.0, 160.0);  // 9999 s is not in b.rec's span
    ADD_FAILURE() << "accepted a label outside its recording";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "l.yaml");
    EXPECT_EQ(e.field(), "pushes[2].loop_time_s");
    EXPECT_NE(e.reason().find("b.rec"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace poise::labels
