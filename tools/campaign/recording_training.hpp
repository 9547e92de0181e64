#pragma once
// Training from the robot's own recordings (poise-train, docs/robot-setup.md): `poised --record`
// runs while a person pushes the robot; a labels file says when each push came, where, from
// which side and, where a force gauge measured it, how hard. The recordings are replayed
// through the estimator (the pipeline's sensor checks, then PushEstimator and the IMU-only
// detector, cycle by cycle as poised ran them) and each labelled push becomes a trial result
// like a campaign trial's, so train_from_trials (training.hpp) fits the same trained file the
// campaign writes. Not RT.

#include <memory>
#include <string>
#include <vector>

#include "estimators/model/robot_model.hpp"
#include "estimators/push/estimator_config.hpp"
#include "rt/pipeline/recording_format.hpp"
#include "rt/pipeline/sensor_health.hpp"
#include "tools/labels/push_labels.hpp"
#include "tools/campaign/trial.hpp"

namespace poise::campaign {

// The labels file (tools/labels/push_labels.hpp) has its one reader there.
using labels::PushLabel;
using labels::load_push_labels;

struct RecordingMatch {
  double t_label_s = 0;
  bool detected = false;
  double latency_ms = 0;
};

struct RecordingTrials {
  std::vector<TrialResult> results;    // one per labelled push, plus one quiet result (peaks)
  std::vector<RecordingMatch> labels;  // per label of this recording, in file order
  std::vector<double> unlabelled_onsets_s;  // onsets no label explains (false alarms, or a push
                                            // nobody labelled)
};

struct ReplaySetup {
  est::EstimatorConfig est;
  std::shared_ptr<const model::RobotModel> model;
  rt::HealthConfig health;
  rt::HealthChannels channels;
  double label_before_s = 0.3;  // an onset this long before a label's time still matches it
  double detect_window_s = 0.5;  // ... or this long after (the campaign's detection window)
  double after_push_s = 3.0;     // standing after a push is not quiet standing for this long
};

// Replays one recording with its labels (those whose recording is this file's name). A label
// stamped in loop time is taken relative to the recording's first cycle; one outside the
// recording's span is a ConfigError naming the label (a label meant for another recording).
RecordingTrials trials_from_recording(const ReplaySetup& setup, const rt::Recording& rec,
                                      const std::string& name, const std::vector<PushLabel>& labels);

}  // namespace poise::campaign
