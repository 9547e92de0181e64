#pragma once
// `poise-ga render --config POSES_CONFIG --poses TABLE.yaml --out DIR`: a PNG of the simulated
// robot in every entry of a pose table (read by the policy's own loader, so any table the
// policy accepts, the shipped one or one `poise-ga poses` wrote) and in the standing pose:
// DIR/standing.png, DIR/<group>_<direction>_<magnitude>.png (the 30 written entries). The
// robot and its standing pose come from the poses config's sim; an entry with a cell in the
// config is drawn at the end of the cell's push run (PosePicture), standing without a push.

#include <string>
#include <vector>

namespace poise::ga {

struct RenderOptions {
  bool help = false;  // --help: print the usage, nothing else
  std::string config_path;
  std::string poses_path;
  std::string out_dir;
  std::vector<std::string> entries;  // only these (and standing); empty: all
  int view_width = 320;
  int view_height = 400;
};

// Throws ConfigError("command line", flag, reason).
RenderOptions parse_render_options(const std::vector<std::string>& args);
std::string render_usage();
int run_render(const RenderOptions& options);

}  // namespace poise::ga
