#pragma once
// The capture step drawn (docs/policy.md, "Capture steps"): one trial of one controller, the
// sweep's push (half-sine, sweep_duration_s, at push_t_max_s) from --step-push, on the campaign's
// seed. Written to the --step-figure directory:
//   step_<R>_<direction>_<N·m>.svg   the controller's capture point, the true one (the
//       simulator's centre of mass plus its velocity over ω), the centre of mass and both soles'
//       centres against time, forward (x) and sideways (y), the soles' heights and the policy
//       state: tools/svg's figure;
//   step_<R>_<direction>_<N·m>_NN.png  the robot from its side (sagittal pushes) or from behind
//       (coronal), every step_frame_s from 0.1 s before the push to 1.2 s after, by the pose
//       optimiser's offscreen renderer (Mesa's software OpenGL: deterministic).
// Not RT.

#include "tools/campaign/trial.hpp"

namespace poise::campaign {

// Runs the trial and writes the figure and the frames; returns the trial (its series filled).
// Throws ConfigError when a file cannot be written, std::runtime_error when rendering fails.
TrialResult write_step_figure(const TrialContext& ctx);

}  // namespace poise::campaign
