#pragma once
// poised's own configuration file (config/tigerbot.yaml): the loop's rate and real-time
// settings, the safety supervisor, and where every part's configuration lives (paths relative
// to this file). Each part loads and validates its own file; this one only names them.

#include <string>

#include "rt/rt_setup.hpp"
#include "rt/pipeline/safety_supervisor.hpp"
#include "rt/pipeline/sensor_health.hpp"

namespace poise {

struct PoisedConfig {
  std::string file;           // this file's path, for messages
  std::string robot;          // robot description YAML (names its URDF)
  std::string sim;            // simulated robot YAML (drivers/sim)
  std::string hw;             // hardware YAML (drivers/...)
  std::string estimator;      // estimator YAML
  std::string estimator_kind = "current";  // current | imu
  std::string policy;         // policy YAML (pose table, laws)
  std::string controller = "poise";        // poise | thesis | passive | ankle | hip | imu_step
  std::string telemetry;      // telemetry YAML (ipc/)
  double rate_hz = 1000;
  rt::RtConfig rt;
  rt::SafetyConfig safety;
  rt::HealthConfig health;    // what SensorHealth calls frozen or limp
  int telemetry_ring = 4096;  // TelemetryRecords buffered between the RT and telemetry threads
  int record_ring = 8192;     // CycleRecords buffered for --record
  int record_flush_ms = 100;  // --record syncs to the disk this often: a cut loses at most this
};

// Not RT-safe. Throws ConfigError(file, field, reason).
PoisedConfig load_poised_config(const std::string& path);

}  // namespace poise
