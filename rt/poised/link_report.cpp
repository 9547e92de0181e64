#include "rt/poised/link_report.hpp"

namespace poise {

nlohmann::json link_report(const std::vector<LinkCounter>& counters) {
  nlohmann::json j = nlohmann::json::object();
  for (const LinkCounter& c : counters) j[c.device][c.name] = c.value;
  return j;
}

void set_link_status(TelemetryStatus& ts, const std::vector<LinkCounter>& counters,
                     const std::string& health) {
  ts.link_health = health;
  ts.link_counter_names.resize(counters.size());
  ts.link_counter_values.resize(counters.size());
  for (std::size_t i = 0; i < counters.size(); ++i) {
    ts.link_counter_names[i] = counters[i].device + "." + counters[i].name;
    ts.link_counter_values[i] = counters[i].value;
  }
}

}  // namespace poise
