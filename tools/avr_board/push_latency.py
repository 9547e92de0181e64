#!/usr/bin/env python3
"""End-to-end push detection through the hardware drivers: `poised --driver hw` against
`poise-emu`, once with the board's protocol-code emulator and once with the firmware image in
simavr (`--firmware`). Each trial starts poise-emu with a scheduled push, runs poised on its
pseudo-terminals, and matches poised's first push event after the push's start (both on
CLOCK_MONOTONIC: poise-emu prints the start, poised's events carry loop time). Prints JSON.

    python3 tools/avr_board/push_latency.py --build build [--trials 3] [--push R1:medium@4]
        [--emu-fifo PRIO]

--emu-fifo runs poise-emu under SCHED_FIFO (chrt), below poised's own priority: the emulator
stands for hardware, which does not wait for a busy host's scheduler, so its lag behind the
wall clock (reported per run as board_lag_ms for the image) stays out of the latency.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools/emu"))
from poised_on_emu import write_configs  # noqa: E402  poised's configuration on the emulator's links


def trial(build, spec, push_t, firmware, seed, fifo):
    with tempfile.TemporaryDirectory(prefix="poise_push_") as tmp:
        link_dir = os.path.join(tmp, "links")
        cfg = write_configs(tmp, link_dir)
        emu_cmd = [os.path.join(build, "bin/poise-emu"), "--config",
                   os.path.join(ROOT, "config/tigerbot.yaml"), "--link-dir", link_dir,
                   "--duration", str(push_t + 4), "--push", spec, "--seed", str(seed)]
        if firmware:
            emu_cmd += ["--firmware", os.path.join(build, "firmware/poise-current-board.elf")]
        if fifo:
            emu_cmd = ["chrt", "-f", str(fifo)] + emu_cmd
        emu = subprocess.Popen(emu_cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        for line in emu.stdout:
            if line.strip() == "ready":
                break
        report = os.path.join(tmp, "report.json")
        poised = subprocess.run(
            [os.path.join(build, "bin/poised"), "--config", cfg, "--driver", "hw", "--duration",
             str(push_t + 2.5), "--report", report, "--no-telemetry"],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        emu.terminate()
        _, emu_err = emu.communicate()
        if poised.returncode != 0:
            raise RuntimeError(f"poised exited {poised.returncode}: {poised.stderr[-500:]}")
        m = re.search(r"push \S+ at monotonic ([0-9.]+) s", emu_err)
        if not m:
            raise RuntimeError("poise-emu did not report the push start: " + emu_err[-500:])
        t_push = float(m.group(1))
        r = json.load(open(report))
        after = [e for e in r["events"] if e["t_s"] >= t_push - 0.05]
        fw = re.search(r"worst real-time lag ([0-9.]+) ms", emu_err)
        res = {"seed": seed, "detected": bool(after),
               "board_lag_ms": float(fw.group(1)) if fw else None}
        if after:
            e = after[0]
            res.update({"latency_ms": round((e["t_s"] - t_push) * 1e3, 2), "region": e["region"],
                        "class": e["class"], "direction": e["direction"],
                        "magnitude_Nm": round(e["magnitude_Nm"], 3)})
        return res


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--trials", type=int, default=3)
    ap.add_argument("--push", default="R1:medium@4")
    ap.add_argument("--emu-fifo", type=int, default=0, help="SCHED_FIFO priority for poise-emu")
    a = ap.parse_args()
    push_t = float(a.push.split("@")[1])
    out = {"push": a.push, "trials": a.trials, "emu_fifo": a.emu_fifo}
    for name, firmware in (("emu", False), ("firmware", True)):
        runs = [trial(a.build, a.push, push_t, firmware, seed, a.emu_fifo)
                for seed in range(1, a.trials + 1)]
        lat = [t["latency_ms"] for t in runs if t["detected"]]
        out[name] = {"runs": runs, "detected": len(lat),
                     "latency_p50_ms": statistics.median(lat) if lat else None}
    if out["emu"]["latency_p50_ms"] is not None and out["firmware"]["latency_p50_ms"] is not None:
        out["firmware_minus_emu_p50_ms"] = round(
            out["firmware"]["latency_p50_ms"] - out["emu"]["latency_p50_ms"], 2)
    json.dump(out, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
