#pragma once
// The base's swings after a push, from the simulator's truth (the campaign's trial and the step
// optimiser judge the end state by it: docs/policy.md, "Impulse sweep"). What is measured is the
// vertical as the base sees it: the world's z axis in the base's frame, against where the base
// saw it before the push. In the base's own frame, so that a turn about the vertical is no tilt.
// The standing robot leans (TigerBot's pelvis about 2.3° forward); a step that lands it facing
// elsewhere turns that lean with it, and the base's z axis in the world then moves by
// 2·lean·sin(turn/2) (1.9° for a turn of 60°) while the lean is exactly what it was.
//
// Small angles: a tilt is the horizontal part of the change (rad), as a tilt of the vertical
// seen from the base. RT-safe, allocation-free (plain data).

namespace poise::sim {

struct BaseSwing {
  // The base's orientation (w, x, y, z: MuJoCo's free joint quaternion, base to world) each
  // cycle; before_push: the reference is taken (the latest such call's).
  void add(const double quat_wxyz[4], bool before_push);
  // Since the push: the largest excursion (the first swing), the largest excursion against the
  // first swing's direction (a swing back past upright), the latest one (the tilt now) and the
  // latest turn about the vertical against the reference (positive to the left). Unit: [rad]
  double peak_rad() const { return peak_; }
  double opposite_rad() const { return opposite_; }
  double tilt_rad() const { return dev_; }
  double turn_rad() const { return turn_; }

 private:
  double pre_x_ = 0, pre_y_ = 0, pre_heading_ = 0;
  double peak_x_ = 0, peak_y_ = 0, peak_ = 0, opposite_ = 0, dev_ = 0, turn_ = 0;
};

}  // namespace poise::sim
