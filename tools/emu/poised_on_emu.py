#!/usr/bin/env python3
"""`poised --driver hw` against `poise-emu` (the simulated TigerBot over pseudo-terminals):
runs both, prints JSON with poised's link report, its link-health lines, the emulator's
garbled-frame count and poised's resident and locked memory (VmRSS, VmLck, VmHWM of
/proc/PID/status, sampled while the loop runs).

    python3 tools/emu/poised_on_emu.py --build build [--seconds 3] [--garble 0.1]
        [--driver hw|sim] [--check]

--driver sim runs poised against its simulator instead (no emulator) for the memory figures.
--check exits 1 unless the link is visible: frames counted, garbled frames rejected (each
counted under its cause, no more than the emulator garbled), SSC-32 read-backs answered
with no mismatch, link health printed at start and on a change. Used by ctest.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PATH_KEYS = ("robot", "sim", "hw", "estimator", "policy", "telemetry")


def write_configs(tmp, link_dir):
    """poised's configuration with absolute paths and hw: pointing at the emulator's links."""
    hw_src = os.path.join(ROOT, "config/hw/tigerbot_emu_hw.yaml")
    hw = open(hw_src).read().replace("/tmp/poise-emu/", link_dir + "/")
    hw_path = os.path.join(tmp, "hw.yaml")
    open(hw_path, "w").write(hw)
    out = []
    for line in open(os.path.join(ROOT, "config/tigerbot.yaml")):
        m = re.match(r"^(\w+): (\S+)(.*)$", line)
        if m and m.group(1) in PATH_KEYS:
            path = hw_path if m.group(1) == "hw" else os.path.join(ROOT, "config", m.group(2))
            line = f"{m.group(1)}: {path}{m.group(3)}\n"
        out.append(line)
    cfg = os.path.join(tmp, "poised.yaml")
    open(cfg, "w").write("".join(out))
    return cfg


def memory_kB(pid):
    """VmRSS, VmLck, VmHWM of a process, in kB (None once it is gone)."""
    try:
        text = open(f"/proc/{pid}/status").read()
    except OSError:
        return None
    out = {}
    for k in ("VmRSS", "VmLck", "VmHWM"):
        m = re.search(rf"^{k}:\s+(\d+) kB", text, re.M)
        if not m:  # a zombie has no memory lines
            return None
        out[k] = int(m.group(1))
    return out


def run(a):
    with tempfile.TemporaryDirectory(prefix="poise_on_emu_") as tmp:
        link_dir = os.path.join(tmp, "links")
        cfg = write_configs(tmp, link_dir)
        emu = None
        if a.driver == "hw":
            emu_cmd = [os.path.join(a.build, "bin/poise-emu"), "--config",
                       os.path.join(ROOT, "config/tigerbot.yaml"), "--link-dir", link_dir,
                       "--duration", str(a.seconds + 5), "--garble", str(a.garble)]
            emu = subprocess.Popen(emu_cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                   text=True)
            for line in emu.stdout:
                if line.strip() == "ready":
                    break
        report = os.path.join(tmp, "report.json")
        cmd = [os.path.join(a.build, "bin/poised"), "--config", cfg, "--driver", a.driver,
               "--duration", str(a.seconds), "--report", report]
        if a.no_telemetry:
            cmd.append("--no-telemetry")
        poised = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        peak = None
        while poised.poll() is None:
            time.sleep(0.2)
            m = memory_kB(poised.pid)
            if m and (peak is None or m["VmRSS"] > peak["VmRSS"]):
                peak = m
        _, err = poised.communicate()
        emu_err = ""
        if emu:
            emu.terminate()
            _, emu_err = emu.communicate()
        if poised.returncode != 0:
            raise RuntimeError(f"poised exited {poised.returncode}: {err[-800:]}")
        r = json.load(open(report))
        g = re.search(r"garbled (\d+) of (\d+) board frames", emu_err)
        return {"driver": a.driver, "seconds": a.seconds, "garble": a.garble,
                "memory_kB": peak, "mlocked": r.get("rt", {}).get("mlocked"),
                "emu_garbled": int(g.group(1)) if g else 0,
                "emu_frames": int(g.group(2)) if g else None,
                "health_lines": [l for l in err.splitlines() if l.startswith("poised: link:")],
                "link": r.get("link")}


def check(out):
    """The link made visible, or the reasons it is not."""
    bad = []
    link = out["link"] or {}
    b = link.get("current_board", {})
    causes = ("crc_errors", "bad_header", "truncated", "out_of_range", "channel_mismatch",
              "bad_digit", "overlong")
    if b.get("frames", 0) < 100:
        bad.append(f"current_board.frames = {b.get('frames')}: the board's frames are not counted")
    if out["garble"] > 0:
        if not 0 < b.get("rejected", 0) <= out["emu_garbled"]:
            bad.append(f"rejected {b.get('rejected')} of {out['emu_garbled']} garbled frames")
        if sum(b.get(c, 0) for c in causes) != b.get("rejected"):
            bad.append("rejected frames are not the sum of their causes")
    s = link.get("ssc32", {})
    if s.get("replies_ok", 0) < 1 or s.get("readback_mismatches", 1) != 0:
        bad.append(f"ssc32 read-backs: {s}")
    lines = out["health_lines"]
    if not lines:
        bad.append("no link-health line")
    elif out["garble"] > 0 and not any("rejecting" in l for l in lines):
        bad.append("no link-health line says the board's frames are being rejected")
    for k in ("samples", "current_board.serial", "ssc32.serial"):
        if k not in link:
            bad.append(f"the report's link has no {k}")
    return bad


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--garble", type=float, default=0.0)
    ap.add_argument("--driver", choices=("hw", "sim"), default="hw")
    ap.add_argument("--no-telemetry", action="store_true")
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    out = run(a)
    json.dump(out, sys.stdout, indent=1)
    print()
    if a.check:
        bad = check(out)
        for b in bad:
            print("poised_on_emu: " + b, file=sys.stderr)
        sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
