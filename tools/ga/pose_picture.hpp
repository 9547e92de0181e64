#pragma once
// A picture of the simulated robot in a pose, as the optimiser scores it: the settled standing
// robot (drivers/sim's SimRobot, the same model and seed) takes the pose's push and moves into
// the pose on the optimiser's timeline (SimPoseProblem: from react_s after the push, over
// ramp_s, held until hold_s after the push); at the end it is rendered from the front and from
// its left side, the two views side by side. Without a push it moves into the pose at once and
// is drawn hold_s later. What is drawn is the physics' state: a pose that does not hold the
// push shows the robot fallen.
//
// Not RT; one PosePicture per thread (it owns an OpenGL context).

#include <string>
#include <vector>

#include "drivers/sim/sim_config.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "tools/ga/offscreen_renderer.hpp"
#include "tools/ga/sim_pose_problem.hpp"

namespace poise::ga {

struct PosePictureConfig {
  int view_width = 320;  // each of the two views; the picture is twice as wide
  int view_height = 400;
  PoseTimeline timeline;
};

class PosePicture {
 public:
  PosePicture(const sim::SimConfig& sim, PosePictureConfig cfg = {});

  // q_rad: every joint in the description's order (the sim's standing_q_rad() plus offsets);
  // `label` names the pose in the front view; the side view names the push. Throws
  // std::invalid_argument on a wrong size.
  RgbImage render(const std::vector<double>& q_rad, const std::string& label = "",
                  const sim::PushSpec* push = nullptr);
  // Whether the robot had fallen in the last picture (the sim's ground truth).
  bool fallen() const { return robot_.ground_truth().fallen; }

  const sim::SimRobot& robot() const { return robot_; }
  const std::string& gl_renderer() const { return renderer_.gl_renderer(); }

 private:
  PosePictureConfig cfg_;
  sim::SimRobot robot_;
  OffscreenRenderer renderer_;
  std::uint64_t seed_;
  double root_height_m_ = 0.0;  // the root link above the floor, standing
};

}  // namespace poise::ga
