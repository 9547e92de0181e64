#!/usr/bin/env python3
"""End-to-end tests of poised: test_poised.py NAME POISED CONFIG. Exit 0 = pass."""
import json
import os
import subprocess
import sys
import tempfile


def run(poised, *args, expect=0):
    p = subprocess.run([poised, *args], capture_output=True, text=True, timeout=280)
    if p.returncode != expect:
        raise AssertionError(f"{' '.join([poised, *args])}: exit {p.returncode}, wanted {expect}\n"
                             f"stdout: {p.stdout[-2000:]}\nstderr: {p.stderr[-2000:]}")
    return p


def report(poised, config, tmp, *extra):
    path = os.path.join(tmp, "r.json")
    run(poised, "--config", config, "--driver", "sim", "--deterministic", "--no-telemetry",
        "--report", path, *extra)
    with open(path) as f:
        return json.load(f)


def check(cond, what):
    if not cond:
        raise AssertionError(what)


def sim_stands_and_reports(poised, config, tmp):
    r = report(poised, config, tmp, "--duration", "5")
    check(r["cycles"] == 5000, f"cycles {r['cycles']}")
    check(r["fallen"] is False, "the robot fell while standing")
    check(r["max_tilt_deg"] < 5.0, f"max_tilt_deg {r['max_tilt_deg']}")
    check(r["heap_allocations_in_loop"] == 0, f"allocations {r['heap_allocations_in_loop']}")
    check(r["safe_mode_entries"] <= 1, f"safe mode entries {r['safe_mode_entries']}")
    check(r["wall_s"] > 0, "wall_s")


def report_has_timing_fields(poised, config, tmp):
    r = report(poised, config, tmp, "--cycles", "500")
    for k in ("cycles", "rate_hz", "rt", "wake_latency_us", "compute_us", "overruns",
              "heap_allocations_in_loop", "events", "fallen", "max_tilt_deg",
              "safe_mode_entries", "wall_s"):
        check(k in r, f"report lacks {k}")
    for k in ("policy", "priority", "cpu", "mlocked"):
        check(k in r["rt"], f"rt lacks {k}")
    for h in ("wake_latency_us", "compute_us"):
        for k in ("p50", "p99", "p999", "max"):
            check(k in r[h], f"{h} lacks {k}")


def push_is_reported(poised, config, tmp):
    r = report(poised, config, tmp, "--duration", "3", "--push", "R1:medium@1.0")
    check(len(r["pushes"]) == 1, f"pushes {r['pushes']}")
    p = r["pushes"][0]
    check(p["region"] == "R1" and abs(p["t_s"] - 1.0) < 1e-9 and p["applied"], f"push {p}")
    check(p["magnitude_Nm"] > 0, "push magnitude")


def replay_reproduces_recording(poised, config, tmp):
    rec = os.path.join(tmp, "run.rec")
    out1 = os.path.join(tmp, "a.json")
    run(poised, "--config", config, "--driver", "sim", "--deterministic", "--no-telemetry",
        "--duration", "2", "--push", "R9:medium@0.5", "--record", rec, "--report", out1)
    out2 = os.path.join(tmp, "b.json")
    run(poised, "--config", config, "--driver", "replay", "--input", rec, "--no-telemetry",
        "--report", out2)
    with open(out1) as f:
        a = json.load(f)
    with open(out2) as f:
        b = json.load(f)
    check(b["replay"]["cycles"] == a["cycles"] == 2000, f"cycles {b['replay']} {a['cycles']}")
    check(b["replay"]["output_mismatches"] == 0, f"mismatches {b['replay']}")
    # The same seed and pushes twice: identical recordings.
    rec2 = os.path.join(tmp, "run2.rec")
    run(poised, "--config", config, "--driver", "sim", "--deterministic", "--no-telemetry",
        "--duration", "2", "--push", "R9:medium@0.5", "--record", rec2)
    with open(rec, "rb") as f1, open(rec2, "rb") as f2:
        check(f1.read() == f2.read(), "two deterministic runs recorded different bytes")
    # A corrupted recording is refused with exit 2.
    bad = os.path.join(tmp, "bad.rec")
    with open(rec, "rb") as f, open(bad, "wb") as g:
        g.write(f.read()[:-7])
    p = run(poised, "--config", config, "--driver", "replay", "--input", bad, "--no-telemetry",
            expect=2)
    check("partial record" in p.stderr, p.stderr)


