#!/usr/bin/env python3
"""End-to-end tests of poised: test_poised.py NAME POISED CONFIG. Exit 0 = pass."""
import json
import os
import signal
import struct
import subprocess
import sys
import tempfile
import time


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
    # A recording cut mid-record replays up to its last whole record, with a warning.
    cut = os.path.join(tmp, "cut.rec")
    with open(rec, "rb") as f, open(cut, "wb") as g:
        g.write(f.read()[:-7])
    out3 = os.path.join(tmp, "c.json")
    p = run(poised, "--config", config, "--driver", "replay", "--input", cut, "--no-telemetry",
            "--report", out3)
    check("cut short" in p.stderr and "cut.rec" in p.stderr, p.stderr)
    with open(out3) as f:
        c = json.load(f)
    check(c["replay"]["cycles"] == 1999 and c["replay"]["output_mismatches"] == 0
          and c["replay"]["cut_short"], f"cut replay {c['replay']}")
    # One cut inside the header, or inside the first record, is refused with exit 2.
    for keep, needle in ((100, "header"), (HEADER_BYTES + 500, "no whole cycle")):
        bad = os.path.join(tmp, "bad.rec")
        with open(rec, "rb") as f, open(bad, "wb") as g:
            g.write(f.read()[:keep])
        p = run(poised, "--config", config, "--driver", "replay", "--input", bad,
                "--no-telemetry", expect=2)
        check(needle in p.stderr, p.stderr)


HEADER_BYTES = 248  # rt/pipeline/recording_format.hpp: RecordingHeader


def record_bytes(path):
    """One record's size, as the recording's header says (0 before the header is on disk)."""
    with open(path, "rb") as f:
        head = f.read(16)
    return struct.unpack_from("<I", head, 12)[0] if len(head) == 16 else 0


def last_record_t_ns(path):
    """Loop time of the last whole record, and how many whole records the file holds."""
    with open(path, "rb") as f:
        data = f.read()
    size = struct.unpack_from("<I", data, 12)[0]
    n = (len(data) - HEADER_BYTES) // size
    if n <= 0:
        return None, 0
    return struct.unpack_from("<q", data, HEADER_BYTES + (n - 1) * size + 8)[0], n


def killed_recording_replays(poised, config, tmp):
    """kill -9 a real-time poised --record: the file replays up to within a flush period."""
    rec = os.path.join(tmp, "killed.rec")
    proc = subprocess.Popen([poised, "--config", config, "--driver", "sim", "--no-telemetry",
                             "--record", rec], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:  # the simulator settles first, then the loop runs
            if (os.path.exists(rec) and record_bytes(rec) > 0 and
                    os.path.getsize(rec) > HEADER_BYTES + record_bytes(rec) * 500):
                break
            if proc.poll() is not None:
                raise AssertionError(f"poised ended early: {proc.stderr.read()}")
            time.sleep(0.05)
        time.sleep(1.5)
        t_kill_ns = time.clock_gettime_ns(time.CLOCK_MONOTONIC)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    last_t, n = last_record_t_ns(rec)
    check(n > 1500, f"only {n} records before the kill")
    lost_ms = (t_kill_ns - last_t) * 1e-6
    # The recorder syncs every record_flush_ms (100 in tigerbot.yaml); allow 50 ms of scheduling.
    check(lost_ms <= 150, f"the kill lost {lost_ms:.1f} ms of records")
    out = os.path.join(tmp, "k.json")
    p = run(poised, "--config", config, "--driver", "replay", "--input", rec, "--no-telemetry",
            "--report", out)
    with open(out) as f:
        r = json.load(f)
    check(r["replay"]["cycles"] == n, f"replayed {r['replay']['cycles']} of {n}")
    check(r["replay"]["output_mismatches"] == 0, f"mismatches {r['replay']}")
    print(f"kill -9: {n} whole records, the last {lost_ms:.1f} ms before the kill; "
          f"cut short: {r['replay']['cut_short']}")


def full_disk_is_counted(poised, config, tmp):
    """A recording onto a full file system: counted and reported, the loop runs on; what was
    written replays."""
    mnt = os.path.join(tmp, "small")
    os.mkdir(mnt)
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", mnt],
                             capture_output=True).returncode == 0
    targets = [os.path.join(mnt, "full.rec")] if mounted else []
    targets.append("/dev/full")  # every write: ENOSPC
    try:
        for rec in targets:
            out = os.path.join(tmp, "full.json")
            p = run(poised, "--config", config, "--driver", "sim", "--deterministic",
                    "--no-telemetry", "--duration", "2", "--record", rec, "--report", out,
                    expect=1)
            check("No space left on device" in p.stderr, p.stderr)
            with open(out) as f:
                r = json.load(f)
            check(r["cycles"] == 2000, f"the loop stopped at {r['cycles']}")
            check(r["record"]["write_errors"] >= 1 and r["record"]["records_lost"] > 0,
                  f"record {r['record']}")
            check(r["record"]["written"] + r["record"]["records_lost"] == 2000,
                  f"record {r['record']}")
            if rec != "/dev/full":
                _, n = last_record_t_ns(rec)
                check(n == r["record"]["written"] and n > 0, f"{n} on disk, {r['record']}")
                check(os.path.getsize(rec) == HEADER_BYTES + n * record_bytes(rec),
                      "not cut to whole records")
                out2 = os.path.join(tmp, "fr.json")
                run(poised, "--config", config, "--driver", "replay", "--input", rec,
                    "--no-telemetry", "--report", out2)
                with open(out2) as f:
                    b = json.load(f)
                check(b["replay"]["cycles"] == n and b["replay"]["output_mismatches"] == 0,
                      f"replay {b['replay']}")
    finally:
        if mounted:
            subprocess.run(["umount", mnt])


