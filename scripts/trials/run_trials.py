#!/usr/bin/python3
"""Runs the thesis's trials (config/trials/thesis_trials.yaml) on the built
cmracd and writes docs/results.md with its figures (docs/results/*.png).

    /usr/bin/python3 scripts/trials/run_trials.py --cmracd build/trials/daemon/cmracd

Every trial is a cmracd run on the virtual clock with --log and --summary;
the table numbers are the daemon's own summary (after each profile's
warm-up) plus, from the log, the true tracking error y_true - y_m that only
a simulation can know. A trial that cannot run (a configuration error, a
crash) stops the whole job with its message: the plan must be fixed, not
skipped. Needs Debian's python3-yaml and python3-matplotlib (--check: only
python3-yaml).
"""
import argparse
import concurrent.futures
import json
import math
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

import trial_plan  # noqa: E402  (plot_log and results_report, which need matplotlib, load only for a full run)


def run_one(cmracd, run, out_dir):
    stem = os.path.join(out_dir, run.bench, run.id.replace("[", "_").replace("]", "_").replace(",", "_"))
    log, summary = stem + ".csv", stem + ".json"
    cmd = [cmracd, "--config", run.profile, "--clock", "virtual", "--duration", str(run.duration_s), "--log", log,
           "--summary", summary] + run.set_arguments()
    p = subprocess.run(cmd, capture_output=True, text=True)
    # 3: the supervisor raised a fault (docs/supervisor.md): a result, shown in the tables.
    if p.returncode not in (0, 3):
        raise RuntimeError(f"trial {run.bench}/{run.id}: cmracd exited {p.returncode}\n{p.stderr}\ncommand: {cmd}")
    with open(summary) as f:
        s = json.load(f)
    if (p.returncode == 3) != (s["supervisor"]["faults_raised"] > 0 or s["supervisor"]["final_state"] == "FAULT"):
        raise RuntimeError(f"trial {run.bench}/{run.id}: exit {p.returncode} disagrees with the summary's faults")
    return {"run": run, "summary": s, "log": log, "log_metrics": log_metrics(log, s["warmup_s"], run)}


def check_one(cmracd, run):
    """The trial's configuration is valid: cmracd --check-config exits 0."""
    cmd = [cmracd, "--config", run.profile, "--check-config"] + run.set_arguments()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"trial {run.bench}/{run.id}: invalid configuration (exit {p.returncode})\n{p.stderr}")


def log_metrics(path, warmup_s, run):
    """RMS of the true tracking error y_true - y_m after the warm-up, and of e_c
    from the reference's late window, over the logged (decimated) rows."""
    import plot_log  # scripts/plot_log.py

    header, c = plot_log.read_log(path)
    t, ym, yt, ec = c["t"], c["ym"], c.get("y_true"), c["e_c"]
    # The last row is the orderly stop's (the safe value at t = the duration), not a tick.
    ticks = len(t) - 1 if t and t[-1] >= run.duration_s - 1e-9 else len(t)
    t, ym, ec = t[:ticks], ym[:ticks], ec[:ticks]
    yt = yt[:ticks] if yt else yt
    late = run.late_from_s

    def rms(values):
        v = [x for x in values if math.isfinite(x)]
        return math.sqrt(sum(x * x for x in v) / len(v)) if v else float("nan")

    out = {"rows": len(t)}
    if yt:
        out["rms_true"] = rms([yt[i] - ym[i] for i in range(len(t)) if t[i] >= warmup_s])
    if late is not None:
        out["rms_late"] = rms([ec[i] for i in range(len(t)) if t[i] >= late])
        if yt:
            out["rms_true_late"] = rms([yt[i] - ym[i] for i in range(len(t)) if t[i] >= late])
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cmracd", required=True)
    ap.add_argument("--plan", default="config/trials/thesis_trials.yaml")
    ap.add_argument("--out", default="out/trials", help="logs and summaries")
    ap.add_argument("--docs", default="docs", help="where results.md and results/ go")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--check", action="store_true",
                    help="only validate every trial's configuration (cmracd --check-config); no runs, no plots")
    a = ap.parse_args()

    try:
        plan = trial_plan.load_plan(a.plan)
    except (trial_plan.PlanError, OSError) as e:
        sys.exit(f"run_trials: {e}")
    runs = [r for b in plan.values() for r in b["runs"]]
    if a.check:
        with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
            for f in [pool.submit(check_one, a.cmracd, r) for r in runs]:
                try:
                    f.result()
                except RuntimeError as e:
                    sys.exit(f"run_trials: {e}")
        print(f"run_trials: all {len(runs)} trial configurations are valid")
        return
    import results_report  # needs matplotlib
    for b in plan:
        os.makedirs(os.path.join(a.out, b), exist_ok=True)
    start = time.monotonic()
    results = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futures = [pool.submit(run_one, a.cmracd, r, a.out) for r in runs]
        for f in concurrent.futures.as_completed(futures):
            try:
                results.append(f.result())
            except RuntimeError as e:
                pool.shutdown(cancel_futures=True)
                sys.exit(f"run_trials: {e}")
    elapsed = time.monotonic() - start
    # In the plan's order, not the order the runs finished in: the report's
    # lists must not change between two runs of the same commit.
    order = {id(r): i for i, r in enumerate(runs)}
    results.sort(key=lambda res: order.get(id(res["run"]), len(runs)))
    print(f"run_trials: {len(results)} runs in {elapsed:.1f} s")
    path = results_report.write(plan, results, a.docs, elapsed, a.plan)
    print(f"run_trials: wrote {path}")


if __name__ == "__main__":
    main()
