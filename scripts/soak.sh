#!/usr/bin/env bash
# scripts/soak.sh MINUTES [OUT_DIR [KILL_EVERY_S]]: poised in real time at 1 kHz on the simulated
# robot, with telemetry and --record, for MINUTES minutes, on a DDS domain of its own (no other
# poised or monitor on the machine is discovered by it or its monitors). A witness poise-monitor
# stays subscribed the whole time and logs the loop's timing (overruns) to CSV; a second monitor
# is killed (SIGKILL) and restarted every KILL_EVERY_S seconds (10 by default); poised's RSS and
# open file descriptors are sampled every second. The kills come KILL_EVERY_S apart on average,
# each interval drawn from 0.75..1.25 of it (the same draws every run; SOAK_KILL_SPREAD=0: exactly
# KILL_EVERY_S): this machine's host does
# something every 10 s that delays the loop (docs/faults.md, the soak), and kills exactly 10 s
# apart would pile it into one second after every kill. The soak's own processes (this script, the
# monitors) run off the CPU poised's RT thread is pinned to, as on a robot where that CPU is
# isolated: on a non-preemptive kernel another process's exit or exec on that CPU delays the
# loop's wake-up by up to its length in the kernel, which is not poised's doing.
# Then it checks, on the samples taken while the loop runs (from the end of a 10 s warm-up to the
# loop's end; poised's shutdown frees its rings and closes the recording, which is no leak):
# RSS within 1 MiB after warm-up, open descriptors constant, 0 ring drops
# (telemetry and recording), overruns per second no higher in the seconds around a monitor's
# kill than away from them. With KILL_EVERY_S under 5 (a churn of monitors far faster than any
# use, to find memory that monitors coming and going take) every second is near a kill: it
# checks memory, descriptors and exit only, and reports the rest.
# Prints one JSON summary and exits 1 if a check fails.
# Needs build/bin/poised and build/bin/poise-monitor (scripts/test.sh builds them).
set -euo pipefail
cd "$(dirname "$0")/.."
minutes=${1:?usage: scripts/soak.sh MINUTES [OUT_DIR [KILL_EVERY_S]]}
out=${2:-build/soak}
kill_every_s=${3:-10}
mkdir -p "$out"
exec python3 - "$minutes" "$out" "$kill_every_s" <<'PY'
import bisect, csv, json, os, random, re, signal, subprocess, sys, time

minutes, out, kill_every_s = float(sys.argv[1]), sys.argv[2], float(sys.argv[3])
if not kill_every_s > 0:
    sys.exit("soak: KILL_EVERY_S must be a positive number of seconds")
duration_s = max(20.0, minutes * 60.0)
warmup_s = 10.0
# The seconds within one of a kill are "near" it; with kills under 5 s apart, nothing is away.
churn = kill_every_s < 5.0
# The intervals between kills: KILL_EVERY_S on average, each drawn from 0.75..1.25 of it, so that
# nothing periodic outside poised (the host's work every 10 s on this machine) falls in the same
# second after every kill; seeded, so that every run has the same schedule. SOAK_KILL_SPREAD
# (0.25) sets the spread; 0 kills exactly KILL_EVERY_S apart.
spread = float(os.environ.get("SOAK_KILL_SPREAD", "0.25"))
if not 0 <= spread < 1:
    sys.exit("soak: SOAK_KILL_SPREAD must be in [0, 1)")
interval_rng = random.Random(1)
next_interval = lambda: kill_every_s * interval_rng.uniform(1 - spread, 1 + spread)


def bound_udp_ports():
    ports = set()
    for name in ("/proc/net/udp", "/proc/net/udp6"):
        try:
            with open(name) as f:
                next(f)
                ports.update(int(line.split()[1].rsplit(":", 1)[1], 16) for line in f)
        except OSError:
            pass
    return ports


