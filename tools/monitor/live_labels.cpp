#include "tools/monitor/live_labels.hpp"

#include <cstdio>
#include <filesystem>

#include "rt/config_error.hpp"

namespace poise {

LiveLabeller::LiveLabeller(std::string path, const std::string& recording)
    : path_(std::move(path)), recording_(std::filesystem::path(recording).filename().string()) {
  std::error_code ec;
  if (std::filesystem::exists(path_, ec) && std::filesystem::file_size(path_, ec) > 0) {
    labels_ = labels::load_push_labels(path_);
  }
  kept_ = labels_.size();
}

std::string LiveLabeller::on_line(const std::string& line, std::optional<int64_t> latest_t_ns) {
  const auto first = line.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const std::string text = line.substr(first, line.find_last_not_of(" \t\r") - first + 1);
  if (text == "undo") {
    if (added() == 0) return "label: nothing to undo (this run added no label)";
    const labels::PushLabel gone = labels_.back();
    labels_.pop_back();
    labels::write_push_labels(path_, labels_);
    return "label: removed " + labels::describe(gone) + "; " + std::to_string(labels_.size()) +
           " in " + path_;
  }
  std::string error;
  std::optional<labels::PushLabel> l = labels::parse_typed_label(text, error);
  if (!l) return "label not written: " + error;
  if (!latest_t_ns) return "label not written: no sample received yet (is poised running?)";
  l->recording = recording_;
  l->loop_time_s = static_cast<double>(*latest_t_ns) * 1e-9;
  l->file = path_;
  l->field = "pushes[" + std::to_string(labels_.size()) + "]";
  labels_.push_back(*l);
  try {
    labels::write_push_labels(path_, labels_);
  } catch (const ConfigError& e) {
    labels_.pop_back();
    return std::string("label not written: ") + e.what();
  }
  char t[48];
  std::snprintf(t, sizeof t, " at loop time %.3f s", *l->loop_time_s);
  return "label " + std::to_string(labels_.size()) + ": " + labels::describe(*l) + t + " -> " +
         path_;
}

}  // namespace poise
