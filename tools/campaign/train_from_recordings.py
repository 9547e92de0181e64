#!/usr/bin/env python3
"""Training from poised recordings against training from the campaign, on the same pushes.

  train_from_recordings.py --build build [--trials N] [--eval-trials M] [--json OUT] [--check]

1. poise-campaign trains on N pushed trials of seed 1 under the passive controller (poised's
   default) and writes its trained file A; its JSON lists every trial (sim seed, region,
   magnitude, direction, length, start, point).
2. Each trial is run again by poised itself (--driver sim --deterministic, the trial's seed and
   push), recorded with --record; a labels file names each push as a person would (recording,
   start, region, direction, magnitude), every other one with its start in the loop's own time
   (loop_time_s, as poise-monitor --labels stamps it) instead of after the first cycle.
3. poise-train trains B from those recordings and labels.
4. poise-campaign evaluates A and B on M held-out trials of seed 2 (--trained), and the region
   accuracy of the trained classifier is compared. Also: how far the features poise-train took
   from the recordings are from the campaign's for the same push.

--check exits 1 unless the accuracies agree within 2 points and every labelled push was
detected. Runs at most two processes at a time (a 2-core machine).
"""

import argparse
import concurrent.futures
import json
import math
import os
import struct
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)}: exit {p.returncode}\n{p.stdout[-2000:]}{p.stderr[-2000:]}")
    return p


HEADER_BYTES = 248  # rt/pipeline/recording_format.hpp: RecordingHeader


def first_record_t_ns(path):
    """Loop time of a recording's first cycle (CycleRecord: cycle, then t_ns)."""
    with open(path, "rb") as f:
        data = f.read(HEADER_BYTES + 16)
    return struct.unpack_from("<q", data, HEADER_BYTES + 8)[0]


