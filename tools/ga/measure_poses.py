#!/usr/bin/env python3
"""The poses goal, measured: does the default optimiser reach the thesis GA's final objective in
at most a third of the thesis GA's simulator evaluations? For each seed, runs the thesis GA for
--thesis-evals evaluations and each CMA-ES variant for a third of that on one cell of
tools/ga/poses.yaml, then prints per seed the thesis GA's final best, each variant's best at
the third and the evaluations it needed to reach the thesis GA's final best (or "-").

  tools/ga/measure_poses.py build --cell chest_front_hard --seeds 1 2 3 --thesis-evals 1500 \\
      --variant "cmaes l10:--cmaes-population 10" --out-dir /tmp/poses_measure

Runs already in --out-dir (their JSON exists) are not repeated. CPU seconds per run are measured
with getrusage; evaluations per second are the run's evaluations over its CPU and wall time.
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import time


def run(cmd, json_path):
    if os.path.exists(json_path):
        return None
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    with open(json_path + ".cpu", "w") as f:
        json.dump({"cpu_s": cpu, "wall_s": wall}, f)
    return cpu


def trace(json_path):
    with open(json_path) as f:
        return json.load(f)["cells"][0]["best_so_far"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--config", default=os.path.join(os.path.dirname(__file__), "poses.yaml"))
    ap.add_argument("--cell", required=True)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--thesis-evals", type=int, default=1500)
    ap.add_argument("--threads", default="2")
    ap.add_argument("--variant", action="append", default=[],
                    help="'label:extra flags' for --algo cmaes (default: the config's cmaes)")
    ap.add_argument("--out-dir", required=True)
    a = ap.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    exe = os.path.join(a.build, "bin", "poise-ga")
    variants = [v.split(":", 1) for v in a.variant] or [["cmaes", ""]]
    third = a.thesis_evals // 3
    base = [exe, "poses", "--config", a.config, "--cells", a.cell, "--no-progress",
            "--threads", a.threads]
    rows = []
    for seed in a.seeds:
        runs = [("thesis", ["--algo", "thesis"], a.thesis_evals)]
        runs += [(label, ["--algo", "cmaes"] + flags.split(), third) for label, flags in variants]
        row = {"seed": seed}
        for label, flags, evals in runs:
            stem = os.path.join(a.out_dir, f"{a.cell}_{label.replace(' ', '_')}_s{seed}")
            run(base + flags + ["--evals", str(evals), "--seed", str(seed), "--out",
                                stem + ".yaml", "--json", stem + ".json"], stem + ".json")
            with open(stem + ".json.cpu") as f:
                cost = json.load(f)
            row[label] = {"trace": trace(stem + ".json"), "evals": evals, **cost}
        rows.append(row)

    labels = [label for label, _ in variants]
    print(f"cell {a.cell}; thesis GA {a.thesis_evals} evaluations, CMA-ES variants {third}")
    print("| seed | thesis GA best at " + f"{third} / {a.thesis_evals} | " +
          " | ".join(f"{l}: best at {third} / evals to reach the thesis GA's final" for l in labels)
          + " |")
    print("|---" * (2 + len(labels)) + "|")
    met = {l: 0 for l in labels}
    for row in rows:
        t = row["thesis"]["trace"]
        final = t[-1]
        cells = [f"{row['seed']}", f"{t[third - 1]:.4g} / {final:.4g}"]
        for l in labels:
            v = row[l]["trace"]
            reach = next((i + 1 for i, f in enumerate(v) if f <= final), None)
            met[l] += reach is not None
            cells.append(f"{v[-1]:.4g} / {reach if reach else '-'}")
        print("| " + " | ".join(cells) + " |")
    for l in labels:
        print(f"{l}: reached the thesis GA's final best within {third} evaluations in "
              f"{met[l]} of {len(rows)} seeds")
    evals = sum(r[k]["evals"] + 2 for r in rows for k in ["thesis"] + labels)  # +2 final sims
    cpu = sum(r[k]["cpu_s"] for r in rows for k in ["thesis"] + labels)
    wall = sum(r[k]["wall_s"] for r in rows for k in ["thesis"] + labels)
    print(f"{evals} simulated pushes in {cpu:.0f} s CPU ({evals / cpu:.1f} /CPU-s), "
          f"{wall:.0f} s wall ({evals / wall:.1f} /s)")


if __name__ == "__main__":
    sys.exit(main())
