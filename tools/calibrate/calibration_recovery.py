#!/usr/bin/env python3
"""How well poise-calibrate recovers a simulated robot built differently from its description.

  calibration_recovery.py --build build [--seeds 1 2 3] [--json OUT]

For each seed: the shipped sim YAML with an as_built section (per-channel K, idle current and
amplifier offset, the IMU board's mounting; the same perturbation as the ctest
PoiseCalibrate.recovers_the_simulated_robots_K_offsets_and_imu_mounting_within_5_percent),
then poise-calibrate --driver sim, then the written file against the truth: relative error of
each perturbed K and offset, the absolute error of each idle current, the mounting's angular
error relative to the mounting's own angle. Prints JSON; exit 1 if a run failed.
"""

import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# channel: (offset_V, K or None, idle_A or None)
AS_BUILT = {0: (0.030, None, None), 2: (0.020, 0.62, 0.012), 3: (0.045, 0.78, None),
            4: (0.015, None, None), 7: (0.010, 0.74, 0.002), 9: (0.025, 0.65, None)}
MOUNT_RPY = (0.14, -0.10, 0.26)
COUNTS_PER_V = 1024 / 5.0


def rot(rpy):
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def angle_between(a, b):
    tr = sum(a[i][k] * b[i][k] for i in range(3) for k in range(3))  # trace(a bᵀ)
    return math.acos(max(-1.0, min(1.0, 0.5 * (tr - 1.0))))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--json")
    ap.add_argument("--no-joint-angles", action="store_true",
                    help="as with the SSC-32: the driver's angles ignored, the servos' sag fitted")
    a = ap.parse_args()
    tool = os.path.join(a.build, "bin", "poise-calibrate")
    robot = os.path.join(ROOT, "config", "robots", "tigerbot", "tigerbot.yaml")
    with open(os.path.join(ROOT, "config", "sim", "tigerbot_sim.yaml")) as f:
        sim = f.read()
    sim = sim.replace("robot: ../robots/tigerbot/tigerbot.yaml", f"robot: {robot}")
    sim = sim.replace("settle_s: 12.0", "settle_s: 0.5")
    lines = ["as_built:", f"  imu_mount_rpy_rad: [{MOUNT_RPY[0]}, {MOUNT_RPY[1]}, {MOUNT_RPY[2]}]",
             "  current_channels:"]
    for c, (off, k, idle) in AS_BUILT.items():
        e = f"    - {{channel: {c}, offset_V: {off}"
        e += f", torque_constant_Nm_per_A: {k}" if k else ""
        e += f", idle_A: {idle}" if idle is not None else ""
        lines.append(e + "}")
    runs = []
    with tempfile.TemporaryDirectory(prefix="poise_calib_") as tmp:
        for seed in a.seeds:
            path = os.path.join(tmp, f"sim_{seed}.yaml")
            with open(path, "w") as f:
                f.write(re.sub(r"^seed: \d+", f"seed: {seed}", sim, flags=re.M) + "\n" + "\n".join(lines) + "\n")
            report = os.path.join(tmp, f"report_{seed}.json")
            p = subprocess.run([tool, "--config", os.path.join(ROOT, "config", "tigerbot.yaml"),
                                "--driver", "sim", "--sim-config", path, "--out",
                                os.path.join(tmp, f"cal_{seed}.yaml"), "--report", report]
                               + (["--no-joint-angles"] if a.no_joint_angles else []),
                               capture_output=True, text=True)
            if p.returncode != 0:
                print(p.stderr, file=sys.stderr)
                return 1
            with open(report) as f:
                r = json.load(f)
            ch = {c["channel"]: c for c in r["current_channels"]}
            k_err = [abs(ch[c]["torque_constant_Nm_per_A"] - k) / k for c, (_, k, _) in AS_BUILT.items() if k]
            off_err = [abs(ch[c]["offset_counts"] - off * COUNTS_PER_V) / (off * COUNTS_PER_V)
                       for c, (off, _, _) in AS_BUILT.items()]
            idle_err = [abs(ch[c]["idle_A"] - idle) for c, (_, _, idle) in AS_BUILT.items() if idle is not None]
            nominal_k_err = [abs(c["torque_constant_Nm_per_A"] - 0.69) / 0.69 for c in r["current_channels"]
                             if c["fitted"] and c["channel"] not in AS_BUILT]
            mount = rot(r["imu"]["mount_rpy_rad"])
            truth = rot(MOUNT_RPY)
            mount_err = angle_between(mount, truth) / angle_between(truth, rot((0, 0, 0)))
            runs.append({"seed": seed, "k_rel_err_max": max(k_err), "offset_rel_err_max": max(off_err),
                         "idle_abs_err_max_A": max(idle_err), "nominal_k_rel_err_max": max(nominal_k_err),
                         "mount_rel_err": mount_err,
                         "k_rel_se_max": max(c.get("k_rel_se", 0) for c in r["current_channels"] if c["fitted"]),
                         "signs_checked": sum(1 for s in r["servo_signs"] if s["checked"]),
                         "servo_compliance_rad_per_Nm": r["servo_compliance_rad_per_Nm"]})
    out = {"runs": runs, "joint_angles": "commanded" if a.no_joint_angles else "measured",
           "command": "python3 tools/calibrate/calibration_recovery.py --seeds " +
           " ".join(map(str, a.seeds)) + (" --no-joint-angles" if a.no_joint_angles else "")}
    print(json.dumps(out, indent=1))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
