#!/usr/bin/env bash
# Builds poise and runs its main job once: poised against the simulated TigerBot, 5 s of
# deterministic lockstep simulation with a medium chest push at 1 s, then the report.
# Run scripts/setup.sh first.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/bin/poised --config config/tigerbot.yaml --driver sim --deterministic --duration 5 \
  --push R1:medium@1.0 --no-telemetry --report build/demo-report.json
python3 - build/demo-report.json <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print(f"poised: {r['cycles']} cycles at {r['rate_hz']:g} Hz in {r['wall_s']:.2f} s wall "
      f"({r['cycles'] / r['rate_hz'] / r['wall_s']:.0f}x real time)")
for p in r.get("pushes", []):
    print(f"  push   {p['region']} from {p['direction']} at {p['t_s']:.3f} s, "
          f"{p['magnitude_Nm']:.2f} N·m peak")
for e in r["events"]:
    lat = f", detected after {e['detect_latency_ms']:.1f} ms" if "detect_latency_ms" in e else ""
    gone = " (withdrawn: not a push)" if e.get("withdrawn") or e.get("foot_slip") else ""
    print(f"  event  {e['region']} {e['class']} {e['direction']} at {e['t_s']:.3f} s, "
          f"{e['magnitude_Nm']:.2f} N·m{lat}{gone}")
print(f"  fallen {r['fallen']}, max tilt {r['max_tilt_deg']:.1f} deg, "
      f"safe-mode entries {r['safe_mode_entries']}")
print(f"  compute p99 {r['compute_us']['p99']} us, heap allocations in loop "
      f"{r['heap_allocations_in_loop']}")
print(f"full report: {sys.argv[1]}")
PY
