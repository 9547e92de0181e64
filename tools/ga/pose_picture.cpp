#include "tools/ga/pose_picture.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace poise::ga {

PosePicture::PosePicture(const sim::SimConfig& sim, PosePictureConfig cfg)
    : cfg_(cfg),
      robot_(sim),
      renderer_(robot_.model(), cfg.view_width, cfg.view_height),
      seed_(sim.seed) {
  const mjModel* m = robot_.model();
  root_height_m_ = robot_.data()->xpos[3 * m->body_rootid[1] + 2];
}

RgbImage PosePicture::render(const std::vector<double>& q_rad, const std::string& label,
                             const sim::PushSpec* push) {
  const int n = robot_.n_joints();
  if (q_rad.size() != static_cast<std::size_t>(n)) {
    throw std::invalid_argument("PosePicture: need one angle per joint");
  }
  robot_.reset(seed_);  // the same settled robot for every picture
  if (push) robot_.schedule_push(*push);
  const PoseTimeline& tl = cfg_.timeline;
  const double t_push = push ? push->t_s : 0.0;
  const double t_move = push ? t_push + tl.react_s : 0.0;
  const std::vector<double>& q0 = robot_.standing_q_rad();
  SensorFrame frame;
  JointCommand cmd;
  cmd.n_joints = static_cast<uint16_t>(n);
  const auto cycles = static_cast<int64_t>(std::llround((t_push + tl.hold_s) * 1e3));
  for (int64_t k = 0; k <= cycles; ++k) {
    const int64_t t_ns = k * 1'000'000;  // the controller's 1 kHz
    robot_.read(t_ns, frame);
    if (robot_.fault().active) break;  // draw what there is
    const double t_s = static_cast<double>(k) * 1e-3;
    const double a = std::clamp((t_s - t_move) / tl.ramp_s, 0.0, 1.0);
    cmd.t_ns = t_ns;
    for (int j = 0; j < n; ++j) {
      const auto u = static_cast<std::size_t>(j);
      cmd.q_rad[u] = q0[u] + a * (q_rad[u] - q0[u]);
    }
    robot_.write(t_ns, cmd);
  }

  // Both views look at a point above the robot's root, at the same height and distance for
  // every pose (set by the standing robot), far enough to hold a fall in the frame too.
  const mjModel* m = robot_.model();
  const mjData* d = robot_.data();
  const int root = m->body_rootid[1];
  const double height_m = std::max(0.2, 2.0 * root_height_m_);
  CameraView view;
  view.lookat_m[0] = d->xpos[3 * root + 0];
  view.lookat_m[1] = d->xpos[3 * root + 1];
  view.lookat_m[2] = 0.6 * height_m;
  view.distance_m = 2.2 * height_m;
  view.elevation_deg = -18.0;
  view.azimuth_deg = 180.0;  // from the front (the robot faces +x)
  const RgbImage front = renderer_.render(d, view, label);
  view.azimuth_deg = -90.0;  // from its left (looking along -y)
  const RgbImage side = renderer_.render(d, view, push ? push->text : std::string("no push"));

  RgbImage out;
  out.width = 2 * cfg_.view_width;
  out.height = cfg_.view_height;
  out.rgb.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 3);
  const auto half = static_cast<std::size_t>(cfg_.view_width) * 3;
  for (int y = 0; y < out.height; ++y) {
    const auto src = static_cast<std::size_t>(y) * half;
    const auto dst = static_cast<std::size_t>(y) * 2 * half;
    std::memcpy(out.rgb.data() + dst, front.rgb.data() + src, half);
    std::memcpy(out.rgb.data() + dst + half, side.rgb.data() + src, half);
  }
  return out;
}

}  // namespace poise::ga