def bad_input_exits_2(poised, config, tmp):
    cases = [
        (["--config", config, "--bogus"], "--bogus"),
        (["--config", config, "--rate", "5000"], "--rate"),
        (["--config", config, "--driver", "sim", "--push", "R42:medium@1"], "--push"),
        (["--config", config, "--driver", "sim", "--duration", "1", "--push", "R1:medium@3"],
         "--push"),
        (["--config", config, "--driver", "sim", "--push", "R1:medium"], "--push"),
        (["--config", os.path.join(tmp, "missing.yaml")], "missing.yaml"),
        (["--config", config, "--controller", "nonesuch", "--cycles", "1"], "controller"),
    ]
    for args, needle in cases:
        p = run(poised, *args, "--no-telemetry", expect=2)
        check(needle in p.stderr, f"{args}: message does not name {needle}: {p.stderr}")
    robot = os.path.join(os.path.dirname(os.path.abspath(config)), "robots/tigerbot/tigerbot.yaml")
    bad_yaml = os.path.join(tmp, "bad.yaml")
    with open(bad_yaml, "w") as f:
        f.write(f"robot: {robot}\nrate_hz: fast\n")
    p = run(poised, "--config", bad_yaml, expect=2)
    check("rate_hz" in p.stderr and "bad.yaml" in p.stderr, p.stderr)
    with open(bad_yaml, "w") as f:
        f.write(f"robot: {robot}\nrate: 100\n")
    p = run(poised, "--config", bad_yaml, expect=2)
    check("rate" in p.stderr and "unknown field" in p.stderr, p.stderr)
    # A typo inside the rt: and safety: sections is named too, with its dotted path.
    for section, key in (("rt", "priorty: 80"), ("safety", "recover_hold: 0.5")):
        with open(bad_yaml, "w") as f:
            f.write(f"robot: {robot}\n{section}:\n  {key}\n")
        p = run(poised, "--config", bad_yaml, expect=2)
        field = section + "." + key.split(":")[0]
        check("bad.yaml" in p.stderr and field in p.stderr and "unknown field" in p.stderr,
              f"{section}: {p.stderr}")


def lost_device_ends_the_run_with_exit_1(poised, config, tmp):
    # The emulator's hardware description, its serial devices pointing nowhere: the links never
    # open, and once they have been down for device_lost_after_ms the run must end (exit 1),
    # not go on for the 5 s asked for.
    cfg_dir = os.path.dirname(os.path.abspath(config))
    with open(os.path.join(cfg_dir, "hw/tigerbot_emu_hw.yaml")) as f:
        hw = f.read()
    hw = hw.replace("robot: ../robots/", f"robot: {cfg_dir}/robots/")
    hw = hw.replace("device_lost_after_ms: 1000", "device_lost_after_ms: 200")
    hw = hw.replace("/tmp/poise-emu/", os.path.join(tmp, "absent") + "/")
    hw_yaml = os.path.join(tmp, "hw.yaml")
    with open(hw_yaml, "w") as f:
        f.write(hw)
    poised_yaml = os.path.join(tmp, "poised.yaml")
    with open(poised_yaml, "w") as f:
        f.write(f"robot: {cfg_dir}/robots/tigerbot/tigerbot.yaml\nhw: {hw_yaml}\n"
                f"estimator: {cfg_dir}/estimators/tigerbot_estimator.yaml\n"
                f"policy: {cfg_dir}/policy/poise.yaml\ncontroller: passive\n"
                f"rt: {{priority: 0, cpu: -1}}\n")
    path = os.path.join(tmp, "r.json")
    p = run(poised, "--config", poised_yaml, "--driver", "hw", "--duration", "5",
            "--no-telemetry", "--report", path, expect=1)
    check("device" in p.stderr and "lost" in p.stderr, p.stderr)
    with open(path) as f:
        r = json.load(f)
    check("device_lost" in r["driver_faults"], f"driver_faults {r.get('driver_faults')}")
    check(r["cycles"] < 2500, f"the run went on for {r['cycles']} cycles")
    check(r["safe_mode_entries"] >= 1, "no safe stance before the end")


def main():
    name, poised, config = sys.argv[1:4]
    with tempfile.TemporaryDirectory() as tmp:
        globals()[name](poised, config, tmp)
    print(f"{name}: passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
