#!/usr/bin/python3
"""Compares cmracd's 1 kHz wake-up latency with cyclictest's on this machine
and writes docs/jitter.md.

    /usr/bin/python3 scripts/jitter/compare_jitter.py --cmracd build/tools/daemon/cmracd [--duration 60]

Both measure the same thing, the same way: a SCHED_FIFO thread pinned to one
CPU, memory locked, /dev/cpu_dma_latency held at 0, sleeping with
clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) to deadlines 1 ms apart, and
recording woke - deadline in 1 us bins. cyclictest's thread does nothing
else; cmracd's runs the water brake's whole tick (sim HAL read, robust
CMRAC-2, output chain, sim write) after each wake-up. Runs alternate
(cyclictest, cmracd, cyclictest, cmracd, ...) so that a disturbance of the
machine hits both. The goal: cmracd's jitter within 10 % of cyclictest's.
"""
import argparse
import datetime
import json
import os
import platform
import subprocess
import sys
import tempfile

BINS = 10000  # 1 us bins, as daemon/latency_histogram.hpp


def percentile(counts, total, q):
    """The smallest bin b with at least q of the samples at or below it (as LatencyHistogram)."""
    need, seen = q * total, 0
    for b, c in enumerate(counts):
        seen += c
        if seen >= need:
            return b
    return -1


def run_cyclictest(ticks, priority, cpu):
    cmd = ["cyclictest", "-m", "-p", str(priority), "-i", "1000", "-l", str(ticks), "-a", str(cpu), "-t", "1",
           "-q", "-h", str(BINS)]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"compare_jitter: cyclictest failed ({p.returncode}): {p.stderr.strip()}")
    counts, stats = [0] * BINS, {}
    for line in p.stdout.splitlines():
        if line.startswith("#"):
            for key in ("Total", "Min Latencies", "Avg Latencies", "Max Latencies", "Histogram Overflows"):
                if line.startswith(f"# {key}:"):
                    stats[key] = int(line.split(":")[1].split()[0])
            continue
        parts = line.split()
        if len(parts) == 2 and parts[0].isdigit():
            b = int(parts[0])
            if b < BINS:
                counts[b] = int(parts[1])
    total = stats.get("Total", sum(counts))
    return {"samples": total, "mean": float(stats.get("Avg Latencies", 0)), "p50": percentile(counts, total, 0.5),
            "p99": percentile(counts, total, 0.99), "p99_9": percentile(counts, total, 0.999),
            "max": float(stats.get("Max Latencies", 0)), "overflows": stats.get("Histogram Overflows", 0)}


def run_cmracd(cmracd, duration_s, priority, cpu):
    with tempfile.TemporaryDirectory() as d:
        summary = os.path.join(d, "summary.json")
        rt = json.dumps({"priority": priority, "lock_memory": True, "cpu": cpu, "cpu_dma_latency_us": 0})
        cmd = [cmracd, "--config", "config/profiles/water_brake_sim.yaml", "--clock", "real", "--duration",
               str(duration_s), "--summary", summary, "--set", f"loop.realtime={rt}",
               # Measured here is every wake-up, late ones included: the supervisor's overrun
               # detector would (rightly) end the run in FAULT at the first stall.
               "--set", "supervisor.overrun={enabled: false}"]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"compare_jitter: cmracd failed ({p.returncode}): {p.stderr.strip()}")
        with open(summary) as f:
            return json.load(f)["wake_up_latency_us"]


def edge(v):
    """A percentile's upper bin edge in µs; None (cmracd's overflow bin) is >= 10 ms."""
    return "≥ 10000" if v is None else f"< {v + 1}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cmracd", required=True)
    ap.add_argument("--duration", type=float, default=60.0, help="seconds per run (1000 wake-ups each)")
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--priority", type=int, default=80)
    ap.add_argument("--cpu", type=int, default=max(0, (os.cpu_count() or 1) - 1))
    ap.add_argument("--out", default="docs/jitter.md")
    a = ap.parse_args()
    ticks = int(round(a.duration * 1000))
    rows = []
    for k in range(a.rounds):
        c = run_cyclictest(ticks, a.priority, a.cpu)
        print(f"round {k + 1}: cyclictest mean {c['mean']} us, p99 {edge(c['p99'])} us, max {c['max']} us", flush=True)
        m = run_cmracd(a.cmracd, a.duration, a.priority, a.cpu)
        print(f"round {k + 1}: cmracd     mean {m['mean']:.1f} us, p99 {edge(m['p99'])} us, max {m['max']:.1f} us",
              flush=True)
        rows.append((c, m))

    def total(key, which):
        return [r[which][key] for r in rows]

    kernel = platform.release()
    preempt = subprocess.run(["uname", "-v"], capture_output=True, text=True).stdout.strip()
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    lines = ["# Wake-up jitter at 1 kHz: cmracd against cyclictest", "",
             f"Generated by `bash scripts/jitter.sh` on {now}: kernel {kernel} ({preempt}), {os.cpu_count()} CPUs, "
             f"SCHED_FIFO priority {a.priority} on CPU {a.cpu}, memory locked, `/dev/cpu_dma_latency` = 0, "
             f"{a.rounds} alternating rounds of {a.duration:g} s ({ticks} wake-ups) each. "
             "Latency = woke − deadline of an absolute `clock_nanosleep`, in 1 µs bins; pN = the bin below which "
             "N % of the wake-ups fall (upper edge). cyclictest's thread only sleeps; cmracd's runs the water "
             "brake's whole tick (sim HAL, robust CMRAC-2, output chain) after each wake-up. Do not edit by hand.",
             "", "| round | tool | samples | mean [µs] | p50 [µs] | p99 [µs] | p99.9 [µs] | max [µs] |",
             "|---|---|---|---|---|---|---|---|"]
    for k, (c, m) in enumerate(rows):
        lines.append(f"| {k + 1} | cyclictest | {c['samples']} | {c['mean']:.0f} | {edge(c['p50'])} | {edge(c['p99'])} | "
                     f"{edge(c['p99_9'])} | {c['max']:.0f} |")
        lines.append(f"| {k + 1} | cmracd | {m['samples']} | {m['mean']:.1f} | {edge(m['p50'])} | {edge(m['p99'])} | "
                     f"{edge(m['p99_9'])} | {m['max']:.1f} |")
    lines += ["", "| statistic (all rounds) | cyclictest | cmracd | cmracd / cyclictest | within 10 % |", "|---|---|---|---|---|"]
    for key, label, agg in (("mean", "mean", lambda v: sum(v) / len(v)), ("p99", "p99 (upper edge)", max),
                            ("p99_9", "p99.9 (upper edge)", max), ("max", "max", max)):
        # An overflowing percentile (None) counts as the histogram's top, 10 ms.
        cv = agg([10000 if v is None else v for v in total(key, 0)])
        mv = agg([10000 if v is None else v for v in total(key, 1)])
        if key in ("p99", "p99_9"):
            cv, mv = cv + 1, mv + 1
        ratio = mv / cv if cv else float("nan")
        lines.append(f"| {label} [µs] | {cv:.1f} | {mv:.1f} | {ratio:.2f} | {'yes' if ratio <= 1.10 else 'no'} |")
    lines += ["", "Overruns (a tick that began after the next deadline): " +
              ", ".join(str(m.get('overruns', 0)) for _, m in rows) + " in cmracd's rounds.", ""]
    with open(a.out, "w") as f:
        f.write("\n".join(lines))
    print(f"compare_jitter: wrote {a.out}")


if __name__ == "__main__":
    main()
