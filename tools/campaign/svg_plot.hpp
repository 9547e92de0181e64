#pragma once
// SVG plots of one trial like the thesis's Figs 13.2–13.9: each current channel's counts over
// the standing baseline, the sagittal and coronal sums, and their difference per cycle, against
// time around the push. Drawn with tools/svg. Not RT.

#include <string>
#include <vector>

#include "tools/campaign/trial.hpp"

namespace poise::campaign {

// Writes path; channel names label the lines. Throws ConfigError when it cannot be written.
void write_trial_svg(const std::string& path, const TrialResult& r,
                     const std::vector<std::string>& channel_names);

}  // namespace poise::campaign
