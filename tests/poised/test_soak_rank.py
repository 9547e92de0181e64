#!/usr/bin/env python3
"""scripts/soak.sh's rank test of overruns near a monitor's kill against away from it, read from
the script itself: its z against an exact permutation test, its false verdicts on bursty
overruns with no effect of the kills (the hypervisor's, on this VM), and that it finds a loop
that overruns at every kill. Seeded: the same verdicts every run."""
import itertools
import math
import random
import re
import sys

soak = open(sys.argv[1]).read()
m = re.search(r"^def rank_sum_z\(a, b\):\n(?:(?:    .*)?\n)+", soak, re.M)
assert m, "scripts/soak.sh has no rank_sum_z"
ns = {}
exec(m.group(0), ns)
rank_sum_z = ns["rank_sum_z"]
failed = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failed.append(what)


def poisson(rng, lam):
    limit, k, p = math.exp(-lam), 0, 1.0
    while True:
        p *= rng.random()
        if p < limit:
            return k
        k += 1


def normal_p(z):
    return 0.5 * math.erfc(z / math.sqrt(2))


# 1. Against the exact one-sided permutation p on small samples with ties.
rng = random.Random(3)
worst = 0.0
for _ in range(6):
    a = [poisson(rng, 4) for _ in range(6)]
    b = [poisson(rng, 3) for _ in range(9)]
    z0 = rank_sum_z(a, b)
    pooled, hits, total = a + b, 0, 0
    for idx in itertools.combinations(range(len(pooled)), len(a)):
        chosen = set(idx)
        aa = [pooled[i] for i in idx]
        bb = [pooled[i] for i in range(len(pooled)) if i not in chosen]
        total += 1
        hits += rank_sum_z(aa, bb) >= z0 - 1e-12
    worst = max(worst, abs(normal_p(z0) - hits / total))
check(worst < 0.04, f"z's normal p within 0.04 of the exact permutation p (worst {worst:.3f})")


# 2. Overruns per second as on this VM: Poisson, with bursts of 1-4 s; kills every 10 s.
def run(seconds, per_kill, rng, every_second=False):
    x = [poisson(rng, 3.0) for _ in range(seconds)]
    s = 0
    while s < seconds:
        if rng.random() < 0.02:
            n = rng.randint(1, 4)
            for q in range(s, min(seconds, s + n)):
                x[q] += poisson(rng, 8.0)
            s += n
        else:
            s += 1
    kills = list(range(10 + rng.randint(0, 9), seconds - 1, 10))
    for k in kills:
        for d in ((-1, 0, 1) if every_second else (rng.choice((-1, 0, 1)),)):
            x[k + d] += poisson(rng, per_kill) if per_kill else 0
    near = {k + d for k in kills for d in (-1, 0, 1)}
    return rank_sum_z([x[s] for s in range(seconds) if s in near],
                      [x[s] for s in range(seconds) if s not in near]) > 3.09


rng = random.Random(11)
false_1min = sum(run(60, 0, rng) for _ in range(2000))
check(false_1min <= 8, f"no effect, one minute: {false_1min} of 2000 runs fail (p 0.001: 2)")
false_60 = sum(run(3600, 0, rng) for _ in range(60))
check(false_60 == 0, f"no effect, sixty minutes: {false_60} of 60 runs fail")
found_60 = sum(run(3600, 1.0, rng) for _ in range(60))
check(found_60 >= 35, f"one overrun more at every kill, sixty minutes: {found_60} of 60 found")
# A minute has six kills: a loop that overruns more in every second around each is found; one
# that overruns in one of those seconds only is mostly not (the hour is the measurement).
found_1min = sum(run(60, 10.0, rng, every_second=True) for _ in range(200))
check(found_1min >= 150, f"ten more in each second around every kill, one minute: {found_1min} of 200 found")
one_second = sum(run(60, 20.0, rng) for _ in range(200))
print(f"info twenty more in one second at every kill, one minute: {one_second} of 200 found")
sys.exit(1 if failed else 0)
