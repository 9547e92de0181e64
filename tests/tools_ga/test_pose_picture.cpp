// Offscreen pictures of the simulated robot (EGL surfaceless Mesa, MuJoCo 2.2.2, libpng).
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "tools/ga/png_file.hpp"
#include "tools/ga/pose_picture.hpp"
#include "tools/ga/poses_config.hpp"

namespace poise::ga {
namespace {

const std::string kConfig = std::string(POISE_SOURCE_DIR) + "/tools/ga/poses.yaml";

// Pixels of the robot's colour (orange: red well above blue) in an image.
int robot_pixels(const RgbImage& im) {
  int n = 0;
  for (std::size_t i = 0; i + 2 < im.rgb.size(); i += 3) {
    n += im.rgb[i] > 120 && im.rgb[i] > im.rgb[i + 2] + 60;
  }
  return n;
}

TEST(PosePicture, renders_the_standing_robot_at_the_right_size_not_blank_and_deterministic) {
  PosesConfig cfg = load_poses_config(kConfig);
  cfg.sim.settle_s = 0.5;
  PosePicture picture(cfg.sim, PosePictureConfig{96, 120, cfg.timeline});
  const std::vector<double> q = cfg.sim.robot.standing_q_rad;
  const RgbImage a = picture.render(q, "standing");
  ASSERT_EQ(a.width, 192);
  ASSERT_EQ(a.height, 120);
  ASSERT_EQ(a.rgb.size(), 192U * 120U * 3U);
  std::set<std::uint32_t> colours;
  for (std::size_t i = 0; i + 2 < a.rgb.size(); i += 3) {
    colours.insert(static_cast<std::uint32_t>(a.rgb[i]) << 16 | a.rgb[i + 1] << 8 | a.rgb[i + 2]);
  }
  EXPECT_GT(colours.size(), 20U);   // floor, sky, lit and shaded robot, text
  EXPECT_GT(robot_pixels(a), 400);  // the robot is in the frame, both views
  EXPECT_FALSE(picture.fallen());
  const RgbImage b = picture.render(q, "standing");
  EXPECT_EQ(a.rgb, b.rgb);  // the same state draws the same pixels

  // A deep squat is another picture.
  std::vector<double> squat = q;
  for (const char* j : {"l_knee", "r_knee"}) {
    squat[static_cast<std::size_t>(cfg.sim.robot.joint_index(j))] += 0.8;
  }
  for (const char* j : {"l_hip_pitch", "r_hip_pitch", "l_ankle_pitch", "r_ankle_pitch"}) {
    squat[static_cast<std::size_t>(cfg.sim.robot.joint_index(j))] -= 0.4;
  }
  EXPECT_NE(picture.render(squat, "standing").rgb, a.rgb);

  // Through a PNG file and back, unchanged.
  const std::string path = testing::TempDir() + "/pose_picture_test.png";
  write_png(path, a);
  const RgbImage back = read_png(path);
  EXPECT_EQ(back.width, a.width);
  EXPECT_EQ(back.height, a.height);
  EXPECT_EQ(back.rgb, a.rgb);
}

}  // namespace
}  // namespace poise::ga
