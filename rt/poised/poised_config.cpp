#include "rt/poised/poised_config.hpp"

#include <filesystem>
#include <limits>

#include "rt/config_error.hpp"
#include "rt/yaml_fields.hpp"

namespace poise {
namespace {

// A file named relative to the config's folder; "" when optional and absent.
std::string path_field(const yaml::Fields& root, const char* key, bool required) {
  if (!required && !root.has(key)) return "";
  const std::string p = root.file_path(key);
  if (!std::filesystem::exists(p)) root.fail(key, "names " + p + ", which does not exist");
  return p;
}

}  // namespace

PoisedConfig load_poised_config(const std::string& path) {
  const yaml::Fields root = yaml::Fields::load(path);
  if (!root.node().IsMap()) root.fail("(file)", "is not a YAML mapping");
  root.known({"robot", "sim", "hw", "estimator", "estimator_kind", "policy", "controller",
              "telemetry", "rate_hz", "rt", "safety", "health", "telemetry_ring", "record_ring",
              "record_flush_ms"});

  PoisedConfig c;
  c.file = path;
  c.robot = path_field(root, "robot", true);
  c.sim = path_field(root, "sim", false);
  c.hw = path_field(root, "hw", false);
  c.estimator = path_field(root, "estimator", false);
  c.policy = path_field(root, "policy", false);
  c.telemetry = path_field(root, "telemetry", false);
  c.estimator_kind = root.choice("estimator_kind", {"current", "imu"}, "current");
  c.controller = root.get<std::string>("controller", "poise");
  c.rate_hz = root.number("rate_hz", 50, 2000, 1000.0);
  const yaml::Fields r = root.at("rt");
  r.known({"priority", "cpu", "lock_memory", "prefault_stack_kib", "telemetry_priority"});
  r.opt("priority", c.rt.priority);
  r.opt("cpu", c.rt.cpu);
  r.opt("lock_memory", c.rt.lock_memory);
  r.opt("prefault_stack_kib", c.rt.prefault_stack_kib);
  r.opt("telemetry_priority", c.rt.telemetry_priority);
  rt::validate_rt_config(c.rt, path);
  const yaml::Fields s = root.at("safety");
  s.known({"max_consecutive_overruns", "recover_hold_s"});
  constexpr int kIntMax = std::numeric_limits<int>::max();
  c.safety.max_consecutive_overruns =
      s.integer("max_consecutive_overruns", 1, kIntMax, c.safety.max_consecutive_overruns);
  s.opt("recover_hold_s", c.safety.recover_hold_s);  // .inf: never recover by itself
  if (!(c.safety.recover_hold_s >= 0)) s.fail("recover_hold_s", "must not be negative");
  const yaml::Fields h = root.at("health");
  // The noise bound was once in the thesis board's counts, which mean 16 times less current on
  // the fast board: a file still giving it in counts must be rewritten, not read in amps.
  if (h.has("current_noise_counts"))
    h.fail("current_noise_counts",
           "renamed current_noise_A: the bound is now in amps of load change, for any board "
           "(docs/faults.md, \"Noise bursts\")");
  h.known({"current_frozen_frames", "imu_frozen_samples", "limp_learn_s", "limp_min_load_A",
           "limp_idle_margin_A", "limp_partner_rise_A", "limp_hold_s", "limp_partner_share", "limp_partner_take", "limp_gap_s", "limp_model_load_A", "limp_leg_load_share", "noise_window",
           "current_noise_A", "current_noise_sigma_A", "gyro_noise_radps"});
  c.health.current_frozen_frames =
      h.integer("current_frozen_frames", 2, 10000, c.health.current_frozen_frames);
  c.health.imu_frozen_samples = h.integer("imu_frozen_samples", 2, 10000, c.health.imu_frozen_samples);
  c.health.limp_learn_s = h.number("limp_learn_s", 0.01, 100, c.health.limp_learn_s);
  c.health.limp_min_load_A = h.number("limp_min_load_A", 0, 100, c.health.limp_min_load_A);
  c.health.limp_idle_margin_A = h.number("limp_idle_margin_A", 0, 100, c.health.limp_idle_margin_A);
  c.health.limp_partner_rise_A =
      h.number("limp_partner_rise_A", 0, 100, c.health.limp_partner_rise_A);
  c.health.limp_hold_s = h.number("limp_hold_s", 0.001, 100, c.health.limp_hold_s);
  c.health.limp_partner_share =
      h.number("limp_partner_share", 0, 1, c.health.limp_partner_share);
  c.health.limp_partner_take = h.number("limp_partner_take", 0.01, 100, c.health.limp_partner_take);
  c.health.limp_gap_s = h.number("limp_gap_s", 0, 100, c.health.limp_gap_s);
  c.health.limp_model_load_A = h.number("limp_model_load_A", 0, 100, c.health.limp_model_load_A);
  c.health.limp_leg_load_share =
      h.number("limp_leg_load_share", 0.01, 1, c.health.limp_leg_load_share);
  c.health.noise_window = h.integer("noise_window", 1, rt::kMaxNoiseWindow, c.health.noise_window);
  c.health.current_noise_A = h.number("current_noise_A", 1e-6, 1e3, c.health.current_noise_A);
  c.health.current_noise_sigma_A =
      h.number("current_noise_sigma_A", 1e-6, 1e3, c.health.current_noise_sigma_A);
  c.health.gyro_noise_radps = h.number("gyro_noise_radps", 1e-9, 1e6, c.health.gyro_noise_radps);
  c.telemetry_ring = root.integer("telemetry_ring", 16, kIntMax, c.telemetry_ring);
  c.record_ring = root.integer("record_ring", 16, kIntMax, c.record_ring);
  c.record_flush_ms = root.integer("record_flush_ms", 1, 60000, c.record_flush_ms);
  return c;
}

}  // namespace poise