def private_domain():
    # A DDS domain of the soak's own, so that no other poised or monitor on the machine (the test
    # suite's, a user's, another soak's) is discovered by the soak's poised or its monitors: each
    # participant it discovers costs poised memory and work that are not its own. The RTPS port
    # arithmetic (Cyclone's defaults: 7400 + 250 d, and two ports per participant index from
    # offset 10, up to MaxAutoParticipantIndex 40 in config/dds/loopback.xml) gives domain d the
    # ports [7400 + 250 d, 7400 + 250 d + 92). The telemetry tests take 1..230 from their pid, so
    # 231 and 232 (the largest the arithmetic allows) are the soak's; a domain with any of its
    # ports bound is taken (another soak) and the next one is tried.
    bound = bound_udp_ports()
    for d in (231, 232, *range(230, 0, -1)):
        if not any(7400 + 250 * d + k in bound for k in range(92)):
            return d
    sys.exit("soak: no DDS domain with free ports")


domain = private_domain()
# poised's configuration with that domain: config/tigerbot.yaml with absolute paths, its
# telemetry section the shipped one with domain_id and the loopback-only Cyclone configuration.
config_dir = os.path.abspath("config")
loopback_xml = os.path.join(config_dir, "dds", "loopback.xml")
telemetry_yaml = os.path.join(out, "telemetry.yaml")
with open(os.path.join(config_dir, "dds", "telemetry.yaml")) as f:
    tel = f.read()
tel, n_domain = re.subn(r"(?m)^(  domain_id:).*$", rf"\g<1> {domain}", tel)
tel, n_dds = re.subn(r"(?m)^(  dds_config:).*$", rf'\g<1> "{loopback_xml}"', tel)
if n_domain != 1 or n_dds != 1:
    sys.exit("soak: config/dds/telemetry.yaml has no domain_id or dds_config line to set")
with open(telemetry_yaml, "w") as f:
    f.write(tel)
poised_yaml = os.path.join(out, "poised.yaml")
with open(os.path.join(config_dir, "tigerbot.yaml")) as f, open(poised_yaml, "w") as g:
    for line in f:
        m = re.match(r"^(robot|sim|hw|estimator|policy|telemetry):\s*(\S+)(.*)$", line)
        if m:
            path = os.path.abspath(telemetry_yaml) if m[1] == "telemetry" else \
                os.path.join(config_dir, m[2])
            line = f"{m[1]}: {path}{m[3]}\n"
        g.write(line)
poised_cmd = ["build/bin/poised", "--config", poised_yaml, "--driver", "sim",
              "--rate", "1000", "--duration", f"{duration_s:g}",
              "--record", os.path.join(out, "soak.rec"), "--report", os.path.join(out, "soak.json")]
# The monitors join poised's domain over the same loopback-only configuration.
mon = "build/bin/poise-monitor"
dds = ["--domain", str(domain), "--dds-config", loopback_xml]
mono = lambda: time.clock_gettime_ns(time.CLOCK_MONOTONIC)

logs = []
def spawn(cmd, name):
    f = open(os.path.join(out, name + ".log"), "w")
    logs.append(f)
    return subprocess.Popen(cmd, stdout=f, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)

poised = spawn(poised_cmd, "poised")
# poised pins its RT thread (config/tigerbot.yaml rt.cpu) and keeps its other threads off that
# CPU; the soak keeps itself and the monitors it starts off it too (they inherit this process's
# affinity).
rt_cpu = None
with open(poised_yaml) as f:
    in_rt = False
    for line in f:
        if re.match(r"^\S", line):
            in_rt = line.startswith("rt:")
        m = re.match(r"^\s+cpu:\s*(-?\d+)", line) if in_rt else None
        if m:
            rt_cpu = int(m[1])
soak_cpus = sorted(os.sched_getaffinity(0))
if rt_cpu is not None and rt_cpu in soak_cpus and len(soak_cpus) > 1:
    soak_cpus.remove(rt_cpu)
    os.sched_setaffinity(0, soak_cpus)
witness = spawn([mon, *dds, "--plain", "--topics", "timing", "--csv", os.path.join(out, "witness.csv"),
                 "--duration", f"{duration_s + 60:g}", "--until-publisher-stops"], "witness")
