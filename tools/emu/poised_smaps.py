#!/usr/bin/env python3
"""Resident and locked memory of a running poised, by mapping (/proc/PID/smaps), 3 s into a
5 s run: python3 tools/emu/poised_smaps.py hw|sim [poised flags]. hw runs against poise-emu."""
import subprocess, sys, time, os, re, collections, tempfile
sys.path.insert(0, "tools/emu")
import poised_on_emu as p
tmp = tempfile.mkdtemp()
link = os.path.join(tmp, "links"); cfg = p.write_configs(tmp, link)
driver = sys.argv[1]
emu = None
if driver == "hw":
    emu = subprocess.Popen(["build/bin/poise-emu", "--config", "config/tigerbot.yaml", "--link-dir", link, "--duration", "12"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    for l in emu.stdout:
        if l.strip() == "ready": break
extra = sys.argv[2:]
pp = subprocess.Popen(["build/bin/poised", "--config", cfg, "--driver", driver, "--duration", "5"] + extra, stderr=subprocess.DEVNULL)
time.sleep(3)
agg = collections.Counter(); lck = collections.Counter(); name = None
for line in open(f"/proc/{pp.pid}/smaps"):
    if re.match(r"^[0-9a-f]+-[0-9a-f]+ ", line):
        parts = line.split(); name = parts[5] if len(parts) > 5 else "[anon]"
        name = os.path.basename(name)
    elif line.startswith("Rss:"): agg[name] += int(line.split()[1])
    elif line.startswith("Locked:"): lck[name] += int(line.split()[1])
st = open(f"/proc/{pp.pid}/status").read()
print("smaps Locked total kB", sum(lck.values())); print(re.findall(r"^(VmRSS|VmLck|Threads):\s+(.*)$", st, re.M))
for n, kb in agg.most_common(14): print(f"{kb:8d} kB rss {lck[n]:8d} kB locked  {n}")
pp.wait()
if emu: emu.terminate(); emu.wait()
