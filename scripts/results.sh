#!/usr/bin/env bash
# Regenerates docs/results.md: runs every benchmark and campaign behind poise's measured figures
# on this machine and writes their tables, each with the machine, the load and the commit.
#
# usage: scripts/results.sh [--size default|small] [--build DIR] [--out FILE] [--work DIR]
#                           [--only NAME,...] [--list]
#
#   --size default  the sizes docs/results.md states (goal: at most 30 min on the 2-core machine)
#   --size small    every step at a token size, to check the script itself;
#                   the page then says so at the top
#   --build DIR     a Release build directory (default build/); the needed targets are built
#   --out FILE      the page to write (default docs/results.md)
#   --work DIR      keep every raw output there (default: a temporary directory, removed)
#   --only NAMES    run only these steps (comma-separated, see --list), to check a step; the
#                   page lists the others as not measured
#   --list          print the steps' names and exit
#
# Needs root for SCHED_FIFO (cyclictest, poise-timing, the ring benchmark); without it those
# steps run on the normal scheduler and the page says so. Exit 0 when every step ran, 1 when a
# step failed (the page is still written, with the failure in place of the figure), 2 on a bad
# argument.
#
# Adding a figure: one `step NAME "TITLE" -- COMMAND...` line below (its output to
# "$WORK/NAME.log" or a file in $WORK; sizes beside the others), and one section in the page
# part at the end that reads that output and calls stamp("NAME"). A single-threaded step may
# run beside the next ones (step_beside ... wait_beside). The page's run-time table lists
# every step by itself; keep a step's size to what its figure's confidence needs, and say the
# count beside the figure.
set -uo pipefail

usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; }

SIZE=default
BUILD=build
OUT=docs/results.md
WORK=
ONLY=
LIST=0
while [ $# -gt 0 ]; do
  case "$1" in
    --size) SIZE="${2:-}"; shift 2 ;;
    --build) BUILD="${2:-}"; shift 2 ;;
    --out) OUT="${2:-}"; shift 2 ;;
    --work) WORK="${2:-}"; shift 2 ;;
    --only) ONLY="${2:-}"; shift 2 ;;
    --list) LIST=1; shift ;;
    --help|-h) usage; exit 0 ;;
    *) echo "results.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case "$SIZE" in default|small) ;; *) echo "results.sh: --size: '$SIZE' is not default or small" >&2; exit 2 ;; esac

ROOT="$(cd "$(dirname "$0")/.." && pwd)"
cd "$ROOT"
if [ "$LIST" = 1 ]; then
  sed -n 's/^ *step\(_beside\)\{0,1\} \([a-z0-9_]*\) .*/\2/p' "$0" | awk '!seen[$0]++'
  exit 0