victim, kills, samples = None, [], []
smaps_log, fd_log, last_fds = [], [], {}

def smaps(pid):
    # Resident KiB per mapping kind: [heap], [stack], anonymous, and each file by name; and each
    # anonymous mapping by its start address ("[anon]@7f3c..."), so that growth names the one
    # mapping that took it (a malloc arena of a thread other than the main one is anonymous:
    # 64 MiB reserved, its used part readable, the rest not).
    out, keys = {}, ()
    with open(f"/proc/{pid}/smaps") as f:
        for line in f:
            parts = line.split()
            if not parts[0].endswith(":"):
                if len(parts) > 5:
                    keys = (parts[5],)
                else:
                    keys = ("[anon]", "[anon]@" + parts[0].split("-")[0] + " " + parts[1])
            elif parts[0] == "Rss:":
                for key in keys:
                    out[key] = out.get(key, 0) + int(parts[1])
    return out
loop_started = None
try:
    next_sample = time.monotonic()
    next_kill = None
    while poised.poll() is None:
        now = time.monotonic()
        if now >= next_sample:
            next_sample += 1.0
            try:
                with open(f"/proc/{poised.pid}/status") as f:
                    rss = next(int(l.split()[1]) for l in f if l.startswith("VmRSS:"))
                fd_dir = f"/proc/{poised.pid}/fd"
                fd_set = {}
                for name in os.listdir(fd_dir):
                    try:
                        fd_set[int(name)] = os.readlink(os.path.join(fd_dir, name))
                    except OSError:
                        pass
                fds = len(fd_set)
                samples.append((mono(), rss, fds))
                maps = smaps(poised.pid)
                smaps_log.append((mono(), maps))
                if fd_set != last_fds:
                    fd_log.append((mono(), {k: v for k, v in fd_set.items() if last_fds.get(k) != v},
                                   sorted(k for k in last_fds if k not in fd_set)))
                    last_fds = fd_set
            except (FileNotFoundError, ProcessLookupError, StopIteration):
                pass
        # The loop has started once the recording grows past its header.
        rec = os.path.join(out, "soak.rec")
        if loop_started is None and os.path.exists(rec) and os.path.getsize(rec) > 4096:
            loop_started = mono()
            next_kill = now + next_interval()
            victim = spawn([mon, *dds, "--plain", "--duration", f"{duration_s + 60:g}"], "victim")
        if next_kill is not None and now >= next_kill:
            next_kill += next_interval()
            victim.send_signal(signal.SIGKILL)
            victim.wait()
            kills.append(mono())
            victim = spawn([mon, *dds, "--plain", "--duration", f"{duration_s + 60:g}"], "victim")
        time.sleep(0.05)
finally:
    for p in (victim, witness):
        if p is not None and p.poll() is None:
            p.send_signal(signal.SIGINT)
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
    if poised.poll() is None:
        poised.kill()
        poised.wait()
    for f in logs:
        f.close()

with open(os.path.join(out, "samples.csv"), "w") as f:
    f.write("t_s,rss_kib,fds\n")
    for t, r, d in samples:
        f.write(f"{(t - (loop_started or t)) * 1e-9:.1f},{r},{d}\n")
rel = lambda t: (t - (loop_started or t)) * 1e-9
# What grew: each mapping's resident KiB at the end of the warm-up against the run's end.
in_loop = lambda t: loop_started is not None and \
    loop_started + warmup_s * 1e9 <= t <= loop_started + (duration_s - 1.0) * 1e9
warm_maps = [m for t, m in smaps_log if in_loop(t)]
growth = {}
if warm_maps:
    first, last = warm_maps[0], warm_maps[-1]
    for k in set(first) | set(last):
        if last.get(k, 0) != first.get(k, 0):
            growth[k] = last.get(k, 0) - first.get(k, 0)
