#!/usr/bin/env python3
"""The earliest time after a push's start at which any current-based detector could call it.

Reads a poise-campaign JSON written with --series (every trial's true supply currents, in ADC
counts, per channel per cycle) and, for a board with RC constant tau and white ADC noise sigma
(counts), computes per push the noise-free filtered change of every leg channel,

    s_c(k) = a s_c(k-1) + (1 - a) (u_c(k) - u_c(k0 - 1)),   a = exp(-T / tau),

and the SNR of the ideal matched filter (signal, onset and shape known) up to time t,

    SNR(t) = sqrt(sum_c sum_{k <= t} s_c(k)^2) / sigma.

The earliest time is the first t with SNR(t) >= z (a 50 % detection chance at that t). z = 5
keeps a matched filter tested every cycle of 10 min of quiet standing (6e5 tests) below one
false alarm in six such runs; z = 7.4 is the same for a GLR over the 10 channels' unknown
amplitudes (chi-square, 10 degrees of freedom). docs/estimation.md, "The bound".

usage: latency_bound.py SERIES.json [--sigma 0.58] [--taus 47,4.7,1,0] [--period-ms 1]
                        [--controller NAME]

The pushes are those of one controller (--controller, default the campaign's first), as a
campaign of several controllers meets each push once per controller; run the bound on `hold`,
which does not answer the push, so the currents are the push's alone.
"""
import argparse
import json
import math


def pct(xs, q):
    """Linear interpolation between the sorted values (as the campaign's summary)."""
    xs = sorted(xs)
    h = q * (len(xs) - 1)
    i = int(math.floor(h))
    return xs[i] if i + 1 >= len(xs) else xs[i] + (h - i) * (xs[i + 1] - xs[i])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("series_json")
    ap.add_argument("--sigma", type=float, default=0.58,
                    help="white noise per sample, counts (0.5 ADC noise + quantisation)")
    ap.add_argument("--taus", default="47,4.7,1,0", help="RC constants to compare, ms")
    ap.add_argument("--period-ms", type=float, default=1.0, help="sample period, ms")
    ap.add_argument("--waist", type=int, default=10, help="channel left out (not a leg)")
    ap.add_argument("--controller", help="whose trials (default: the campaign's first controller)")
    a = ap.parse_args()
    all_trials = json.load(open(a.series_json))["trials"]
    controller = a.controller or (all_trials[0]["controller"] if all_trials else None)
    trials = [t for t in all_trials
              if not t["quiet"] and "series" in t and t["controller"] == controller]
    if not trials:
        raise SystemExit("no pushed trial with a series: run poise-campaign with --series")
    imu = [t["imu"]["latency_ms"] for t in trials if t["imu"]["detected"]]
    print("%d pushes (controller %s); IMU-only detector p50 %.1f p95 %.1f ms" %
          (len(trials), controller, pct(imu, 0.5), pct(imu, 0.95)))
    for tau in [float(x) for x in a.taus.split(",")]:
        alpha = math.exp(-a.period_ms / tau) if tau > 0 else 0.0
        first = {5.0: [], 7.4: []}
        snr_at = {5: [], 10: [], 15: []}
        for t in trials:
            s = t["series"]
            ts, su = s["t_s"], s["supply_counts"]
            k0 = next(i for i, x in enumerate(ts) if x >= t["t_push_s"] - 1e-9)
            n = len(su[0])
            u0 = su[k0 - 1]
            v = [0.0] * n
            e = 0.0
            hit = {}
            for k in range(k0, min(len(ts), k0 + 300)):
                for c in range(n):
                    if c == a.waist:
                        continue
                    v[c] = alpha * v[c] + (1 - alpha) * (su[k][c] - u0[c])
                    e += v[c] * v[c]
                # As the campaign's latency: this sample's time after the push's start.
                dt_ms = (ts[k] - t["t_push_s"]) * 1e3
                snr = math.sqrt(e) / a.sigma
                for m in snr_at:
                    if len(snr_at[m]) < len(first[5.0]) + 1 and dt_ms >= m:
                        snr_at[m].append(snr)
                for z in first:
                    if z not in hit and snr >= z:
                        hit[z] = dt_ms
            for z in first:
                first[z].append(hit.get(z, 999.0))
        print("tau %5.1f ms: earliest (z 5) p50 %4.1f p95 %4.1f ms; (GLR, z 7.4) p50 %4.1f "
              "p95 %4.1f ms; SNR p50 at 5/10/15 ms: %s" %
              (tau, pct(first[5.0], 0.5), pct(first[5.0], 0.95), pct(first[7.4], 0.5),
               pct(first[7.4], 0.95),
               " / ".join("%.1f" % pct(snr_at[k], 0.5) for k in (5, 10, 15))))


if __name__ == "__main__":
    main()