fi
case "$BUILD" in /*) ;; *) BUILD="$ROOT/$BUILD" ;; esac
case "$OUT" in /*) ;; *) OUT="$ROOT/$OUT" ;; esac
if [ -z "$WORK" ]; then
  WORK="$(mktemp -d /tmp/poise-results.XXXXXX)"
  trap 'rm -rf "$WORK"' EXIT
fi
mkdir -p "$WORK"
BIN="$BUILD/bin"
THREADS=2   # the machine's cores: every multi-threaded step uses both

# Sizes. default: what the page's figures are; small: a smoke test of this script.
if [ "$SIZE" = default ]; then
  TIMING_S=15; TIMING_ROUNDS=2; BENCH_MIN_TIME=0.2; RING_REPS=3
  EST_TRIALS=100; EST_QUIET=2; FAST_TRIALS=60; FAST_QUIET=1; BOUND_TRIALS=40
  SWEEP_IT=5; LOW_TRIALS=40; GA_REPEAT=5; GA_POSE_SEEDS="3"; GA_POSE_THESIS=450
  TEL_S=20; STANCE_ARGS=""; R1_EVALS=200; FUZZ_S=10; AVR_S=10; AVR_TRIALS=3
  CAL_SEEDS="1 2 3"; REC_TRIALS=60; REC_EVAL=60; QUIET_TRIALS=13
  FAULT_SEEDS=3; SOAK_MIN=1
else
  TIMING_S=3; TIMING_ROUNDS=1; BENCH_MIN_TIME=0.01; RING_REPS=1
  EST_TRIALS=20; EST_QUIET=1; FAST_TRIALS=20; FAST_QUIET=1; BOUND_TRIALS=10
  SWEEP_IT=2; LOW_TRIALS=10; GA_REPEAT=2; GA_POSE_SEEDS="1"; GA_POSE_THESIS=150
  TEL_S=5; STANCE_ARGS="--quick"; R1_EVALS=60; FUZZ_S=3; AVR_S=3; AVR_TRIALS=1
  CAL_SEEDS="1"; REC_TRIALS=10; REC_EVAL=10; QUIET_TRIALS=1
  FAULT_SEEDS=1; SOAK_MIN=0.34
fi

T0=$(date +%s)
COMMIT=$(git rev-parse --short=12 HEAD)
if [ -n "$(git status --porcelain --untracked-files=no)" ]; then COMMIT="$COMMIT (with local changes)"; fi
export COMMIT
STEPS="$WORK/steps.jsonl"
: > "$STEPS"
FAILED=0

# The CPU time (user + system) of this shell's finished children, in seconds, in CPU_NOW.
# (`times` runs in this shell: in a command substitution it would time the subshell.) Each shell
# writes a file of its own: a step run beside others runs in a subshell, and with one file the
# two shells would read each other's totals.
children_cpu() {
  local f="$WORK/.times.$BASHPID"  # named here: inside $(...) BASHPID is that subshell's
  times > "$f"
  CPU_NOW=$(tail -1 "$f" | python3 -c 'import re,sys
print(sum(float(m)*60+float(s) for m,s in re.findall(r"(\d+)m([\d.]+)s", sys.stdin.read())))')
}

# step NAME TITLE -- COMMAND...: runs COMMAND with stdout+stderr in $WORK/NAME.log, and records
# its wall time, its CPU time, the load average before and after, and its exit status. With
# --only, a step not named there is recorded as not run.
step() {
  local name="$1" title="$2"; shift 3
  local l0 l1 s0 s1 c0 c1 rc
  if [ -n "$ONLY" ] && [ "$name" != build ] && [[ ",$ONLY," != *",$name,"* ]]; then
    python3 -c 'import json,sys; print(json.dumps({"name":sys.argv[1],"title":sys.argv[2],
      "skipped":True}))' "$name" "$title" >> "$STEPS"
    STEP_CMD=
    return 0
  fi
  l0=$(cut -d' ' -f1-3 /proc/loadavg)
  s0=$(date +%s.%N)
  children_cpu; c0=$CPU_NOW
  echo "results.sh: $title ..." >&2
  "$@" > "$WORK/$name.log" 2>&1
  rc=$?
  s1=$(date +%s.%N)
  children_cpu; c1=$CPU_NOW
  l1=$(cut -d' ' -f1-3 /proc/loadavg)
  [ $rc -eq 0 ] || { FAILED=1; echo "results.sh: $title: exit $rc (see $WORK/$name.log)" >&2; }
  python3 -c 'import json,sys; print(json.dumps({"name":sys.argv[1],"title":sys.argv[2],
    "cmd":sys.argv[3],"rc":int(sys.argv[4]),"wall_s":float(sys.argv[6])-float(sys.argv[5]),
    "cpu_s":float(sys.argv[10])-float(sys.argv[9]),"start":float(sys.argv[5]),
    "end":float(sys.argv[6]),"load_before":sys.argv[7],"load_after":sys.argv[8]}))' \
    "$name" "$title" "${STEP_CMD:-$*}" "$rc" "$s0" "$s1" "$l0" "$l1" "$c0" "$c1" >> "$STEPS"
  STEP_CMD=
  return $rc
}

# step_beside NAME TITLE -- COMMAND...: a step in the background, beside the steps that follow
# up to `wait_beside`: for single-threaded steps, which leave a core to another. The page's
# run-time table says which steps ran together.
BESIDE=()
step_beside() {
  step "$@" &
  BESIDE+=($!)
  STEP_CMD=
}
wait_beside() {
  local p
  for p in "${BESIDE[@]}"; do wait "$p" || FAILED=1; done
  BESIDE=()
}

# --- build: once, every program a step runs ---------------------------------------------------
TARGETS="poised poise-bench poise-timing poise-model poise-campaign poise-stance poise-ga \
poise-monitor poise-telemetry-demo poise-export poise-calibrate poise-train poise-own-motion"
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release > "$WORK/configure.log" 2>&1 ||
    { echo "results.sh: cmake configure failed (see $WORK/configure.log)" >&2; exit 1; }
fi
if ! grep -q '^CMAKE_BUILD_TYPE:STRING=Release' "$BUILD/CMakeCache.txt"; then
  echo "results.sh: $BUILD is not a Release build" >&2; exit 2
fi
# The firmware image and the simavr tools exist only where gcc-avr and simavr are installed.
HAVE_TARGETS=$(cmake --build "$BUILD" --target help 2> /dev/null)
for t in poise-firmware poise-avr-timing poise-emu; do
  if grep -q "^\.\.\. $t\$" <<< "$HAVE_TARGETS"; then TARGETS="$TARGETS $t"; fi
done
# shellcheck disable=SC2086
step build "Release build of the measured programs" -- cmake --build "$BUILD" -j2 --target $TARGETS
[ -x "$BIN/poise-bench" ] || { echo "results.sh: the build failed (see $WORK/build.log)" >&2; exit 1; }
T_BUILT=$(date +%s)

# --- real time ---------------------------------------------------------------------------------
if command -v cyclictest > /dev/null; then
  step timing "poise-timing against cyclictest" -- python3 tools/timing/compare_cyclictest.py \
    --seconds "$TIMING_S" --rounds "$TIMING_ROUNDS" --bin "$BIN" --json "$WORK/timing.json"
fi
RING_CMD=("$BIN/poise-bench" --benchmark_filter=rings_paired --benchmark_repetitions="$RING_REPS"
  --benchmark_report_aggregates_only=true
  --benchmark_format=json --benchmark_out="$WORK/rings.json")
if chrt -f 50 true 2> /dev/null; then
  step rings "rings against a cached-index ring and boost::lockfree, SCHED_FIFO 50" -- \
    chrt -f 50 "${RING_CMD[@]}"
else
  step rings "rings against a cached-index ring and boost::lockfree (no SCHED_FIFO)" -- \
    "${RING_CMD[@]}"
fi

# --- every hot path ----------------------------------------------------------------------------
step bench "poise-bench, every benchmark" -- "$BIN/poise-bench" --benchmark_filter='-throughput|rings_paired' \
  --benchmark_min_time="$BENCH_MIN_TIME" --benchmark_format=json --benchmark_out="$WORK/bench.json"

# --- the robot model ---------------------------------------------------------------------------
step model "poise-model checks" -- "$BIN/poise-model" \
  --config config/robots/tigerbot/tigerbot.yaml --json "$WORK/model.json"

# --- estimation --------------------------------------------------------------------------------
step est "estimation campaign, thesis board, hold and poise" -- "$BIN/poise-campaign" \
  --config config/estimators/tigerbot_campaign.yaml --trials "$EST_TRIALS" \
  --quiet-trials "$EST_QUIET" --seed 2 --controllers hold,poise --threads "$THREADS" \
  --no-progress --json "$WORK/est.json"
# The own-motion prediction against the sim's servo effort during poise's answer (docs/estimation.md,
# "Own motion"): one large answer (chest) and one small (shin), a few seconds each.
# Quiet standing alone, at least 2 min per controller (the false-alarm goal's length).
step quiet "quiet standing, hold and poise" -- "$BIN/poise-campaign" \
  --config config/estimators/tigerbot_campaign.yaml --trials 0 --quiet-trials "$QUIET_TRIALS" \
  --seed 2 --controllers hold,poise --threads "$THREADS" --no-progress --json "$WORK/quiet.json"
step own_motion_r1 "own motion, poise's answer to a chest push" -- "$BIN/poise-own-motion" \
  --config config/estimators/tigerbot_campaign.yaml --push R1:4.5Nm@1.2 --json "$WORK/om_r1.json"
step own_motion_r5 "own motion, poise's answer to a shin push" -- "$BIN/poise-own-motion" \
  --config config/estimators/tigerbot_campaign.yaml --push R5:4Nm@1.2 --json "$WORK/om_r5.json"
step fast "estimation campaign, fast board, hold and poise" -- "$BIN/poise-campaign" \
  --config config/estimators/tigerbot_fastboard_campaign.yaml --trials "$FAST_TRIALS" \
  --quiet-trials "$FAST_QUIET" --seed 2 --controllers hold,poise --threads "$THREADS" \
  --no-progress --json "$WORK/fast.json"
# The bound's pushes: the first of the thesis board's (same seed), hold only (it does not answer
# the push, so the currents are the push's alone); its series are about 2 MB a trial.
step series "hold's supply currents of the same pushes, for the latency bound" -- \
  "$BIN/poise-campaign" --config config/estimators/tigerbot_campaign.yaml \
  --trials "$BOUND_TRIALS" --quiet-trials 0 --seed 2 --controllers hold --threads "$THREADS" \
  --series --no-progress --json "$WORK/series.json"
step_beside bound47 "latency bound, the thesis's board and faster RCs" -- python3 \
  tools/campaign/latency_bound.py "$WORK/series.json"
step bound16 "latency bound, 16 conversions averaged" -- python3 \
  tools/campaign/latency_bound.py "$WORK/series.json" --sigma 0.145 --taus 1,0
wait_beside

# --- policy ------------------------------------------------------------------------------------
step sweep "impulse sweep, R1, every controller" -- "$BIN/poise-campaign" \
  --config config/estimators/tigerbot_campaign.yaml --controllers poise,thesis,passive,ankle,hip \
  --regions R1 --sweep impulse --sweep-iterations "$SWEEP_IT" --threads "$THREADS" --no-progress \
  --json "$WORK/sweep.json"
step low "hard low pushes, poise and hold" -- "$BIN/poise-campaign" \
  --config config/policy/hard_low_pushes_campaign.yaml --trials "$LOW_TRIALS" --quiet-trials 0 \
  --seed 5 --regions R4,R5,R6,R7,R8 --magnitudes hard --controllers poise,hold \
  --threads "$THREADS" --no-progress \
  --json "$WORK/low.json"
# Capture steps (docs/policy.md, "Capture steps"): poise with its step switched on, every
# baseline and imu_step on the same sweep; the soft and medium pushes a step must not answer; one
# step drawn (a push the stance also holds, stepped early: recoverable_m 0).
STEP_TRIALS=40; [ "$SIZE" = small ] && STEP_TRIALS=6
sed 's/^  enabled: false /  enabled: true  /' config/policy/poise.yaml \
  > config/policy/.results_step.yaml
sed -e 's/^  enabled: false /  enabled: true  /' -e 's/^  recoverable_m: 0.03 /  recoverable_m: 0.0  /' \
  config/policy/poise.yaml > config/policy/.results_step_early.yaml
STEP_CMD="sed 's/^  enabled: false /  enabled: true  /' config/policy/poise.yaml > config/policy/poise_step.yaml
$BIN/poise-campaign --config config/estimators/tigerbot_campaign.yaml --policy config/policy/poise_step.yaml --controllers poise,passive,ankle,hip,thesis,imu_step --regions R1,R9,R10 --sweep impulse --sweep-iterations $SWEEP_IT --seed 2 --no-progress --json step_sweep.json"
step step_sweep "capture steps: impulse sweep, R1, R9, R10, poise with the step on" -- \
  "$BIN/poise-campaign" --config config/estimators/tigerbot_campaign.yaml \
  --policy config/policy/.results_step.yaml --controllers poise,passive,ankle,hip,thesis,imu_step \
  --regions R1,R9,R10 --sweep impulse --sweep-iterations "$SWEEP_IT" --seed 2 --threads "$THREADS" \
  --no-progress --json "$WORK/step_sweep.json"
STEP_CMD="$BIN/poise-campaign --config config/estimators/tigerbot_campaign.yaml --policy config/policy/poise_step.yaml --trials $STEP_TRIALS --quiet-trials 0 --magnitudes soft,medium --controllers poise,imu_step --seed 2 --no-progress --json step_softmed.json"
step step_softmed "capture steps: soft and medium pushes" -- "$BIN/poise-campaign" \
  --config config/estimators/tigerbot_campaign.yaml --policy config/policy/.results_step.yaml \
  --trials "$STEP_TRIALS" --quiet-trials 0 --magnitudes soft,medium --controllers poise,imu_step \
  --seed 2 --threads "$THREADS" --no-progress --json "$WORK/step_softmed.json"
STEP_CMD="sed -e 's/^  enabled: false /  enabled: true  /' -e 's/^  recoverable_m: 0.03 /  recoverable_m: 0.0  /' config/policy/poise.yaml > config/policy/poise_step_early.yaml
$BIN/poise-campaign --config config/estimators/tigerbot_campaign.yaml --policy config/policy/poise_step_early.yaml --controllers poise --step-figure docs/img --step-push R1:front:6 --step-frame-s 0.1 --seed 1"
step step_figure "capture steps: one step drawn" -- "$BIN/poise-campaign" \
  --config config/estimators/tigerbot_campaign.yaml --policy config/policy/.results_step_early.yaml \
  --controllers poise --step-figure "$WORK/step_figure" --step-push R1:front:6 --step-frame-s 0.1 \
  --seed 1
# The step's ceiling (docs/policy.md, "The ceiling"): the same step given the simulator's true
# state (--step-oracle), the landing held to the end (the catch alone); and on servos twice as
# strong and fast.
sed -E -e 's/^(  still_radps:) [^ ]+/\1 0.0/' -e 's/^(  settle_max_s:) [^ ]+/\1 10/' \
  config/policy/.results_step.yaml > config/policy/.results_step_hold.yaml
sed 's/^  servo_speed_radps: 9.5 /  servo_speed_radps: 19.0/' config/policy/.results_step_hold.yaml \
  > config/policy/.results_step_hold_2x.yaml
sed -e 's/^  stall_torque_Nm: 3.43/  stall_torque_Nm: 6.86/' \
  -e 's/^  noload_speed_radps: 9.5/  noload_speed_radps: 19.0/' config/sim/tigerbot_sim.yaml \
  > config/sim/.results_sim_2x.yaml
sed 's#^sim: ../sim/tigerbot_sim.yaml#sim: ../sim/.results_sim_2x.yaml#' \
  config/estimators/tigerbot_campaign.yaml > config/estimators/.results_campaign_2x.yaml
STEP_CMD="sed -E -e 's/^(  still_radps:) [^ ]+/\\1 0.0/' -e 's/^(  settle_max_s:) [^ ]+/\\1 10/' config/policy/poise_step.yaml > config/policy/poise_step_hold.yaml
$BIN/poise-campaign --config config/estimators/tigerbot_campaign.yaml --policy config/policy/poise_step_hold.yaml --controllers poise,passive --regions R1,R9,R10 --sweep impulse --sweep-iterations $SWEEP_IT --sweep-max-Nm 32 --seed 2 --step-oracle --no-progress --json step_ceiling.json"
step step_ceiling "capture steps: the ceiling, the true state, landing held" -- \
  "$BIN/poise-campaign" --config config/estimators/tigerbot_campaign.yaml \
  --policy config/policy/.results_step_hold.yaml --controllers poise,passive \
  --regions R1,R9,R10 --sweep impulse --sweep-iterations "$SWEEP_IT" --sweep-max-Nm 32 --seed 2 \
  --step-oracle --threads "$THREADS" --no-progress --json "$WORK/step_ceiling.json"
STEP_CMD="(the sim, campaign and policy files with twice the servos' torque and speed: docs/policy.md, \"The ceiling\")
$BIN/poise-campaign --config config/estimators/tigerbot_campaign_2x.yaml --policy config/policy/poise_step_hold_2x.yaml --controllers poise,passive --regions R1,R9,R10 --sweep impulse --sweep-iterations $SWEEP_IT --sweep-max-Nm 32 --seed 2 --step-oracle --no-progress --json step_ceiling_2x.json"
step step_ceiling_2x "capture steps: the ceiling on servos twice as strong and fast" -- \
  "$BIN/poise-campaign" --config config/estimators/.results_campaign_2x.yaml \
  --policy config/policy/.results_step_hold_2x.yaml --controllers poise,passive \
  --regions R1,R9,R10 --sweep impulse --sweep-iterations "$SWEEP_IT" --sweep-max-Nm 32 --seed 2 \
  --step-oracle --threads "$THREADS" --no-progress --json "$WORK/step_ceiling_2x.json"
rm -f config/policy/.results_step.yaml config/policy/.results_step_early.yaml \
  config/policy/.results_step_hold.yaml config/policy/.results_step_hold_2x.yaml \
  config/sim/.results_sim_2x.yaml config/estimators/.results_campaign_2x.yaml
demo() {
  "$BIN/poised" --config config/tigerbot.yaml --driver sim --deterministic --duration 5 \
    --push R1:medium@1.0 --controller "$1" --no-telemetry --report "$WORK/demo_$1.json"
}
STEP_CMD="$BIN/poised --config config/tigerbot.yaml --driver sim --deterministic --duration 5 --push R1:medium@1.0 --controller passive --no-telemetry --report demo_passive.json"
step_beside demo_passive "poised, chest push, passive" -- demo passive
STEP_CMD="$BIN/poised --config config/tigerbot.yaml --driver sim --deterministic --duration 5 --push R1:medium@1.0 --controller poise --no-telemetry --report demo_poise.json"
step demo_poise "poised, chest push, poise" -- demo poise
wait_beside

# --- what a pose answer can do: R1, symmetric poses, 20 ms delay ------------------------------
# tools/ga/r1_bound.yaml at its pushes (about 1.5x passive's), and a copy at about 2x.
r1_bound() {
  local cfg="$1" out="$2"
  "$BIN/poise-ga" poses --config "$cfg" --out "$out" --no-progress --evals "$R1_EVALS" \
    --threads "$THREADS"
}
sed -e "s|\.\./\.\./|$ROOT/|g" -e 's/R1:11Nm@/R1:15Nm@/' -e 's/R1:16.5Nm@/R1:22Nm@/' \
  tools/ga/r1_bound.yaml > "$WORK/r1_bound_2x.yaml"
STEP_CMD="$BIN/poise-ga poses --config tools/ga/r1_bound.yaml --out r1.yaml --no-progress --evals $R1_EVALS --threads $THREADS"
step r1 "pose bound, R1 about 1.5x passive" -- r1_bound tools/ga/r1_bound.yaml "$WORK/r1.yaml"
STEP_CMD="$BIN/poise-ga poses --config r1_bound_2x.yaml --out r1_2x.yaml --no-progress --evals $R1_EVALS --threads $THREADS   # r1_bound.yaml with the pushes at 15 and 22 N·m"
step r1_2x "pose bound, R1 about 2x passive" -- r1_bound "$WORK/r1_bound_2x.yaml" "$WORK/r1_2x.yaml"

# --- the pose optimiser; poise-stance beside it (both single-threaded) --------------------------
# shellcheck disable=SC2086
step_beside stance "poise-stance" -- "$BIN/poise-stance" --config config/policy/stance.yaml \
  --json "$WORK/stance.json" $STANCE_ARGS
STEP_CMD="python3 tools/ga/measure_table.py build --evals 5000 --repeat $GA_REPEAT --variant \"thesis 1 %/bit:--mutation 0.01\""
step ga_table "optimisers on the test functions" -- python3 tools/ga/measure_table.py "$BUILD" \
  --evals 5000 --repeat "$GA_REPEAT" --out "$WORK/ga_table" \
  --variant "thesis 1 %/bit:--mutation 0.01"
wait_beside
# --- fuzzing -----------------------------------------------------------------------------------
# Its own clang build (build-fuzz/, kept between runs), through ccache where there is one; each
# target single-threaded for a fixed time, beside the pose optimiser.
if command -v clang++ > /dev/null; then
  FUZZ_ENV=(POISE_FUZZ_BUILD="$ROOT/build-fuzz")
  if command -v ccache > /dev/null; then
    FUZZ_ENV+=(CMAKE_CXX_COMPILER_LAUNCHER=ccache CMAKE_C_COMPILER_LAUNCHER=ccache)
  fi
  STEP_CMD="bash tests/fuzz/run.sh $FUZZ_S"
  step_beside fuzz "fuzzing the parsers (libFuzzer, ASan + UBSan)" -- env "${FUZZ_ENV[@]}" \
    bash tests/fuzz/run.sh "$FUZZ_S"
fi

# shellcheck disable=SC2086
STEP_CMD="python3 tools/ga/measure_poses.py build --cell chest_front_hard --seeds $GA_POSE_SEEDS --thesis-evals $GA_POSE_THESIS --variant \"cmaes l10 s50:--cmaes-population 10 --cmaes-initial-sample 50\" --out-dir ga_poses"
step ga_poses "thesis GA against CMA-ES on chest_front_hard" -- python3 tools/ga/measure_poses.py \
  "$BUILD" --cell chest_front_hard --seeds $GA_POSE_SEEDS --thesis-evals "$GA_POSE_THESIS" \
  --variant "cmaes l10 s50:--cmaes-population 10 --cmaes-initial-sample 50" \
  --out-dir "$WORK/ga_poses"
wait_beside

# --- telemetry ---------------------------------------------------------------------------------
# poised and poise-monitor as a user starts them: no flags, no environment (the DDS
# configuration both find by effective_dds_config, domain 0).
telemetry_loss() {
  env -u POISE_DDS_CONFIG -u CYCLONEDDS_URI "$BIN/poise-monitor" --plain --until-publisher-stops \
    --duration $((TEL_S + 40)) > "$WORK/monitor.txt" 2>&1 &
  local mon=$!
  sleep 2
  env -u POISE_DDS_CONFIG -u CYCLONEDDS_URI "$BIN/poised" --config config/tigerbot.yaml \
    --driver sim --duration "$TEL_S" > "$WORK/poised_telemetry.txt" 2>&1
  local rc=$?
  wait "$mon" || rc=1
  tail -20 "$WORK/monitor.txt"
  return $rc
}
STEP_CMD="$BIN/poise-monitor --plain --until-publisher-stops --duration $((TEL_S + 40)) > monitor.txt &
sleep 2; $BIN/poised --config config/tigerbot.yaml --driver sim --duration $TEL_S"
step telemetry "telemetry at 1 kHz, poised and poise-monitor with their defaults" -- telemetry_loss

# A recording exported to MCAP and read back by @mcap/core and Foxglove's CDR decoder
# (scripts/setup.sh installs them): messages per topic against the cycles poised ran.
mcap_export() {
  "$BIN/poised" --config config/tigerbot.yaml --driver sim --deterministic --no-telemetry \
    --controller poise --duration 2 --push R1:medium@0.8 --record "$WORK/run.rec" \
    --report "$WORK/run_report.json" > /dev/null &&
  "$BIN/poise-export" "$WORK/run.rec" --mcap "$WORK/run.mcap" &&
  NODE_PATH=/opt/poise-test-node/node_modules node tests/tools_export/read_mcap.js \
    "$WORK/run.mcap" > "$WORK/mcap_read.json"
}
STEP_CMD="$BIN/poised --config config/tigerbot.yaml --driver sim --deterministic --no-telemetry --controller poise --duration 2 --push R1:medium@0.8 --record run.rec --report run_report.json
$BIN/poise-export run.rec --mcap run.mcap
NODE_PATH=/opt/poise-test-node/node_modules node tests/tools_export/read_mcap.js run.mcap"
step mcap "a recording as MCAP, read by @mcap/core" -- mcap_export

# --- firmware (built above, where gcc-avr is installed) --------------------------------------
ELF="$BUILD/firmware/poise-current-board.elf"
if [ -f "$ELF" ] && command -v avr-size > /dev/null; then
  step firmware "current-board firmware size" -- avr-size -C --mcu=atmega2560 "$ELF"
fi

# --- the firmware image in simavr ---------------------------------------------------------------
if [ -f "$ELF" ] && [ -x "$BIN/poise-avr-timing" ] && [ -x "$BIN/poise-emu" ]; then
  step avr_timing "firmware image frame timing, normal scheduling" -- "$BIN/poise-avr-timing" \
    --firmware "$ELF" --seconds "$AVR_S"
  if chrt -f 70 true 2> /dev/null; then
    step avr_timing_fifo "firmware image frame timing, SCHED_FIFO 70" -- chrt -f 70 \
      "$BIN/poise-avr-timing" --firmware "$ELF" --seconds "$AVR_S"
  fi
  step push_latency "push detection through the drivers, emulator and firmware image" -- python3 \
    tools/avr_board/push_latency.py --build "$BUILD" --trials "$AVR_TRIALS" --emu-fifo 70
fi

# --- robot set-up: calibration recovery, training from recordings (docs/robot-setup.md) ---------
# shellcheck disable=SC2086
step calibration "poise-calibrate on a perturbed simulated robot" -- python3 \
  tools/calibrate/calibration_recovery.py --build "$BUILD" --seeds $CAL_SEEDS --json "$WORK/calibration.json"
# shellcheck disable=SC2086
step calibration_cmd "poise-calibrate on a perturbed simulated robot, commanded angles (as the SSC-32)" \
  -- python3 tools/calibrate/calibration_recovery.py --build "$BUILD" --seeds $CAL_SEEDS \
  --no-joint-angles --json "$WORK/calibration_cmd.json"
step recordings "training from poised recordings against campaign training" -- python3 \
  tools/campaign/train_from_recordings.py --build "$BUILD" --trials "$REC_TRIALS" \
  --eval-trials "$REC_EVAL" --json "$WORK/recordings.json"

# --- faults: injected, detected, survived (docs/faults.md) --------------------------------------
step faults "fault campaign, every standard fault standing and pushed" -- "$BIN/poise-campaign" \
  --faults standard --seeds "$FAULT_SEEDS" --threads "$THREADS" --no-progress --json "$WORK/faults.json"
step soak "soak: poised in real time with telemetry, --record and monitors killed" -- \
  bash scripts/soak.sh "$SOAK_MIN" "$WORK/soak"

T1=$(date +%s)

# --- the page ----------------------------------------------------------------------------------
python3 - "$WORK" "$OUT" "$SIZE" "$T0" "$T_BUILT" "$T1" <<'PY'
import glob, json, os, re, subprocess, sys

work, out, size, t0, t_built, t1 = sys.argv[1], sys.argv[2], sys.argv[3], *map(int, sys.argv[4:7])
steps, skipped = {}, {}  # the steps that ran; those --only left out
for line in open(os.path.join(work, "steps.jsonl")):
    s = json.loads(line)
    (skipped if s.get("skipped") else steps)[s["name"]] = s


def sh(cmd):
    try:
        return subprocess.run(cmd, shell=True, capture_output=True, text=True).stdout.strip()
    except OSError:
        return ""


def load(name):
    try:
        with open(os.path.join(work, name)) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def log(name):
    try:
        return open(os.path.join(work, name + ".log")).read()
    except OSError:
        return ""


cpu = sh("lscpu | sed -n 's/^Model name: *//p' | head -1") or "unknown CPU"
cores = sh("nproc") or "?"
kernel = sh("uname -r")
preempt = "PREEMPT_RT" if "PREEMPT_RT" in sh("uname -v") else "not PREEMPT_RT"
commit = os.environ.get("COMMIT") or sh("git rev-parse --short=12 HEAD")
dirty = ""
machine = f"{cpu}, {cores} cores, Linux {kernel} ({preempt})"
root = os.geteuid() == 0

