// poise-train: the push classifier, magnitude regression and detector thresholds trained from
// `poised --record` recordings and a labels file, written in the trained-file format
// poise-campaign --train writes (docs/robot-setup.md, docs/estimation.md "Training").

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "estimators/model/robot_model.hpp"
#include "policy/balance/make_controller.hpp"
#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "rt/poised/pipeline_setup.hpp"
#include "rt/poised/poised_config.hpp"
#include "tools/campaign/recording_training.hpp"
#include "tools/campaign/training.hpp"

namespace {

using namespace poise;

constexpr const char* kUsage = R"(usage: poise-train --config FILE --recordings R... --labels FILE --train OUT [options]

Replays poised recordings (poised --record) through the estimator, as poised ran it, takes each
push the labels file names, and trains what poise-campaign --train trains (the linear
classifier, the magnitude regression, both detectors' thresholds) into OUT, in the same format
(classifier.trained_file in the estimator YAML).

  --config FILE       poised's configuration the recordings were made with (its estimator,
                      health checks and policy joints)
  --recordings R...   recordings (poised --record)
  --labels FILE       the pushes: pushes: [{recording: NAME, t_s: T, region: R1..R10,
                      from: front|back|left|right|DEG, magnitude_Nm: X (optional)}]
                      (t_s: seconds after the recording's first cycle, or instead
                      loop_time_s: the loop's own time, as poise-monitor --labels stamps
                      it; NAME: the recording's file name)
  --train OUT         the trained file to write
  --trained FILE      run the estimator with this trained file instead of the estimator
                      YAML's (its thresholds set where the feature window starts)
  --json FILE         per label: detected, latency, features; onsets no label explains

Exit codes: 0 written; 2 bad input (a file, a label, fewer than two regions labelled).
)";

int run(int argc, char** argv) {
  const CliArgs args(argc, argv,
                     {.valued = {"--config", "--labels", "--train", "--trained", "--json"},
                      .lists = {"--recordings"}});
  if (args.help()) {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  const PoisedConfig cfg = load_poised_config(args.required("--config"));
  const std::vector<std::string> recordings = args.list("--recordings");
  if (recordings.empty()) throw ConfigError("command line", "--recordings", "needs at least one recording");
  const std::string labels_path = args.required("--labels");
  const std::string out = args.required("--train");
  if (cfg.estimator.empty()) throw ConfigError(cfg.file, "estimator", "is missing");

  campaign::ReplaySetup setup;
  setup.est = est::load_estimator_config(cfg.estimator, false, args.str("--trained", ""));
  setup.est.controller = cfg.controller;
  setup.model = std::make_shared<const model::RobotModel>(model::load_robot_model(setup.est.robot_yaml));
  if (cfg.policy.empty()) throw ConfigError(cfg.file, "policy", "is missing");
  const policy::PolicySetup ps = policy::load_policy_setup(cfg.policy);
  const rt::PipelineConfig pc = make_pipeline_config(cfg, *setup.model, setup.est, ps.joints);
  setup.health = pc.health;
  setup.channels = pc.channels;

  const std::vector<campaign::PushLabel> labels = campaign::load_push_labels(labels_path);
  // Every label names a recording given.
  for (const campaign::PushLabel& l : labels) {
    bool found = false;
    for (const std::string& r : recordings)
      found = found || std::filesystem::path(r).filename().string() == l.recording;
    if (!found) {
      throw ConfigError(l.file, l.field + ".recording",
                        "'" + l.recording + "' is not among --recordings");
    }
  }

  std::vector<campaign::TrialResult> results;
  nlohmann::json report;
  int n_labels = 0, n_detected = 0, n_classified = 0;
  for (const std::string& path : recordings) {
    const rt::Recording rec = rt::read_recording(path);
    if (!rec.warning.empty()) std::fprintf(stderr, "poise-train: %s\n", rec.warning.c_str());
    if (rec.header.n_channels != static_cast<uint32_t>(setup.est.current.n_channels)) {
      throw ConfigError(path, "n_channels",
                        "the recording has " + std::to_string(rec.header.n_channels) +
                            " current channels, the estimator " +
                            std::to_string(setup.est.current.n_channels));
    }
    const std::string name = std::filesystem::path(path).filename().string();
    campaign::RecordingTrials t = campaign::trials_from_recording(setup, rec, name, labels);
    nlohmann::json jr{{"recording", path}, {"unlabelled_onsets_s", t.unlabelled_onsets_s}};
    for (std::size_t i = 0; i < t.labels.size(); ++i) {
      const campaign::TrialResult& r = t.results[i];
      ++n_labels;
      n_detected += r.current.detected ? 1 : 0;
      n_classified += r.classified ? 1 : 0;
      if (!r.current.detected) {
        std::fprintf(stderr, "poise-train: %s: the push labelled at %.3f s was not detected\n",
                     name.c_str(), t.labels[i].t_label_s);
      }
      std::string region = "R";
      region += std::to_string(r.spec.region);
      jr["labels"].push_back({{"t_s", t.labels[i].t_label_s},
                              {"region", region},
                              {"detected", r.current.detected},
                              {"latency_ms", r.current.latency_ms},
                              {"classified", r.classified},
                              {"features", r.features}});
    }
    for (double o : t.unlabelled_onsets_s) {
      std::fprintf(stderr, "poise-train: %s: an onset at %.3f s that no label explains\n", name.c_str(), o);
    }
    for (campaign::TrialResult& r : t.results) results.push_back(std::move(r));
    report["recordings"].push_back(jr);
  }

  campaign::TrainingReport rep;
  try {
    rep = campaign::train_from_trials(setup.est, results, 0.0, campaign::kThresholdMargin);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(labels_path, "pushes", e.what());
  }
  char comment[512];
  std::snprintf(comment, sizeof comment,
                "Trained by: poise-train --config %s --labels %s (%zu recordings, %d labelled pushes, "
                "%d trained; quiet peaks: current %.4f N·m, roll %.4f N·m, imu %.3f x threshold)",
                cfg.file.c_str(), labels_path.c_str(), recordings.size(), n_labels, rep.samples,
                rep.quiet_peak_current_Nm, rep.quiet_peak_current_roll_Nm, rep.quiet_peak_imu_ratio);
  est::save_trained_params(out, rep.params, comment);
  std::printf("%d labelled pushes, %d detected, %d classified; trained on %d -> %s\n", n_labels,
              n_detected, n_classified, rep.samples, out.c_str());
  if (args.has("--json")) {
    report["labels"] = n_labels;
    report["detected"] = n_detected;
    report["trained_on"] = rep.samples;
    report["onset_Nm"] = rep.params.onset_Nm;
    report["onset_roll_Nm"] = rep.params.onset_roll_Nm;
    std::ofstream f(args.required("--json"));
    if (!f) throw ConfigError("command line", "--json", "cannot write");
    f << report.dump(1) << "\n";
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return poise::run_program("poise-train", run, argc, argv); }
