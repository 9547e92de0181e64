#pragma once
// poise-monitor --labels: the person pushing the robot types a line as they push
// ("R1 front 5": region, where from, N m if a force gauge measured it) and the monitor adds a
// label to the labels file poise-train reads (tools/labels/push_labels.hpp, its one
// writer), stamped with the loop time of the latest sample received: the robot's own clock,
// which the recording's cycles carry too, so no clock of this machine enters the label.
// Not RT.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tools/labels/push_labels.hpp"

namespace poise {

class LiveLabeller {
 public:
  // path's labels are kept if the file exists (a ConfigError if it is no labels file);
  // recording: the file name `poised --record` writes (its folder is dropped, as poise-train
  // matches labels on the name).
  LiveLabeller(std::string path, const std::string& recording);

  // One typed line: a label, "undo" (drops the last label this run added), or blank
  // (ignored). latest_t_ns: the loop time of the latest per-cycle sample received, nullopt
  // while none has arrived. Writes the file whenever its labels change; returns what to tell
  // the person.
  std::string on_line(const std::string& line, std::optional<int64_t> latest_t_ns);

  const std::vector<labels::PushLabel>& labels() const { return labels_; }
  std::size_t added() const { return labels_.size() - kept_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_, recording_;
  std::vector<labels::PushLabel> labels_;
  std::size_t kept_ = 0;  // labels the file had before this run
};

}  // namespace poise