L = []
w = L.append


def stamp(*names):
    """The machine, the load and the commit a figure was measured at, and its command."""
    for n in names:
        s = steps.get(n)
        if not s:
            continue
        status = "" if s["rc"] == 0 else f" — **failed, exit {s['rc']}**"
        alone = not any(m != n and "start" in s and "start" in y and y["start"] < s["end"] - 1
                        and s["start"] < y["end"] - 1 for m, y in steps.items())
        cpu = f", {s['cpu_s']:.0f} s CPU" if alone else ""
        w(f"*{s['title']}: {s['wall_s']:.0f} s wall{cpu}, load average "
          f"{s['load_before']} → {s['load_after']}; {machine}; commit {commit}{dirty}{status}.*")
        w("")
        w("```sh")
        cmd = s["cmd"].replace(os.getcwd() + "/", "").replace(work.rstrip("/") + "/", "")
        w(cmd)
        w("```")
        w("")


def tables(lines):
    """Markdown needs a blank line between a paragraph and a table."""
    out = []
    for ln in lines:
        is_row = ln.startswith("|")
        if out and out[-1] != "" and is_row != out[-1].startswith("|"):
            out.append("")
        out.append(ln)
    return out


def fmt(x, nd=1):
    return "—" if x is None else f"{x:.{nd}f}"