def faults_are_detected_and_survived(poised, config, tmp):
    """Sensor faults while standing: each detected within its max_age plus two cycles, safe
    mode left after it ends, no fall, exit 0."""
    specs = ["imu:stale@1.5+0.3", "imu:nan@2.5+0.3", "imu:stuck@3.5+0.3",
             "current_board:stale@4.5+0.3", "current_board:nan@5.5+0.3",
             "current_board:stuck@6.5+0.3", "current_board:dead@7.5+0.3",
             "current_board:noise@8.5+0.3,sigma_A=0.06"]
    args = ["--duration", "10"]
    for s in specs:
        args += ["--fault", s]
    r = report(poised, config, tmp, *args)
    check(len(r["faults"]) == len(specs), f"faults {r['faults']}")
    check(r["fallen"] is False, "the robot fell")
    check(r["limiter"]["non_finite"] == 0, f"limiter {r['limiter']}")
    for f in r["faults"]:
        check(f["detected"] and f["detected_after_ms"] <= 50 + 2, f"late: {f}")
        check(f["safe_mode_left"] and f["recovery_ms"] is not None, f"not recovered: {f}")
        check(f["safe_mode_reasons"], f"no safe-mode reason: {f}")
        check(not f["fell"], f"fell: {f}")
    # A limp hip servo: its current falls to idle while the other hip's rises.
    r = report(poised, config, tmp, "--duration", "3.5", "--fault", "servo:LH:limp@2")
    f = r["faults"][0]
    check(f["detected"] and "servo_limp" in f["safe_mode_reasons"], f"limp: {f}")
    # An overrun of 30 ms is counted by the loop.
    r = report(poised, config, tmp, "--duration", "3", "--fault", "loop:overrun@2+0.03")
    f = r["faults"][0]
    check(f["overran"] and r["overruns"] >= 1, f"overrun: {f} {r['overruns']}")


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
        (["--config", config, "--fault", "gps:nan@1"], "gps"),
        (["--config", config, "--fault", "imu:limp@1"], "imu cannot be 'limp'"),
        (["--config", config, "--fault", "servo:XX:limp@1"], "unknown joint 'XX'"),
        (["--config", config, "--fault", "imu:noise@1+0.1"], "sigma"),
        # the current board's burst in its ADC counts, the old spelling: amps now
        (["--config", config, "--fault", "current_board:noise@1+0.1,sigma=20"],
         "the current board's noise is in amps: sigma_A=X"),
        (["--config", config, "--fault", "imu:noise@1+0.1,sigma_A=0.1"], "sigma_A= is the current board's"),
        (["--config", config, "--fault", "loop:overrun@1"], "+DUR"),
        (["--config", config, "--fault", "imu:nan@-1"], "negative"),
        (["--config", config, "--duration", "1", "--fault", "imu:nan@2"], "--fault"),
        (["--config", config, "--driver", "replay", "--input", config, "--fault", "imu:nan@1"],
         "--fault"),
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
    # A part configured for another robot description than poised's robot: is refused (file,
    # field, reason), not run on a second robot: here the policy's, a copy of the robot YAML.
    cfg_dir = os.path.dirname(os.path.abspath(config))
    with open(robot) as f:
        other = f.read().replace("urdf: tigerbot.urdf",
                                 f"urdf: {cfg_dir}/robots/tigerbot/tigerbot.urdf")
    other_robot = os.path.join(tmp, "other_robot.yaml")
    with open(other_robot, "w") as f:
        f.write(other)
    with open(os.path.join(cfg_dir, "policy/poise.yaml")) as f:
        policy = f.read().replace("robot: ../robots/tigerbot/tigerbot.yaml",
                                  f"robot: {other_robot}")
    policy = policy.replace("pose_table: pose_table.yaml",
                            f"pose_table: {cfg_dir}/policy/pose_table.yaml")
    policy_yaml = os.path.join(tmp, "policy.yaml")
    with open(policy_yaml, "w") as f:
        f.write(policy)
    two_robots = os.path.join(tmp, "two_robots.yaml")
    with open(two_robots, "w") as f:
        f.write(f"robot: {robot}\nsim: {cfg_dir}/sim/tigerbot_sim.yaml\n"
                f"estimator: {cfg_dir}/estimators/tigerbot_estimator.yaml\n"
                f"policy: {policy_yaml}\ncontroller: passive\n")
    p = run(poised, "--config", two_robots, "--driver", "sim", "--cycles", "10", "--no-telemetry",
            expect=2)
    check("policy.yaml: robot: " in p.stderr and "other_robot.yaml" in p.stderr, p.stderr)
    # The noise bound's old name (in one board's counts) and a bound that is not a current; a
    # share of the leg's standing load that is no share.
    for key, needle in (("current_noise_counts: 16", "renamed current_noise_A"),
                        ("current_noise_A: -1", "must be in"),
                        ("current_noise_A: lots", "current_noise_A"),
                        ("current_noise_sigma_A: 0", "must be in"),
                        ("limp_leg_load_share: 0", "must be in"),
                        ("limp_leg_load_share: 1.5", "must be in"),
                        ("limp_partner_take: 0", "must be in")):
        with open(bad_yaml, "w") as f:
            f.write(f"robot: {robot}\nhealth:\n  {key}\n")
        p = run(poised, "--config", bad_yaml, expect=2)
        field = "health." + key.split(":")[0]
        check("bad.yaml" in p.stderr and field in p.stderr and needle in p.stderr,
              f"{key}: {p.stderr}")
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