def trained_accuracy(path):
    with open(path) as f:
        s = json.load(f)["summary"]
    # "lda": the trained linear classifier (whatever classifier.kind fitted it).
    return s["passive"]["region"]["lda"]["accuracy"], s


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--trials", type=int, default=20)
    ap.add_argument("--eval-trials", type=int, default=20)
    ap.add_argument("--json")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--keep", help="keep the work files in this folder")
    a = ap.parse_args()
    bindir = os.path.join(a.build, "bin")
    campaign = os.path.join(bindir, "poise-campaign")
    poised = os.path.join(bindir, "poised")
    train = os.path.join(bindir, "poise-train")
    cfg_dir = os.path.join(ROOT, "config")
    campaign_yaml = os.path.join(cfg_dir, "estimators", "tigerbot_campaign.yaml")

    tmp_obj = None
    if a.keep:
        tmp = a.keep
        os.makedirs(tmp, exist_ok=True)
    else:
        tmp_obj = tempfile.TemporaryDirectory(prefix="poise_train_")
        tmp = tmp_obj.name
    # poised's configuration as shipped (the campaign's sim and estimator), on the normal
    # scheduler: these runs are lockstep simulations, nothing real-time about them.
    poised_yaml = os.path.join(tmp, "poised.yaml")
    with open(poised_yaml, "w") as f:
        f.write(f"robot: {cfg_dir}/robots/tigerbot/tigerbot.yaml\n"
                f"sim: {cfg_dir}/sim/tigerbot_sim.yaml\n"
                f"estimator: {cfg_dir}/estimators/tigerbot_estimator.yaml\n"
                f"policy: {cfg_dir}/policy/poise.yaml\ncontroller: passive\nrate_hz: 1000\n"
                f"rt: {{priority: 0, cpu: -1}}\n")

    a_yaml, a_json = os.path.join(tmp, "campaign_trained.yaml"), os.path.join(tmp, "campaign.json")
    run([campaign, "--config", campaign_yaml, "--trials", str(a.trials), "--quiet-trials", "0",
         "--seed", "1", "--controllers", "passive", "--threads", "2", "--no-progress",
         "--train", a_yaml, "--json", a_json])
    with open(a_json) as f:
        trials = [t for t in json.load(f)["trials"] if not t["quiet"]]

    labels, jobs = [], []
    for t in trials:
        name = f"trial_{t['index']:04d}.rec"
        off = t["offset_m"]
        spec = (f"{t['region']}:{t['magnitude_Nm']:.4f}Nm@{t['t_push_s']:.4f},"
                f"from={math.fmod(t['from_deg'] + 720.0, 360.0):.2f},dur={t['duration_s']:.4f},"
                f"off={off[0]:.4f}/{off[1]:.4f}/{off[2]:.4f}")
        length_s = t["t_push_s"] + 1.5  # the campaign's after_push_s
        jobs.append([poised, "--config", poised_yaml, "--driver", "sim", "--deterministic",
                     "--no-telemetry", "--seed", str(t["seed"]), "--duration", f"{length_s:.3f}",
                     "--push", spec, "--record", os.path.join(tmp, name)])
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as ex:
        list(ex.map(run, jobs))
    # Every other push labelled in the loop's own time, as poise-monitor --labels stamps it
    # live (the recording's first cycle plus the push's time), the rest as a person would.
    for k, (t, job) in enumerate(zip(trials, jobs)):
        name = os.path.basename(job[-1])
        if k % 2:
            when = f"loop_time_s: {first_record_t_ns(job[-1]) * 1e-9 + t['t_push_s']:.9f}"
        else:
            when = f"t_s: {t['t_push_s']:.4f}"
        labels.append(f"  - {{recording: {name}, {when}, region: {t['region']}, "
                      f"from: {t['from_deg']:.4f}, magnitude_Nm: {t['magnitude_Nm']:.4f}}}\n")
    labels_yaml = os.path.join(tmp, "labels.yaml")
    with open(labels_yaml, "w") as f:
        f.write("pushes:\n" + "".join(labels))

    b_yaml, b_json = os.path.join(tmp, "recordings_trained.yaml"), os.path.join(tmp, "train.json")
    run([train, "--config", poised_yaml, "--labels", labels_yaml, "--train", b_yaml, "--json", b_json,
         "--recordings", *[j[-1] for j in jobs]])
    with open(b_json) as f:
        tr = json.load(f)

    # The same push's features, from the campaign's trial and from its recording.
    feat_diff = 0.0
    for t, rec in zip(trials, tr["recordings"]):
        fa, fb = t.get("features") or [], rec["labels"][0]["features"]
        if fa and fb:
            feat_diff = max(feat_diff, max(abs(x - y) for x, y in zip(fa, fb)))

    acc = {}
    for name, trained in (("campaign", a_yaml), ("recordings", b_yaml)):
        out = os.path.join(tmp, f"eval_{name}.json")
        run([campaign, "--config", campaign_yaml, "--trials", str(a.eval_trials), "--quiet-trials",
             "0", "--seed", "2", "--controllers", "passive", "--threads", "2", "--no-progress",
             "--trained", trained, "--json", out])
        acc[name] = trained_accuracy(out)[0]

    result = {
        "train_trials": len(trials),
        "eval_trials": a.eval_trials,
        "labelled": tr["labels"],
        "detected": tr["detected"],
        "trained_on": tr["trained_on"],
        "accuracy_campaign": acc["campaign"],
        "accuracy_recordings": acc["recordings"],
        "difference_points": 100.0 * (acc["recordings"] - acc["campaign"]),
        "max_feature_difference": feat_diff,
        "command": f"python3 tools/campaign/train_from_recordings.py --trials {a.trials} "
                   f"--eval-trials {a.eval_trials}",
    }
    print(json.dumps(result, indent=1))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(result, f, indent=1)
    if a.check:
        ok = abs(result["difference_points"]) <= 2.0 and tr["detected"] == tr["labels"]
        if not ok:
            print("train_from_recordings: FAILED", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