def pct(x):
    return "—" if x is None else f"{100 * x:.1f} %"


def g(d, *keys, default=None):
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return default
        d = d[k]
    return d


w("# Measured figures")
w("")
w("Generated by `scripts/results.sh` — do not edit by hand; run the script again. Every figure "
  "below was measured by the command printed under it, on the machine, at the load and at the "
  "commit stated there. The machine is shared: the load average says how much else ran.")
w("")
w(f"- machine: {machine}")
w(f"- commit: {commit}{dirty}; run {sh('date -u -d @%d +%%Y-%%m-%%dT%%H:%%MZ' % t0)}")
w(f"- run time: {(t1 - t_built) / 60:.1f} min of measuring (after {t_built - t0} s of build)")
w(f"- size: `--size {size}`" + ("" if size == "default" else
  " — **token sizes to check the script: these figures are not the project's**"))
if not root:
    w("- not run as root: SCHED_FIFO was refused, the real-time figures are on the normal scheduler")
if steps:
    loads = [float(v.split()[0]) for x in steps.values() for v in (x["load_before"], x["load_after"])]
    w(f"- load average (1 min) at the steps' starts and ends: {min(loads):.1f} to "
      f"{max(loads):.1f}, mean {sum(loads) / len(loads):.1f} (2 cores; see \"Run time\")")