def shipped_config_copy(config, tmp, telemetry_yaml, rt_edit=None):
    """config with absolute paths, its telemetry section telemetry_yaml, and each rt field in
    rt_edit set to its value."""
    import re
    cfg_dir = os.path.dirname(os.path.abspath(config))
    lines = []
    with open(config) as f:
        for line in f:
            m = re.match(r"^(robot|sim|hw|estimator|policy|telemetry):\s*(\S+)(.*)$", line)
            if m:
                path = telemetry_yaml if m[1] == "telemetry" else os.path.join(cfg_dir, m[2])
                line = f"{m[1]}: {path}{m[3]}\n"
            for field, value in (rt_edit or {}).items():
                line = re.sub(rf"^(  {field}:)\s*\S+", rf"\g<1> {value}", line)
            lines.append(line)
    path = os.path.join(tmp, "poised.yaml")
    with open(path, "w") as f:
        f.writelines(lines)
    return path


def telemetry_thread_runs_at_its_priority(poised, config, tmp):
    """The configuration's rt.telemetry_priority: poised's telemetry thread runs on SCHED_FIFO
    at it, as the kernel sees it while poised runs, and the report says so; one not below the
    loop's priority is refused with exit 2, naming the field."""
    import re
    with open(config) as f:
        text = f.read()
    loop = int(re.search(r"(?m)^  priority:\s*(\d+)", text)[1])
    want = int(re.search(r"(?m)^  telemetry_priority:\s*(\d+)", text)[1])
    check(0 < want < loop, f"shipped telemetry_priority {want}, loop {loop}")
    tel = os.path.join(tmp, "telemetry.yaml")
    with open(tel, "w") as f:
        f.write("telemetry:\n  enabled: false\n")  # the thread drains; no DDS on the machine
    cfg = shipped_config_copy(config, tmp, tel)
    out = os.path.join(tmp, "r.json")
    proc = subprocess.Popen([poised, "--config", cfg, "--driver", "sim", "--duration", "4",
                             "--report", out], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    seen = None
    deadline = time.monotonic() + 60
    while seen is None and proc.poll() is None and time.monotonic() < deadline:
        task_dir = f"/proc/{proc.pid}/task"
        try:
            for tid in os.listdir(task_dir):
                with open(f"{task_dir}/{tid}/comm") as f:
                    if f.read().strip() == "poise-telemetry":
                        seen = (os.sched_getscheduler(int(tid)),
                                os.sched_getparam(int(tid)).sched_priority)
        except OSError:
            pass  # a thread came or went while listed
        time.sleep(0.05)
    _, err = proc.communicate(timeout=120)
    check(proc.returncode == 0, f"exit {proc.returncode}: {err}")
    check(seen is not None, "no thread named poise-telemetry while poised ran")
    with open(out) as f:
        t = json.load(f)["telemetry"]
    if t["thread_policy"] == "SCHED_FIFO":
        check(seen == (os.SCHED_FIFO, want), f"the kernel has {seen}, wanted FIFO {want}")
        check(t["thread_priority"] == want, f"report {t}")
    else:  # no privilege: said, and the thread on the normal scheduler
        check(f"telemetry thread: SCHED_FIFO priority {want} refused" in err, err)
        check(seen[0] == os.SCHED_OTHER, f"the kernel has {seen}")
    print(f"telemetry thread: {t['thread_policy']} {t['thread_priority']}, kernel {seen}")
    bad = shipped_config_copy(config, tmp, tel, {"telemetry_priority": loop})
    p = run(poised, "--config", bad, "--driver", "sim", "--cycles", "1", expect=2)
    check("telemetry_priority" in p.stderr and "poised.yaml" in p.stderr, p.stderr)


def main():
    name, poised, config = sys.argv[1:4]
    with tempfile.TemporaryDirectory() as tmp:
        globals()[name](poised, config, tmp)
    print(f"{name}: passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
