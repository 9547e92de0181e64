#!/usr/bin/env python3
"""What delays poised's loop around a soak's monitor kills (docs/faults.md, the soak).

  soak_trace.py sample OUT.jsonl SECONDS
      Every 20 ms: each interrupt's and softirq's count on the RT CPU (rt.cpu 1), and the pid
      of the soak's restarted monitor (the poise-monitor with --domain and without --csv), so
      that each restart is timed. CLOCK_MONOTONIC, as perf's -k CLOCK_MONOTONIC. Run it off the
      RT CPU (taskset -c 0) beside scripts/soak.sh.
  soak_trace.py analyze OUT.jsonl PERF.txt RT_TID [IRQ]
      PERF.txt: `perf script -F comm,pid,tid,cpu,time,event,trace` of
      `perf record -a -k CLOCK_MONOTONIC -e sched:sched_switch -e sched:sched_wakeup`. Prints,
      per quarter second after a restart (mean over restarts): the CPU time of every thread of
      the process RT_TID belongs to, the loop's wake-ups later than 0.9 ms after their deadline
      and, per second, what ran on the RT CPU at those deadlines; then those late wake-ups
      around each rise of interrupt IRQ (a /proc/interrupts line, "31:virtio0-stats"), every
      other one apart, in 100 ms bins.
"""
import bisect, collections, json, os, re, sys, time

RT_CPU = 1


def sample(out_path, seconds):
    mono = lambda: time.clock_gettime_ns(time.CLOCK_MONOTONIC)
    col = 1 + RT_CPU

    def counts(path, prefix, skip_first=True):
        d = {}
        with open(path) as f:
            if skip_first:
                next(f)
            for line in f:
                p = line.split()
                if len(p) <= col:
                    continue
                key = p[0].rstrip(":")
                if key.isdigit():
                    key += ":" + p[-1]
                try:
                    d[prefix + key] = int(p[col])
                except ValueError:
                    pass
        return d

    def victims():
        v = []
        for pid in os.listdir("/proc"):
            if not pid.isdigit():
                continue
            try:
                cmd = open(f"/proc/{pid}/cmdline", "rb").read().split(b"\0")
            except OSError:
                continue
            if cmd and cmd[0].endswith(b"poise-monitor") and b"--csv" not in cmd \
                    and b"--domain" in cmd:
                v.append(int(pid))
        return sorted(v)

    end = time.monotonic() + seconds
    last, k = None, 0
    with open(out_path, "w") as out:
        while time.monotonic() < end:
            rec = {"t": mono()}
            rec.update(counts("/proc/interrupts", ""))
            rec.update(counts("/proc/softirqs", "softirq:"))
            if k % 2 == 0:
                v = victims()
                if v != last:
                    rec["victims"] = v
                    last = v
            out.write(json.dumps(rec) + "\n")
            k += 1
            time.sleep(0.02)