if skipped:
    w("- **not measured in this run** (`--only`): " + ", ".join(f"`{n}`" for n in skipped))
w("")

# ---------------------------------------------------------------- real time
w("## 1. Real time")
w("")
w("### 1.1 Wake-up latency against cyclictest (1 kHz, SCHED_FIFO 80, CPU 1)")
w("")
t = load("timing.json")
if t:
    w("| round | cyclictest p50 / p99 / max (µs) | poise-timing p50 / p99 / max (µs) | poise overruns | heap allocations in the loop |")
    w("|---|---|---|---|---|")
    for i, r in enumerate(t["rounds"], 1):
        c, p = r["cyclictest"], r["poise"]
        w(f"| {i} | {c['p50']:.0f} / {c['p99']:.0f} / {c['max']:.0f} | {p['p50']:.1f} / "
          f"{p['p99']:.1f} / {p['max']:.0f} | {p['overruns']} | {p['heap_allocations_in_loop']} |")
    w("")
    w(f"p99 of poise-timing ÷ p99 of cyclictest, on the rounds' means: "
      f"**{t['p99_ratio_of_means']:.2f}×** ({t['poise_p99_us_mean']:.1f} against "
      f"{t['cyclictest_p99_us_mean']:.1f} µs); overruns {t['poise_overruns_total']} in "
      f"{t['rounds'] and len(t['rounds']) * t['seconds_per_round']} s.")
    w("")
else:
    w("Not measured (cyclictest missing or the step failed).")
    w("")
stamp("timing")

w("### 1.2 Rings: poise's against a cached-index ring and boost::lockfree::spsc_queue")
w("")
w("Items per second through 1024 slots, producer on CPU 1, consumer on CPU 0 "
  "(`rings_paired`, docs/realtime.md): every queue moves 2 Mi elements once per round, in an "
  "order rotated round by round, and a ratio is poise's rate over the other's in the same "
  "round; medians over the rounds and the repetitions, lo–hi the lowest and highest round "
  "(median over the repetitions). *poise*: `rt/spsc_ring.hpp` with its copying `try_pop`; "
  "*peek*: the same ring read in place (`peek` / `release`); *cached*: the design of "
  "rigtorp/SPSCQueue, written in the benchmark; *boost*: `boost::lockfree::spsc_queue`. "
  "Goals: poise ≥ 1.0× the cached-index ring and ≥ 1.5× boost at every size.")
w("")
rb = load("rings.json")
if rb:
    rows = {}
    for b in rb.get("benchmarks", []):
        sz = re.search(r"rings_paired/(\d+)B", b.get("run_name", b["name"]))
        if not sz or "poise_M" not in b:
            continue
        # The median aggregate when there were repetitions, else the one run.
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        if b.get("run_type") != "aggregate" and sz.group(1) in rows:
            continue
        rows[sz.group(1)] = b
    if rows:
        w("| element (bytes) | poise | peek | cached | boost | poise ÷ cached (lo–hi) | "
          "poise ÷ boost (lo–hi) |")
        w("|---|---|---|---|---|---|---|")
        for sz in sorted(rows, key=int):
            r = rows[sz]
            cell = lambda k: f"{r[k]:.1f} M" if r.get(k) else "—"
            ratio = lambda k: f"{r[k]:.2f} ({r[k + '_lo']:.2f}–{r[k + '_hi']:.2f})"
            w(f"| {sz} | {cell('poise_M')} | {cell('peek_M')} | {cell('cached_M')} | "
              f"{cell('boost_M')} | {ratio('x_cached')} | {ratio('x_boost')} |")
        w("")
    else:
        w("Not measured (no rings_paired result).")
        w("")
stamp("rings")

# ---------------------------------------------------------------- benchmarks
w("## 2. Hot paths (poise-bench)")
w("")
w("Every Google Benchmark in poise-bench but the ring throughput (1.2). CPU time is the "
  "thread's own; wall time includes what the machine's load took from it.")
w("")
bj = load("bench.json")
if bj:
    w("| benchmark | CPU | wall | counters |")
    w("|---|---|---|---|")
    for b in bj.get("benchmarks", []):
        if b.get("run_type") == "aggregate":
            continue
        unit = b.get("time_unit", "ns")
        extra = []
        for k, v in b.items():
            if k in ("name", "run_name", "run_type", "repetitions", "repetition_index", "threads",
                     "iterations", "real_time", "cpu_time", "time_unit", "family_index",
                     "per_family_instance_index", "aggregate_name", "label", "error_occurred",
                     "error_message"):
                continue
            if isinstance(v, (int, float)):
                extra.append(f"{k} {v:.3g}")
        w(f"| `{b['name']}` | {b['cpu_time']:.3g} {unit} | {b['real_time']:.3g} {unit} | "
          f"{', '.join(extra)} |")
    w("")
    ctx = bj.get("context", {})
    w(f"Google Benchmark on {ctx.get('num_cpus', '?')} CPUs at {ctx.get('mhz_per_cpu', '?')} MHz.")
    w("")
stamp("bench")

# ---------------------------------------------------------------- model
w("## 3. The robot model (poise-model)")
w("")
m = load("model.json")
if m:
    def walk(d, prefix=""):
        for k, v in d.items():
            key = f"{prefix}{k}"
            if isinstance(v, dict):
                yield from walk(v, key + ".")
            elif isinstance(v, (int, float, bool)) and not isinstance(v, bool):
                yield key, v
            elif isinstance(v, bool):
                yield key, v
    w("| check | value |")
    w("|---|---|")
    for k, v in walk(m):
        if isinstance(v, float):
            v = f"{v:.3g}"
        w(f"| `{k}` | {v} |")
    w("")
stamp("model")

# ---------------------------------------------------------------- estimation
w("## 4. Estimation (poise-campaign)")
w("")
w("Seeded simulated pushes at random points within each region's area; the estimator's "
  "shipped trained file; every controller meets the same pushes. Latency is from the push's "
  "start; the ratio is on the pushes both detectors detected.")
w("")