with open(os.path.join(out, "smaps.csv"), "w") as f:
    keys = sorted({k for _, m in smaps_log for k in m})
    f.write("t_s," + ",".join(keys) + "\n")
    for t, m in smaps_log:
        f.write(f"{rel(t):.1f}," + ",".join(str(m.get(k, 0)) for k in keys) + "\n")
with open(os.path.join(out, "fds.log"), "w") as f:
    for t, opened, closed in fd_log:
        f.write(f"{rel(t):.1f} opened {opened} closed {closed}\n")
with open(os.path.join(out, "kills.txt"), "w") as f:
    for k in kills:
        f.write(f"{(k - loop_started) * 1e-9:.1f}\n")
report = json.load(open(os.path.join(out, "soak.json")))
# Overruns per second from the witness's log of the loop's own counter.
per_s = {}
with open(os.path.join(out, "witness.csv")) as f:
    for row in csv.DictReader(f):
        if row.get("overruns", "") == "":
            continue
        s = int(row["t_ns"]) // 1_000_000_000
        per_s[s] = max(per_s.get(s, 0), int(row["overruns"]))
secs = sorted(per_s)
rate = {s: per_s[s] - per_s[p] for p, s in zip(secs, secs[1:]) if s == p + 1}
near = {k // 1_000_000_000 + d for k in kills for d in (-1, 0, 1)}
near_r = [v for s, v in rate.items() if s in near]
away_r = [v for s, v in rate.items() if s not in near]
mean = lambda v: sum(v) / len(v) if v else 0.0
warm = [x for x in samples if in_loop(x[0])]


def rank_sum_z(a, b):
    """One-sided Mann-Whitney z for a > b, ties given mid-ranks and the variance corrected."""
    if not a or not b:
        return 0.0
    pooled = sorted((v, i < len(a)) for i, v in enumerate(a + b))
    ranks, ties, i = [0.0] * len(pooled), 0.0, 0
    while i < len(pooled):
        j = i
        while j + 1 < len(pooled) and pooled[j + 1][0] == pooled[i][0]:
            j += 1
        for k in range(i, j + 1):
            ranks[k] = (i + j) / 2.0 + 1.0
        t = j - i + 1
        ties += t ** 3 - t
        i = j + 1
    n1, n2 = len(a), len(b)
    n = n1 + n2
    u = sum(r for r, (_, in_a) in zip(ranks, pooled) if in_a) - n1 * (n1 + 1) / 2.0
    var = n1 * n2 / 12.0 * ((n + 1) - ties / (n * (n - 1)))
    return (u - n1 * n2 / 2.0) / var ** 0.5 if var > 0 else 0.0


near_kill_z = rank_sum_z(near_r, away_r)
# The same test with the kills' times moved halfway to the next kill, where nothing happens: its
# z is what the hypervisor's bursts alone give (near 0, a standard normal's spread) and shows the
# test's own calibration on this run.
mid = {(a + b) // 2_000_000_000 + d for a, b in zip(kills, kills[1:]) for d in (-1, 0, 1)}
placebo_z = rank_sum_z([v for s, v in rate.items() if s in mid],
                       [v for s, v in rate.items() if s not in mid and s not in near])
# The overrun rate in each whole second after the last kill (0: the kill's own second; the
# victim is restarted at once, so its arrival falls in the seconds after), each ranked against
# the other seconds: where in the kill-and-restart cycle any excess is. Checked (each z at most
# 3.09, as near a kill) once a run has 30 kills; a minute's six give each second no power.
kill_s = sorted(k // 1_000_000_000 for k in kills)
phase = {}
for s in rate:
    i = bisect.bisect_right(kill_s, s) - 1
    if i >= 0 and s - kill_s[i] < kill_every_s:
        phase[s] = s - kill_s[i]
by_phase = {}
for s, k in phase.items():
    by_phase.setdefault(k, []).append(rate[s])
after_kill = {str(k): {"overruns_per_s": mean(v), "seconds": len(v),
                       "rank_z": rank_sum_z(v, [rate[s] for s in phase if phase[s] != k])}
              for k, v in sorted(by_phase.items())} if not churn else {}
rss = [x[1] for x in warm]
fds = [x[2] for x in warm]
summary = {
    "minutes": duration_s / 60.0,
    "exit_code": poised.returncode,
    "cycles": report["cycles"],
    "monitor_kills": len(kills),
    "rss_kib_after_warmup": {"min": min(rss), "max": max(rss)} if rss else None,
    "rss_growth_kib": (max(rss) - min(rss)) if rss else None,
    "fds_after_warmup": sorted(set(fds)),
    "rss_growth_kib_by_mapping": dict(sorted(growth.items(), key=lambda kv: -abs(kv[1]))[:8]),
    "fd_changes_after_warmup": sum(1 for t, _, _ in fd_log if in_loop(t)),
    "samples_in_loop": len(warm),
    "telemetry_records_dropped": report.get("telemetry", {}).get("records_dropped"),
    "telemetry_events_dropped": report.get("telemetry", {}).get("events_dropped"),
    "record_dropped": report.get("record", {}).get("dropped"),
    "record_write_errors": report.get("record", {}).get("write_errors"),
    "overruns": report["overruns"],
    "overruns_per_s_near_kills": mean(near_r),
    "overruns_per_s_away": mean(away_r),
    "seconds_near_kills": len(near_r),
    "seconds_away": len(away_r),
    "overruns_near_kills_rank_z": near_kill_z,
    "overruns_halfway_rank_z": placebo_z,
    "overruns_by_second_after_kill": after_kill,
    "kill_intervals_s": {"min": min(b - a for a, b in zip(kills, kills[1:])) * 1e-9,
                         "max": max(b - a for a, b in zip(kills, kills[1:])) * 1e-9}
                        if len(kills) > 1 else None,
    "dds_domain": domain,
    "kill_every_s": kill_every_s,
    "kill_spread": spread,
    "rt_cpu": rt_cpu,
    "soak_cpus": soak_cpus,
    "heap_allocations_in_loop": report["heap_allocations_in_loop"],
}
checks = {
    "exit 0": poised.returncode == 0,
    "RSS within 1 MiB after warm-up": bool(rss) and max(rss) - min(rss) <= 1024,
    "open descriptors constant": len(set(fds)) == 1,
    "0 ring drops": summary["telemetry_records_dropped"] == 0 and summary["record_dropped"] == 0
                    and summary["telemetry_events_dropped"] == 0,
    # Overruns on this VM come from the hypervisor, at random and in bursts, so a mean compared
    # with a Poisson error fails healthy runs whenever a burst lands near a kill. "No higher" is
    # a one-sided rank test (Mann-Whitney) of the seconds near a kill against the seconds away,
    # failing at p < 0.001: a burst moves one rank, a loop that stalls at every kill moves all.
    "overruns/s near a kill no higher than away": bool(near_r) and bool(away_r) and
        near_kill_z <= 3.09,
    "witness saw the loop": len(rate) > duration_s / 2,
}
if len(kills) >= 30 and after_kill:
    checks["overruns/s in each second after a kill no higher than the rest"] = \
        max(v["rank_z"] for v in after_kill.values()) <= 3.09
if churn:
    # Monitors started twice a second load the machine as no use does: the rings' and the
    # loop's figures stay in the summary, unchecked.
    summary["unchecked_in_churn"] = ["0 ring drops", "overruns/s near a kill no higher than away"]
    for k in summary["unchecked_in_churn"]:
        del checks[k]
summary["checks"] = checks
print(json.dumps(summary, indent=1))
with open(os.path.join(out, "soak-summary.json"), "w") as f:
    json.dump(summary, f, indent=1)
if not all(checks.values()):
    print("soak: failed: " + ", ".join(k for k, v in checks.items() if not v), file=sys.stderr)
    sys.exit(1)
os.remove(os.path.join(out, "soak.rec"))  # about 110 MB a minute; the report keeps its counts
print("soak: all checks passed")
PY