def analyze(samples_path, perf_path, rt_tid, irq=None):
    recs = [json.loads(line) for line in open(samples_path)]
    restarts, last = [], None
    for r in recs:
        if "victims" in r:
            v = r["victims"]
            if last and v and v[-1] not in last:
                restarts.append(r["t"] * 1e-9)
            if v:
                last = v
    irq_t = [(a["t"] + b["t"]) * 0.5e-9 for a, b in zip(recs, recs[1:])
             if irq and b.get(irq, 0) > a.get(irq, 0)]
    pat = re.compile(r"^\s*(.*?)\s+(\d+)/(\d+)\s+\[(\d+)\]\s+([\d.]+):\s+(\S+):\s*(.*)$")
    pid, names = None, {}
    on, wakes, sw_rt = {}, [], []
    cpu_time = collections.defaultdict(collections.Counter)
    span = max(b - a for a, b in zip(restarts, restarts[1:])) if len(restarts) > 1 else 10.0
    B = 4

    def phase(t):
        i = bisect.bisect_right(restarts, t) - 1
        return t - restarts[i] if i >= 0 and t - restarts[i] < span else None

    with open(perf_path) as f:  # the process RT_TID belongs to
        for line in f:
            m = pat.match(line)
            if m and m.group(3) == rt_tid:
                pid = m.group(2)
                break
    for line in open(perf_path):
        m = pat.match(line)
        if not m:
            continue
        comm, p, tid, cpu, t, event, rest = m.groups()
        t, cpu = float(t), int(cpu)
        if p == pid:
            names[tid] = comm + ("-RT" if tid == rt_tid else "")
        if event == "sched:sched_switch":
            nxt = re.search(r"next_comm=(.*?) next_pid=(\d+)", rest)
            prev = on.get(cpu)
            if prev and prev[1] in names:
                ph = phase(prev[0])
                if ph is not None:
                    cpu_time[names[prev[1]]][int(ph * B)] += t - prev[0]
            on[cpu] = (t, nxt.group(2))
            if cpu == RT_CPU:
                sw_rt.append((t, nxt.group(1)))
        elif event == "sched:sched_wakeup" and f"pid={rt_tid} " in rest:
            wakes.append(t)
    # The deadlines: the loop's grid of whole periods (1 ms), from the median wake-up phase.
    grid = sorted((w * 1000) % 1.0 for w in wakes)[len(wakes) // 2] / 1000
    swt = [s[0] for s in sw_rt]
    late, running = [], collections.defaultdict(collections.Counter)
    for a, b in zip(wakes, wakes[1:]):
        deadline = grid + (round((a - grid) * 1000) + 1) * 1e-3
        if b - deadline > 0.9e-3:
            late.append(b)
            ph = phase(b)
            i = bisect.bisect_right(swt, deadline) - 1
            if ph is not None:
                running[int(ph)][sw_rt[i][1] if i >= 0 else "?"] += 1
    bins = int(span * B)
    n = collections.Counter()
    for k in restarts:
        for b in range(bins):
            if wakes[0] <= k + b / B and k + (b + 1) / B <= wakes[-1]:
                n[b] += 1
    print(f"restarts {len(restarts)}, loop wake-ups {len(wakes)}, "
          f"later than 0.9 ms: {len(late)} in {wakes[-1] - wakes[0]:.0f} s")
    print("ms of CPU per quarter second after a restart, mean over restarts:")
    print(f"{'from (s)':14s} " + " ".join(f"{b / B:5.2f}" for b in range(bins)))
    for name in sorted(cpu_time, key=lambda k: -sum(cpu_time[k].values())):
        print(f"{name[:14]:14s} " +
              " ".join(f"{cpu_time[name][b] * 1e3 / max(1, n[b]):5.1f}" for b in range(bins)))
    lb = collections.Counter(int(phase(t) * B) for t in late if phase(t) is not None)
    print(f"{'late wake-ups':14s} " + " ".join(f"{lb[b] / max(1, n[b]):5.2f}" for b in range(bins)))
    for s in range(int(span)):
        tot = sum(lb[s * B + j] for j in range(B))
        print(f"second {s}: {tot / max(1, n[s * B]):.2f} late wake-ups a second; running on the "
              f"RT CPU at their deadlines: {dict(running[s].most_common(4))}")
    if irq:
        for parity in (0, 1):
            h, m = collections.Counter(), 0
            for i, e in enumerate(irq_t):
                if i % 2 != parity or e - 1 < wakes[0] or e + 2 > wakes[-1]:
                    continue
                m += 1
                for t in late[bisect.bisect_left(late, e - 1):bisect.bisect_left(late, e + 2)]:
                    h[int((t - e + 1) * 10)] += 1
            print(f"{irq} rises {parity}, {parity + 2}, {parity + 4}, ... ({m}): late wake-ups per rise, 100 ms bins "
                  "from -1 s to +2 s:\n  " + " ".join(f"{h[c] / max(1, m):.2f}" for c in range(30)))


def usage_error(reason):
    """Bad arguments: the reason and the usage on stderr, exit 2 (as every poise program)."""
    print(f"soak_trace.py: {reason}\n\n{__doc__}", file=sys.stderr)
    sys.exit(2)


if __name__ == "__main__":
    if len(sys.argv) == 2 and sys.argv[1] in ("-h", "--help"):
        print(__doc__)
    elif len(sys.argv) == 4 and sys.argv[1] == "sample":
        try:
            seconds = float(sys.argv[3])
        except ValueError:
            usage_error(f"sample: SECONDS: not a number: {sys.argv[3]!r}")
        if not seconds > 0:
            usage_error(f"sample: SECONDS: must be above 0, got {sys.argv[3]}")
        sample(sys.argv[2], seconds)
    elif len(sys.argv) in (5, 6) and sys.argv[1] == "analyze":
        analyze(sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5] if len(sys.argv) == 6 else None)
    else:
        usage_error("expected sample OUT.jsonl SECONDS or analyze OUT.jsonl PERF.txt RT_TID [IRQ]")