def est_rows(summary, label):
    for ctl, s in summary.items():
        det = s.get("detection", {})
        fa = s.get("false_alarms", {})
        yield (f"| {label}, `{ctl}` | {s.get('pushed_trials')} | {pct(g(s, 'region', 'lda', 'accuracy'))} "
               f"(rules {pct(g(s, 'region', 'rules', 'accuracy'))}) | "
               f"{pct(g(s, 'magnitude_class', 'accuracy'))} | "
               f"{pct(g(s, 'magnitude_error', 'rms_relative'))} (n {g(s, 'magnitude_error', 'n')}) | "
               f"{fmt(g(det, 'current', 'p50_ms'))} / {fmt(g(det, 'current', 'p95_ms'))} | "
               f"{fmt(g(det, 'imu', 'p50_ms'))} / {fmt(g(det, 'imu', 'p95_ms'))} | "
               f"{fmt(g(det, 'ratio_p50'), 2)} | "
               f"{fmt(g(det, 'supply_one_count', 'p50_ms'))} | "
               f"{pct(s.get('direction_accuracy'))} | "
               f"{fa.get('current')} / {fa.get('imu')} in {fmt(fa.get('quiet_minutes'), 2)} min | "
               f"{fmt(g(s, 'extra', 'events_per_trial'), 2)} | "
               f"{s.get('fallen')} |")


