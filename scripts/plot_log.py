#!/usr/bin/python3
"""Turns a cmracd CSV log into PNG figures like the thesis's (seed ch. 4-5):
r, y_m and y; u; e_c and e_i; controller parameters; identifier estimates.

    /usr/bin/python3 scripts/plot_log.py LOG.csv [--out DIR] [--title TEXT]

Uses Debian's python3-matplotlib (run with /usr/bin/python3: a pyenv or
venv python does not see Debian's packages). Columns are found by the
header names the daemon writes (daemon/csv_log_writer.cpp): t, r, ym, y, u,
y_true (sim), e_c, e_i, then the parameter, estimate and closed-loop-error
columns between adaptation_error and saturated.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display on a bench PC or in CI
import matplotlib.pyplot as plt  # noqa: E402

FIXED = {"t", "r", "ym", "y", "u", "y_true", "u_command", "e_c", "e_i", "adaptation_error",
         "saturated", "rate_limited", "control_flags", "supervisor_state", "active_faults"}


def read_log(path):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        try:
            header = next(reader)
        except StopIteration:
            sys.exit(f"{path}: empty file")
        cols = {name: [] for name in header}
        for line_no, row in enumerate(reader, start=2):
            if len(row) != len(header):
                sys.exit(f"{path}:{line_no}: {len(row)} fields, header has {len(header)}")
            for name, value in zip(header, row):
                try:
                    cols[name].append(float(value))
                except ValueError:
                    sys.exit(f"{path}:{line_no}: column {name}: '{value}' is not a number")
    for need in ("t", "r", "ym", "y", "u"):
        if need not in cols:
            sys.exit(f"{path}: no column '{need}' (is this a cmracd log?)")
    return header, cols


def groups(header):
    """Splits the variable columns into parameters, estimates and closed-loop errors by prefix."""
    variable = [h for h in header if h not in FIXED]
    estimates = [h for h in variable if h.startswith("est_") or h.startswith("theta_hat")]
    errors = [h for h in variable if h.startswith("e_") and h not in estimates]
    params = [h for h in variable if h not in estimates and h not in errors]
    return params, estimates, errors


def combined_figure(header, c, title, path, warmup_s=0.0):
    """One PNG of four stacked panels, the layout of the thesis's figures:
    r, y_m and y; u; e_c (and e_i); controller parameters (normalized to their
    final value where it is not zero, so that parameters of different units
    share an axis)."""
    t = c["t"]
    params, _, _ = groups(header)
    fig, axes = plt.subplots(4, 1, figsize=(9, 8.5), sharex=True)
    ax = axes[0]
    ax.plot(t, c["r"], label="r", lw=0.7)
    ax.plot(t, c["ym"], label="y_m", lw=1.1)
    ax.plot(t, c["y"], label="y (measured)", lw=0.6, alpha=0.7)
    if "y_true" in c:
        ax.plot(t, c["y_true"], label="y (true)", lw=0.7, ls="--")
    ax.legend(loc="best", fontsize=7)
    ax.set_title(title, fontsize=9)
    axes[1].plot(t, c["u"], lw=0.6, label="u applied")
    axes[1].legend(loc="best", fontsize=7)
    axes[2].plot(t, c["e_c"], lw=0.6, label="e_c = y - y_m")
    if "e_i" in c and any(v != 0.0 for v in c["e_i"]):
        axes[2].plot(t, c["e_i"], lw=0.6, label="e_i")
    axes[2].legend(loc="best", fontsize=7)
    if warmup_s > 0:
        # The start-up transient before the warm-up would set the scale; show what is measured.
        axes[2].axvline(warmup_s, color="grey", lw=0.5, ls=":")
        after = [e for tt, e in zip(t, c["e_c"]) if tt >= warmup_s and e == e]
        if after:
            lo, hi = min(after), max(after)
            pad = 0.1 * (hi - lo) if hi > lo else 1.0
            axes[2].set_ylim(lo - pad, hi + pad)
    ax = axes[3]
    for col in params:
        v = c[col]
        scale = v[-1] if v and v[-1] != 0.0 else 1.0
        ax.plot(t, [x / scale for x in v], lw=0.8, label=f"{col} / {scale:.4g}")
    if params:
        ax.legend(loc="best", fontsize=7)
    ax.set_xlabel("t [s]")
    for a in axes:
        a.tick_params(labelsize=7)
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=72)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log")
    ap.add_argument("--out", default=None, help="output folder (default: next to the log)")
    ap.add_argument("--title", default=None)
    a = ap.parse_args()
    header, c = read_log(a.log)
    out = a.out or os.path.splitext(a.log)[0] + "_plots"
    os.makedirs(out, exist_ok=True)
    title = a.title or os.path.basename(a.log)
    t = c["t"]
    params, estimates, errors = groups(header)

    figures = []

    fig, ax = plt.subplots(figsize=(10, 4))
    ax.plot(t, c["r"], label="r", lw=0.8)
    ax.plot(t, c["ym"], label="y_m", lw=1.2)
    ax.plot(t, c["y"], label="y (measured)", lw=0.8, alpha=0.8)
    if "y_true" in c:
        ax.plot(t, c["y_true"], label="y (true, sim)", lw=0.8, ls="--")
    ax.set_xlabel("t [s]")
    ax.legend(loc="best")
    ax.set_title(f"{title}: reference, reference model and output")
    figures.append(("tracking", fig))

    fig, ax = plt.subplots(figsize=(10, 3))
    ax.plot(t, c["u"], label="u applied", lw=0.8)
    if "u_command" in c:
        ax.plot(t, c["u_command"], label="u command", lw=0.6, alpha=0.7)
    ax.set_xlabel("t [s]")
    ax.legend(loc="best")
    ax.set_title(f"{title}: control law")
    figures.append(("control", fig))

    fig, ax = plt.subplots(figsize=(10, 3))
    ax.plot(t, c["e_c"], label="e_c = y - y_m", lw=0.8)
    if "e_i" in c and any(v != 0.0 for v in c["e_i"]):
        ax.plot(t, c["e_i"], label="e_i = y_i - y", lw=0.8)
    ax.set_xlabel("t [s]")
    ax.legend(loc="best")
    ax.set_title(f"{title}: control and identification errors")
    figures.append(("errors", fig))

    for name, cols in (("parameters", params), ("estimates", estimates), ("closed_loop_errors", errors)):
        if not cols:
            continue
        fig, ax = plt.subplots(figsize=(10, 3))
        for col in cols:
            ax.plot(t, c[col], label=col, lw=0.8)
        ax.set_xlabel("t [s]")
        ax.legend(loc="best")
        ax.set_title(f"{title}: {name.replace('_', ' ')}")
        figures.append((name, fig))

    for name, fig in figures:
        fig.tight_layout()
        path = os.path.join(out, f"{name}.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        print(path)


if __name__ == "__main__":
    main()
