"""poise-export and poise-plot end to end: a short simulated run with a push is recorded by
poised, exported to MCAP and read back by an independent reader (@mcap/core and Foxglove's
ROS 2 CDR decoder, tests/tools_export/read_mcap.js), and drawn by poise-plot.

usage: test_export.py NAME POISED EXPORT PLOT CONFIG URDF"""
import json
import math
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
NODE_MODULES = os.environ.get("POISE_NODE_MODULES", "/opt/poise-test-node/node_modules")
PER_CYCLE = ["/poise/joint_states", "/poise/imu", "/poise/currents", "/poise/estimate",
             "/poise/policy"]


def check(cond, what):
    if not cond:
        print("FAILED:", what)
        sys.exit(1)


def run(*args, expect=0):
    p = subprocess.run(list(args), capture_output=True, text=True, timeout=240)
    check(p.returncode == expect,
          f"{' '.join(args)} exited {p.returncode}, not {expect}\n{p.stdout}\n{p.stderr}")
    return p


def record(poised, config, tmp):
    rec, rep = os.path.join(tmp, "run.rec"), os.path.join(tmp, "report.json")
    run(poised, "--config", config, "--driver", "sim", "--deterministic", "--no-telemetry",
        "--controller", "poise",
        "--duration", "2", "--push", "R1:medium@0.8", "--record", rec, "--report", rep)
    with open(rep) as f:
        return rec, json.load(f)


def urdf_joints(urdf):
    return {j.get("name") for j in ET.parse(urdf).getroot().iter("joint")
            if j.get("type") != "fixed"}


def mcap_is_read_by_an_independent_reader(poised, export, plot, config, urdf, tmp):
    check(os.path.isdir(NODE_MODULES + "/@mcap/core"),
          f"@mcap/core not in {NODE_MODULES}: run scripts/setup.sh")
    rec, report = record(poised, config, tmp)
    cycles = report["cycles"]
    check(cycles == 2000, f"cycles {cycles}")
    out = os.path.join(tmp, "run.mcap")
    exported = json.loads(run(export, rec, "--mcap", out).stdout)
    env = dict(os.environ, NODE_PATH=NODE_MODULES)
    p = subprocess.run(["node", os.path.join(HERE, "read_mcap.js"), out], capture_output=True,
                       text=True, timeout=240, env=env)
    check(p.returncode == 0, f"read_mcap.js failed\n{p.stderr}")
    r = json.loads(p.stdout)
    print(json.dumps({k: r[k] for k in ("counts", "statistics", "chunks")}))
    check(r["profile"] == "ros2", f"profile {r['profile']}")
    # Every cycle poised ran is one message on each per-cycle topic, both ways of reading.
    for t in PER_CYCLE:
        check(r["counts"].get(t) == cycles, f"{t}: {r['counts'].get(t)} messages, {cycles} cycles")
        check(r["streamed"].get(t) == cycles, f"{t} streamed: {r['streamed'].get(t)}")
    check(r["stream_done"], "the stream reader did not reach the end magic")
    check(r["time_ordered"], "messages out of time order")
    # The events: at least the push's onset, its classification and the policy's answer.
    check(r["counts"].get("/poise/events", 0) >= 3, f"events {r['counts'].get('/poise/events')}")
    check(r["counts"] == exported["topics"] or
          all(r["counts"].get(t, 0) == n for t, n in exported["topics"].items()),
          f"reader {r['counts']} vs exporter {exported['topics']}")
    total = sum(r["counts"].values())
    check(r["statistics"]["messageCount"] == total, f"statistics {r['statistics']}")
    check(r["chunks"] >= 2, f"{r['chunks']} chunks")
    check(r["types"]["/poise/joint_states"] ==
          {"type": "sensor_msgs/msg/JointState", "encoding": "cdr", "schema_encoding": "ros2msg"},
          f"types {r['types']['/poise/joint_states']}")
    check(r["types"]["/poise/imu"]["type"] == "sensor_msgs/msg/Imu", "imu type")
    # Decoded by Foxglove's decoder from the file's own schema: URDF names, a unit quaternion.
    js = r["first"]["/poise/joint_states"]
    check(sorted(js["name"]) == sorted(urdf_joints(urdf)), f"joint names {js['name']}")
    check(len(js["position"]) == len(js["name"]), "positions")
    imu = r["first"]["/poise/imu"]
    q = imu["orientation"]
    check(abs(math.sqrt(q["x"]**2 + q["y"]**2 + q["z"]**2 + q["w"]**2) - 1) < 1e-9, f"q {q}")
    check(len(imu["orientation_covariance"]) == 9, "covariance")
    est = r["first"]["/poise/estimate"]
    check("accel_fwd_mps2" in est and "region" in est and len(est["tau_ext_nm"]) == len(js["name"]),
          f"estimate {est.keys()}")
    ev = r["first"]["/poise/events"]
    check(ev["kind"] in ("info", "classification", "policy_transition", "safe_mode_entered",
                         "safe_mode_left", "fault"), f"event {ev}")


def plot_draws_the_run_and_each_push(poised, export, plot, config, urdf, tmp):
    rec, _ = record(poised, config, tmp)
    out = os.path.join(tmp, "plots")
    r = json.loads(run(plot, rec, "--out", out).stdout)
    names = sorted(os.path.basename(f) for f in r["files"])
    check("run.svg" in names and "push_1.svg" in names, f"files {names}")
    for f in r["files"]:
        root = ET.parse(f).getroot()  # well-formed SVG
        text = " ".join(t.text or "" for t in root.iter("{http://www.w3.org/2000/svg}text"))
        for label in ("sagittal", "coronal", "pitch", "roll", "standing", "countering",
                      "push_detected"):
            check(label in text, f"{f}: no '{label}'")
        lines = list(root.iter("{http://www.w3.org/2000/svg}polyline"))
        check(len(lines) >= 11 + 2 + 2 + 1, f"{f}: {len(lines)} lines")
        check(os.path.getsize(f) < 2_000_000, f"{f}: {os.path.getsize(f)} bytes")


def bad_input_exits_2(poised, export, plot, config, urdf, tmp):
    nonrec = os.path.join(tmp, "not.rec")
    with open(nonrec, "w") as f:
        f.write("not a recording")
    for tool, args in ((export, [nonrec, "--mcap", os.path.join(tmp, "x.mcap")]),
                       (export, [os.path.join(tmp, "missing.rec"), "--mcap", "x.mcap"]),
                       (export, []),
                       (export, [nonrec]),
                       (plot, [nonrec, "--out", tmp]),
                       (plot, [nonrec, "--out", tmp, "--before", "-1"])):
        p = run(tool, *args, expect=2)
        check(p.stderr.strip() != "", f"{tool} {args}: no message")
    check("usage" in run(export, "--help").stdout, "export --help")
    check("usage" in run(plot, "--help").stdout, "plot --help")


def main():
    name, poised, export, plot, config, urdf = sys.argv[1:7]
    with tempfile.TemporaryDirectory() as tmp:
        globals()[name](poised, export, plot, config, urdf, tmp)
    print("ok", name)


if __name__ == "__main__":
    main()