e, f = load("est.json"), load("fast.json")
if e or f:
    w("| board, controller | pushes | region (trained) | class | magnitude RMS error | latency current p50 / p95 (ms) | IMU-only p50 / p95 (ms) | ratio p50 | bound: supply 1 count p50 (ms) | direction | false alarms current / IMU | extra events a pushed trial | fallen |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    if e:
        for r in est_rows(e.get("summary", {}), "thesis board (RC 47 ms)"):
            w(r)
    if f:
        for r in est_rows(f.get("summary", {}), "fast board (RC 1 ms, 16 conversions)"):
            w(r)
    w("")
    w("Region is the reported (trained linear) classifier; rules are the thesis's trends "
      "(docs/method.md §7.3). Class: soft ≤ 2.75 < medium ≤ 5.5 < hard N·m. The magnitude "
      "error is over pushes below saturation (true ≤ 5 N·m, no channel at full scale).")
    w("")
stamp("est", "fast")


# Quiet standing alone (step quiet).
qj = load("quiet.json")
if qj:
    for ctl, s in qj.get("summary", {}).items():
        fa = s.get("false_alarms", {})
        w(f"Quiet standing, `{ctl}`: false alarms current {fa.get('current')} / IMU "
          f"{fa.get('imu')} in {fmt(fa.get('quiet_minutes'), 2)} min.")
        w("")
stamp("quiet")

# Own motion (steps own_motion_r1, own_motion_r5): poise's commands replayed without the push.
oms = [(n, load(f"om_{n}.json")) for n in ("r1", "r5")]
if any(o for _, o in oms):
    w("### 4.1 Own motion: the sim's servo effort against the predictions")
    w("")
    w("poise answers the push; its commands are replayed on a fresh robot with no push. RMS over "
      "1 s from the push's start of the true servo effort less each prediction, N·m "
      "(docs/estimation.md, \"Own motion\"):")
    w("")
    w("| push, channel | gravity alone | own motion from the command | own motion on the true angles | effort's largest change |")
    w("|---|---|---|---|---|")
    for _, o in oms:
        if not o:
            continue
        for r in o.get("replayed", []):
            if r["channel"] in ("LAL", "LK", "LH", "RAL", "RK", "RH"):
                w(f"| {o['push']}, {r['channel']} | {fmt(r['gravity_Nm'], 2)} | "
                  f"{fmt(r['command_Nm'], 2)} | {fmt(r['true_angles_Nm'], 2)} | "
                  f"{fmt(r['effort_change_max_Nm'], 2)} |")
    w("")
stamp("own_motion_r1", "own_motion_r5")

w("### 4.2 The latency bound")
w("")
w("The earliest time any current-based detector could call a push on a given board "
  "(docs/estimation.md, \"The bound\"), from the simulator's true supply currents of the "
  "same pushes:")
w("")
for n in ("bound47", "bound16"):
    txt = log(n).strip()
    if txt:
        w("```")
        w(txt)
        w("```")
        w("")
stamp("series", "bound47", "bound16")

# ---------------------------------------------------------------- policy
w("## 5. Balancing (policy)")
w("")
w("### 5.1 Survival against impulse, R1 front and behind")
w("")
sw = load("sweep.json")
if sw and "sweep" in sw:
    s = sw["sweep"]
    w("| controller | region | direction | largest survived (N·m) | impulse (N·m·s) | survived trials | back to standing |")
    w("|---|---|---|---|---|---|---|")
    for c in s.get("cells", []):
        w(f"| {c['controller']} | {c['region']} | {c['direction']} | "
          f"{c['largest_survived_Nm']:.2f}{'+' if c.get('capped') else ''} | "
          f"{c['largest_survived_impulse_Nms']:.3f} | {c['survived']} | "
          f"{100 * c['returned_share']:.0f} % |")
    w("")
    rat = s.get("ratios", {})
    if rat:
        w("| region / direction | poise ÷ passive | poise ÷ best of ankle, hip, thesis |")
        w("|---|---|---|")
        for k, r in rat.items():
            w(f"| {k} | {fmt(r.get('poise_over_passive'), 2)} | "
              f"{fmt(r.get('poise_over_best_of_ankle_hip_thesis'), 2)} |")
        w("")
    w(f"Bisection over the half-sine push's peak torque about the feet "
      f"({s.get('duration_s', 0.1)} s), seeded, every controller meeting the same seed at the "
      "same step; survived = not fallen 3 s after the push; back to standing = controller "
      "standing, tilt within 1° of the pre-push tilt (in the base's own frame), no second swing.")
    w("")
stamp("sweep")

w("### 5.2 Hard pushes low on the body")
w("")
lo = load("low.json")
if lo:
    w("| controller | pushes | fallen |")
    w("|---|---|---|")
    for ctl, s in lo.get("summary", {}).items():
        w(f"| `{ctl}` | {s.get('pushed_trials')} | {s.get('fallen')} |")
    w("")
    w("R4–R8, 8–14 N·m, random points (config/policy/hard_low_pushes_campaign.yaml).")
    w("")
if e:
    w("On the estimation campaign's pushes over all regions (§4) the falls were: " +
      ", ".join(f"`{c}` {s.get('fallen')}" for c, s in e.get("summary", {}).items()) + ".")
    w("")
stamp("low")

w("### 5.3 One chest push, as the demo runs it")
w("")
rows = []
for c in ("passive", "poise"):
    r = load(f"demo_{c}.json")
    if r:
        ev = (r.get("events") or [{}])[0]
        rows.append(f"| `{c}` | {fmt(r.get('max_tilt_deg'), 2)}° | {r.get('fallen')} | "
                    f"{ev.get('region', '—')} {ev.get('class', '')} | "
                    f"{fmt(ev.get('detect_latency_ms'))} ms | {r.get('safe_mode_entries')} |")
if rows:
    w("| controller | largest tilt | fallen | estimate | detection latency | safe-mode entries |")
    w("|---|---|---|---|---|---|")
    L.extend(rows)
    w("")
stamp("demo_passive", "demo_poise")

w("### 5.4 Standing cheaply (poise-stance)")
w("")
st = load("stance.json")
if st:
    def stance_row(label, d):
        if not isinstance(d, dict):
            return None
        p = d.get("params", d.get("stance", {}))
        return (f"| {label} | {fmt(p.get('knee_rad'), 2)} | {fmt(p.get('ankle_rad'), 2)} | "
                f"{fmt(p.get('hip_rad'), 2)} | {fmt(p.get('width_rad'), 2)} | "
                f"{fmt(d.get('sensed_A'), 3)} A | {fmt(d.get('total_A'), 3)} A |")
    rows = [stance_row("default (robot YAML `standing`)", st.get("default")),
            stance_row("cheapest stable", st.get("best"))]
    rows = [r for r in rows if r]
    if rows:
        w("| stance | knee | ankle | hip | width | sensed current (11 channels) | all servos |")
        w("|---|---|---|---|---|---|---|")
        L.extend(rows)
        w("")
    w(f"Saving: **{fmt(st.get('saving_sensed_pct'))} %** of the sensed current "
      f"({fmt(st.get('saving_total_pct'))} % over all servos), goal {fmt(st.get('goal_pct'), 0)} %; "
      f"{st.get('evaluations')} stances simulated.")
    w("")
stamp("stance")

w("### 5.5 What a pose answer can do (R1, symmetric poses, 20 ms delay)")
w("")
w("CMA-ES in the simulator for the best pose held open loop from 20 ms after the push's start "
  "(about poise's detection time for hard pushes), reached over 50 ms, both legs alike "
  "(tools/ga/r1_bound.yaml). Objective: < 1.1 stands (the lower, the calmer), ≥ 2 falls.")
w("")
rows = []
for n in ("r1", "r1_2x"):
    rec = load(f"{n}.yaml.run.json")
    for c in (rec or {}).get("cells", []):
        sd = c.get("standing", {})
        rows.append(f"| `{c.get('push')}` | {fmt(c.get('objective'), 3)} | "
                    f"{'falls' if c.get('fallen') else 'stands'} | {fmt(sd.get('objective'), 3)} | "
                    f"{c.get('evaluations')} |")
if rows:
    w("| push | best pose's objective | best pose | standing still's objective | evaluations |")
    w("|---|---|---|---|---|")
    L.extend(rows)
    w("")
stamp("r1", "r1_2x")

w("### 5.6 Capture steps (poise with `step.enabled: true`)")
w("")
ss = load("step_sweep.json")
if ss and "sweep" in ss:
    s = ss["sweep"]
    cells = s.get("cells", [])
    keys = []
    for c in cells:
        k = f"{c['region']} {c['direction']}"
        if k not in keys:
            keys.append(k)
    w("| largest survived (N·m) | " + " | ".join(keys) + " |")
    w("|---|" + "---|" * len(keys))
    for ctl in dict.fromkeys(c["controller"] for c in cells):
        by = {f"{c['region']} {c['direction']}": c for c in cells if c["controller"] == ctl}
        w(f"| `{ctl}` | " + " | ".join(
            f"{by[k]['largest_survived_Nm']:.2f}{'+' if by[k].get('capped') else ''}"
            if k in by else "—" for k in keys) + " |")
    w("")
    rat = s.get("ratios", {})
    if rat:
        w("| region / direction | poise ÷ passive | poise ÷ best of ankle, hip, thesis | poise ÷ imu_step |")
        w("|---|---|---|---|")
        for k, r in rat.items():
            w(f"| {k} | {fmt(r.get('poise_over_passive'), 2)} | "
              f"{fmt(r.get('poise_over_best_of_ankle_hip_thesis'), 2)} | "
              f"{fmt(r.get('poise_over_imu_step'), 2)} |")
        w("")
    w("| controller | cell | trials stepped | stepped and survived | survived, back to standing | "
      "decision p50 / p95 (ms) | touchdown p50 / p95 (ms) |")
    w("|---|---|---|---|---|---|---|")
    for c in cells:
        if c["controller"] not in ("poise", "imu_step"):
            continue
        d, t = c.get("step_decision_ms") or {}, c.get("step_touchdown_ms") or {}
        w(f"| `{c['controller']}` | {c['region']} {c['direction']} | {c['stepped']} | "
          f"{c['stepped_and_survived']} | {c['returned_to_standing']} of {c['survived']} | "
          f"{fmt(d.get('p50'), 0)} / {fmt(d.get('p95'), 0)} | "
          f"{fmt(t.get('p50'), 0)} / {fmt(t.get('p95'), 0)} |")
    w("")
    w("Times from the push's start; touchdown from the simulator's contacts (both feet down "
      "again after one left the floor). Seed 2; the step was tuned on seed 1.")
    w("")
stamp("step_sweep")
sm = load("step_softmed.json")
if sm:
    w("Soft and medium pushes (the stance survives all of them): " + ", ".join(
        f"`{c}` stepped in {s.get('trials_with_a_step')} of {s.get('pushed_trials')} "
        f"({s.get('fallen')} fell)" for c, s in sm.get("summary", {}).items()) + ".")
    w("")
stamp("step_softmed")
fig = "; ".join(log("step_figure").strip().splitlines())
if fig:
    w("The step drawn (docs/img/step_R1_front_6Nm.svg and its PNG frames): " + fig)
    w("")
stamp("step_figure")

w("### 5.7 The capture step's ceiling (the simulator's true state, the landing held)")
w("")
for name, label in (("step_ceiling", "RS-1270 servos"),
                    ("step_ceiling_2x", "servos twice as strong and fast")):
    cs = load(name + ".json")
    if not (cs and "sweep" in cs):
        continue
    cells = cs["sweep"].get("cells", [])
    keys = list(dict.fromkeys(f"{c['region']} {c['direction']}" for c in cells))
    w(f"| {label}: largest survived (N·m) | " + " | ".join(keys) + " | stepped and survived |")
    w("|---|" + "---|" * (len(keys) + 1))
    for ctl in dict.fromkeys(c["controller"] for c in cells):
        by = {f"{c['region']} {c['direction']}": c for c in cells if c["controller"] == ctl}
        stepped = sum(c["stepped"] for c in by.values())
        kept = sum(c["stepped_and_survived"] for c in by.values())
        w(f"| `{ctl}` | " + " | ".join(
            f"{by[k]['largest_survived_Nm']:.2f}{'+' if by[k].get('capped') else ''}"
            if k in by else "—" for k in keys) +
          (f" | {kept} of {stepped} |" if ctl != "passive" else " | |"))
    w("")
    stamp(name)

# ---------------------------------------------------------------- GA
w("## 6. The pose optimiser (poise-ga)")
w("")
w("### 6.1 Test functions, D = 30, 5000 evaluations")
w("")
txt = log("ga_table").strip()
if txt:
    lines = [ln for ln in txt.splitlines() if ln.startswith("|") or ln.startswith("D =")]
    L.extend(tables(lines))
    w("")
stamp("ga_table")
w("### 6.2 Thesis GA against CMA-ES on `chest_front_hard`")
w("")
txt = log("ga_poses").strip()
if txt:
    L.extend(tables(txt.splitlines()))
    w("")
stamp("ga_poses")

# ---------------------------------------------------------------- telemetry
w("## 7. Telemetry at 1 kHz, poised and poise-monitor with their defaults")
w("")
txt = log("telemetry").strip()
if txt:
    w("The monitor's closing summary (per topic: received, sequence gaps, received ÷ the "
      "publisher's own count). Goal: ≥ 99.9 % of the per-cycle samples.")
    w("")
    w("```")
    L.extend(txt.splitlines()[-20:])
    w("```")
    w("")
stamp("telemetry")

w("### 7.1 A recording as MCAP, read by @mcap/core")
w("")
mr = load("mcap_read.json")
rr = load("run_report.json")
if mr and rr:
    cycles = rr.get("cycles")
    w(f"poised ran {cycles} cycles; messages per topic as `@mcap/core` read them through the "
      "indexes (each decoded by Foxglove's ROS 2 CDR decoder from the file's own schema), and "
      "record by record with every CRC checked:")
    w("")
    w("| topic | type | indexed read | streamed read |")
    w("|---|---|---|---|")
    for topic, n in mr["counts"].items():
        w(f"| `{topic}` | `{mr['types'][topic]['type']}` | {n} | {mr['streamed'].get(topic, '—')} |")
    w("")
    w(f"Statistics record: {mr['statistics']['messageCount']} messages in {mr['chunks']} chunks.")
    w("")
else:
    w("Not measured (the step failed; see its command).")
    w("")
stamp("mcap")

# ---------------------------------------------------------------- firmware
if "firmware" in steps:
    w("## 8. Current-board firmware size (ATmega2560)")
    w("")
    w("```")
    L.extend(log("firmware").strip().splitlines())
    w("```")
    w("")
    stamp("firmware")

if "fuzz" in steps:
    w("## 9. Fuzzing the parsers")
    w("")
    rows, cur = [], None
    for ln in log("fuzz").splitlines():
        m = re.match(r"^== (\S+)", ln)
        if m:
            cur = {"t": m.group(1)}
            rows.append(cur)
        m = re.match(r"^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb):\s+(\d+)", ln)
        if m and cur is not None:
            cur[m.group(1)] = int(m.group(2))
    if rows:
        w("| target | runs | runs/s | peak RSS (MB) |")
        w("|---|---|---|---|")
        for r in rows:
            w(f"| `{r['t']}` | {r.get('number_of_executed_units', '—')} | "
              f"{r.get('average_exec_per_sec', '—')} | {r.get('peak_rss_mb', '—')} |")
        w("")
    w("No crash, sanitizer report or violated property." if steps["fuzz"]["rc"] == 0 else
      "**A target failed: its reproducer is in build-fuzz/.**")
    w("")
    stamp("fuzz")

if "avr_timing" in steps or "push_latency" in steps:
    w("## 10. The firmware image in simavr")
    w("")
    for n in ("avr_timing", "avr_timing_fifo", "push_latency"):
        if n in steps:
            w(f"**{steps[n]['title']}**")
            w("")
            w("```")
            L.extend(log(n).strip().splitlines()[-40:])
            w("```")
            w("")
    stamp("avr_timing", "avr_timing_fifo", "push_latency")

# ---------------------------------------------------------------- robot set-up
if "calibration" in steps or "calibration_cmd" in steps or "recordings" in steps:
    w("## 11. Robot set-up: calibration and training from recordings")
    w("")
    w("**Calibration recovery** (docs/robot-setup.md): `poise-calibrate --driver sim` on the "
      "simulated robot built with other K (4 channels), idle currents (2), amplifier offsets (6) "
      "and IMU mounting (rpy 0.14, −0.10, 0.26 rad) than its description says; the written file "
      "against the truth, per seed (sensor noise, IMU bias). Goal: within 5 %. The simulated "
      "robot has the URDF's masses exactly, so K's figure does not include what a real robot's "
      "mass errors add to it (docs/robot-setup.md).")
    w("")
    for name, angles in (("calibration", "the joint angles the sim measures"),
                         ("calibration_cmd", "the commanded angles only, as on the SSC-32 "
                          "(`--no-joint-angles`: the servos' sag under gravity fitted)")):
        if name not in steps:
            continue
        cal = load(name + ".json")
        w(f"With {angles}:")
        w("")
        if cal:
            w("| seed | K, max relative error | offset, max relative error | idle current, max error | "
              "K of unperturbed channels, max relative error | IMU mounting, error / its angle | "
              "K's largest standard error | fitted sag (rad/N·m) | servo signs checked |")
            w("|---|---|---|---|---|---|---|---|---|")
            for r in cal["runs"]:
                w(f"| {r['seed']} | {100 * r['k_rel_err_max']:.2f} % | {100 * r['offset_rel_err_max']:.2f} % | "
                  f"{1000 * r['idle_abs_err_max_A']:.2f} mA | {100 * r['nominal_k_rel_err_max']:.2f} % | "
                  f"{100 * r['mount_rel_err']:.3f} % | {100 * r['k_rel_se_max']:.3f} % | "
                  f"{r['servo_compliance_rad_per_Nm']:.4f} | {r['signs_checked']} of 13 |")
            w("")
        else:
            w("Not measured (the step failed; see its command).")
            w("")
        stamp(name)
    rec = load("recordings.json")
    if rec:
        w(f"**Training from recordings**: the campaign's {rec['train_trials']} pushed trials of "
          f"seed 1 (passive controller) trained by `poise-campaign --train`, and the same pushes "
          f"run by `poised --record` and trained by `poise-train` from the recordings and a labels "
          f"file; both evaluated on {rec['eval_trials']} held-out trials of seed 2:")
        w("")
        w("| | campaign training | training from recordings |")
        w("|---|---|---|")
        w(f"| region accuracy, trained classifier | {100 * rec['accuracy_campaign']:.1f} % | "
          f"{100 * rec['accuracy_recordings']:.1f} % |")
        w("")
        w(f"Difference {rec['difference_points']:+.1f} points (goal: within 2); "
          f"{rec['detected']} of {rec['labelled']} labelled pushes detected, {rec['trained_on']} "
          f"trained on; largest difference between a push's features from its trial and from its "
          f"recording: {rec['max_feature_difference']:.3g}.")
        w("")
    elif "recordings" in steps:
        w("Training from recordings: not measured (the step failed; see its command).")
        w("")
    stamp("recordings")

# ---------------------------------------------------------------- faults
if "faults" in steps or "soak" in steps:
    w("## 12. Faults: injected, detected, survived")
    w("")
    fl = load("faults.json")
    if fl:
        seeds = fl["config"]["seeds"]
        w(f"Every fault of the standard set standing (the fault 2 s into the run) and 50 ms after a "
          f"medium chest push, {seeds} seed(s) each, through poised's pipeline, against the same "
          f"trials without a fault (docs/faults.md). `det ms` is the largest `detected_after_ms`, "
          f"`fell` the falls with the fault (`base`: without it), `outside` commands outside the "
          f"limits, `left` trials that left safe mode after the fault, `recovery ms` the largest "
          f"time from the fault's end to the release of the safe stance.")
        w("")
        w("| fault | scenario | trials | detected | det ms | fell | base | outside | left | recovery ms |")
        w("|---|---|---|---|---|---|---|---|---|---|")
        for r in fl["summary"]:
            w(f"| `{r['fault']}` | {r['scenario']} | {r['trials']} | {r.get('detected', '—')} | "
              f"{fmt(r.get('detected_after_ms_max'))} | {r['fell']} | {r['fell_without_fault']} | "
              f"{r['commands_outside_limits']} | {r.get('safe_mode_left', '—')} | "
              f"{fmt(r.get('recovery_ms_max'))} |")
        w("")
    elif "faults" in steps:
        w("Fault campaign: not measured (the step failed; see its command).")
        w("")
    stamp("faults")
    sk = load("soak/soak-summary.json")
    if sk:
        rss = sk.get("rss_kib_after_warmup") or {}
        w(f"**Soak**, {sk['minutes']:.1f} min: {sk['cycles']} cycles, exit {sk['exit_code']}, "
          f"{sk['monitor_kills']} monitor kills; RSS after the warm-up {rss.get('min')}–"
          f"{rss.get('max')} KiB (growth {sk['rss_growth_kib']} KiB, goal ≤ 1024), open "
          f"descriptors {sk['fds_after_warmup']} (goal: one value); ring drops: telemetry "
          f"records {sk['telemetry_records_dropped']}, events {sk['telemetry_events_dropped']}, "
          f"recording {sk['record_dropped']}; overruns {sk['overruns']}, "
          f"{sk['overruns_per_s_near_kills']:.2f}/s within a second of a kill against "
          f"{sk['overruns_per_s_away']:.2f}/s away; heap allocations in the loop "
          f"{sk['heap_allocations_in_loop']}. Checks: "
          + ", ".join(f"{k} {'met' if v else '**not met**'}" for k, v in sk["checks"].items()) + ".")
        w("")
    elif "soak" in steps:
        w("Soak: not measured (the step failed; see its command).")
        w("")
    stamp("soak")

w("## Run time")
w("")
w("Every step of this run: its wall and CPU time (the step's processes, user + system) and the "
  "1-minute load average at its start and end. A step's wall time over its CPU time is what "
  "the machine's load and its real-time waits took.")
w("")
w("| step | wall (s) | CPU (s) | load average start → end | ran beside |")
w("|---|---|---|---|---|")
for n, x in steps.items():
    # Any overlap counts: a background step reaped while a one-second step runs hands that
    # step its whole CPU time. Steps run one after the other never overlap (a step's end is
    # taken before the next one's start).
    beside = [m for m, y in steps.items() if m != n and "start" in x and "start" in y
              and y["start"] < x["end"] and x["start"] < y["end"]]
    # A step run beside another: bash's `times` cannot part their CPU, so none is stated.
    cpu = "—" if beside else f"{x['cpu_s']:.0f}"
    w(f"| `{n}` {x['title']} | {x['wall_s']:.0f} | {cpu} | "
      f"{x['load_before'].split()[0]} → {x['load_after'].split()[0]} | "
      f"{', '.join(f'`{m}`' for m in beside)} |")
for n, x in skipped.items():
    w(f"| `{n}` {x['title']} | not run | | | |")
w(f"| all (build included) | {t1 - t0} | | | |")
w("")

failed = [s["title"] for s in steps.values() if s["rc"] != 0]
if failed:
    w("## Steps that failed")
    w("")
    for t in failed:
        w(f"- {t}")
    w("")

with open(out, "w") as fh:
    fh.write("\n".join(L).rstrip() + "\n")
print(f"results.sh: wrote {out}", file=sys.stderr)
PY
echo "results.sh: $(( ($(date +%s) - T0) / 60 )) min in all" >&2
exit $FAILED
