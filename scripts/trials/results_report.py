"""Writes docs/results.md (and docs/results/*.png) from the trial results.

Everything in the page is computed from the runs of this job: the tables,
the PI baselines picked from the grid, the acceptance checks (met or not),
the ratios against the PI. Nothing is typed in by hand, so the page stays
true when a controller changes: run `bash scripts/trials.sh` again.
"""
import datetime
import math
import os
import subprocess

import plot_log

# Acceptance of issue 4: the default controller of each sim profile on its
# default program. (bench, reference, controller id, limit, what the limit is)
ACCEPTANCE = [
    ("heater", "constant", "cmrac_rls", lambda b: 0.15, "RMS e_c <= 0.15 degC"),
    ("water_brake", "changing", "cmrac_rls", lambda b: 0.015 * b["full_scale"], "RMS e_c <= 1.5 % FS = 75 Nm"),
]
# The mission's goal: CMRAC RMS tracking error <= 0.5 x a tuned PI's on the noisy, changing brake.
# Two readings of "changing": an instant gain doubling, and a drift of the same size.
GOAL_BENCH, GOAL_REFERENCES, GOAL_CONTROLLER, GOAL_RATIO = "water_brake", ("gain_change", "gain_drift"), "cmrac_rls", 0.5


def fmt(v, digits=3):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "—"
    if v == 0:
        return "0"
    if abs(v) >= 1e5 or abs(v) < 1e-3:
        return f"{v:.{digits - 1}e}"
    return f"{v:.{digits}g}"


def max_abs_theta(summary):
    ranges = summary.get("parameter_ranges") or []
    values = [abs(x) for r in ranges for x in r if x is not None]
    return max(values) if values else None


def git_revision():
    try:
        rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], capture_output=True,
                               text=True).stdout.strip()
        return rev + (" (with uncommitted changes)" if dirty else "")
    except OSError:
        return "unknown"


def pick_pi(results, bench, ref, reference_activity):
    """The PI baselines of one bench and reference, from the grid:
    best = lowest RMS e_c; activity = lowest RMS e_c among the points whose
    actuator activity (RMS step per tick) is no larger than the default CMRAC's."""
    grid = [r for r in results.values() if r["run"].bench == bench and r["run"].reference == ref
            and r["run"].controller_id == "pi"]
    finite = [r for r in grid if math.isfinite(r["summary"]["rms_error"] or float("nan"))]
    best = min(finite, key=lambda r: r["summary"]["rms_error"]) if finite else None
    calm = [r for r in finite if reference_activity is not None and r["summary"]["u_step_rms"] <= reference_activity]
    activity = min(calm, key=lambda r: r["summary"]["rms_error"]) if calm else None
    return best, activity


def supervisor_cell(r):
    """The supervisor's verdict on the run: its first fault and the state it ended in."""
    sup = r["summary"]["supervisor"]
    raised = [(v["first_t_s"], k) for k, v in sup["classes"].items() if v["raised"] > 0]
    off = " (control detectors off)" if r["run"].form == "seed" else ""
    if not raised:
        return "no fault" + off
    t, cls = min(raised)
    return f"**{cls} at {t:g} s**, {sup['final_state']}{off}"


def row(r, label, units):
    s, m = r["summary"], r["log_metrics"]
    cells = [label, r["run"].form, "yes" if r["run"].dead_zone else "no", fmt(s["rms_error"]), fmt(m.get("rms_true")),
             fmt(s["max_abs_error"]), fmt(s["iae"]), fmt(100 * s["saturated_fraction"], 2), fmt(s["u_step_rms"]),
             fmt(max_abs_theta(s)), supervisor_cell(r)]
    if r["run"].late_from_s is not None:
        cells.insert(5, fmt(m.get("rms_late")))
    return "| " + " | ".join(cells) + " |"


def header(units, late_from_s):
    cols = ["controller", "form", "dead zone", f"RMS e_c [{units}]", f"RMS y_true − y_m [{units}]",
            f"max \\|e_c\\| [{units}]", f"IAE [{units}·s]", "saturated [% ticks]", "RMS Δu per tick", "max \\|θ\\|",
            "supervisor"]
    if late_from_s is not None:
        cols.insert(5, f"RMS e_c from {late_from_s:g} s [{units}]")
    return "| " + " | ".join(cols) + " |\n|" + "---|" * len(cols)


def figure(results, bench, fid, pis, docs_dir):
    """fid is "<controller>.<reference>", or pi_best / pi_activity.<reference>."""
    cid, ref = fid.split(".", 1)
    base_ref = ref[:-3] if ref.endswith("_dz") else ref
    if cid in ("pi_best", "pi_activity"):
        best, activity = pis[base_ref]
        r = best if cid == "pi_best" else activity
        if r is None:
            return None
    else:
        r = results.get((bench, fid))
        if r is None:
            raise KeyError(f"figures: no trial {bench}/{fid}")
    os.makedirs(os.path.join(docs_dir, "results"), exist_ok=True)
    name = f"{bench}_{fid.replace('.', '_')}.png"
    header_cols, cols = plot_log.read_log(r["log"])
    title = f"{bench}: {r['run'].label}{' + dead zone' if r['run'].dead_zone else ''}, reference '{base_ref}'"
    plot_log.combined_figure(header_cols, cols, title, os.path.join(docs_dir, "results", name),
                             r["summary"]["warmup_s"])
    return name, title


def write(plan, result_list, docs_dir, elapsed_s, plan_path):
    results = {(r["run"].bench, r["run"].id): r for r in result_list}
    lines = []
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    lines += ["# Results: the thesis's trials on the simulated benches", "",
              f"Generated by `bash scripts/trials.sh` from `{plan_path}` on {now}, commit {git_revision()}: "
              f"{len(result_list)} cmracd runs on the virtual clock in {elapsed_s:.1f} s wall. Do not edit by hand; "
              "run it again. Every number is the daemon's own run summary (after the profile's warm-up), except "
              "RMS y_true − y_m (the true tracking error, which only a simulation knows) and the late window, "
              "computed from the logged rows. RMS Δu is the actuator's RMS step per tick: what a controller "
              "feeds of the sensor noise to the valve or heater. max |θ| is the largest controller parameter "
              "magnitude seen (units of each law: per unit for the robust forms, raw for the seed forms).", ""]

    pis = {}
    for bench, b in plan.items():
        pis[bench] = {}
        for ref in b["config"]["references"]:
            default = results.get((bench, f"cmrac_rls.{ref}"))
            activity = default["summary"]["u_step_rms"] if default else None
            pis[bench][ref] = pick_pi(results, bench, ref, activity)

    supervised = [r for r in result_list if r["run"].form != "seed"]
    tripped = [r for r in supervised if r["summary"]["supervisor"]["faults_raised"] > 0]
    lines += ["## The supervisor on the trials (issue 8)", "",
              f"{len(supervised)} runs (robust forms and PIs) with the profiles' supervisor and its defaults; none has "
              "an injected fault, so any fault here is either a false trip or a controller that really failed. "
              f"{len(tripped)} raised a fault" + (":" if tripped else "."), ""]
    for r in tripped:
        dz = " with its dead zone" if r["run"].dead_zone else ""
        lines.append(f"- {r['run'].bench} / {r['run'].label}{dz} / reference '{r['run'].reference}': {supervisor_cell(r)}")
    lines += ["",
              "The seed forms run as the thesis ran them, with the supervisor's control detectors off "
              "(scripts/trials/trial_plan.py), so that their failures are reproduced rather than stopped; "
              "docs/supervisor.md.", ""]

    lines += ["## Acceptance (issue 4)", "",
              "| profile | default controller | reference | RMS e_c | target | met | PI, best of grid | "
              "PI, activity ≤ CMRAC's |", "|---|---|---|---|---|---|---|---|"]
    for bench, ref, cid, limit_of, what in ACCEPTANCE:
        b = plan[bench]["config"]
        r = results[(bench, f"{cid}.{ref}")]
        rms, limit = r["summary"]["rms_error"], limit_of(b)
        best, act = pis[bench][ref]
        lines.append(f"| {b['profile']} | {r['run'].label} | {ref} | {fmt(rms)} {b['units']} | {what} | "
                     f"{'**met**' if rms <= limit else '**not met**'} | "
                     f"{fmt(best['summary']['rms_error']) if best else '—'} {b['units']} ({best['run'].label if best else ''}) | "
                     f"{fmt(act['summary']['rms_error']) if act else '—'} {b['units']} ({act['run'].label if act else 'none'}) |")
    lines.append("")

    gb = plan[GOAL_BENCH]["config"]
    lines += ["## The product goal: CMRAC ≤ 0.5 × a tuned PI on the noisy, changing water brake", "",
              f"Ratio = CMRAC / PI; the goal is ≤ {GOAL_RATIO}. The default CMRAC-2 RLS of the profile against "
              "two PIs from the grid: the best RMS e_c, and the best whose actuator activity is no larger.", ""]
    for goal_ref in GOAL_REFERENCES:
        g = results[(GOAL_BENCH, f"{GOAL_CONTROLLER}.{goal_ref}")]
        best, act = pis[GOAL_BENCH][goal_ref]
        lines += [f"Reference '{goal_ref}': {gb['references'][goal_ref]['label']}.", "",
                  "| PI baseline | PI gains | metric | CMRAC | PI | ratio | met |", "|---|---|---|---|---|---|---|"]
        for name, p in (("best RMS e_c on the grid", best), ("best with activity ≤ CMRAC's", act)):
            if p is None:
                lines.append(f"| {name} | none on the grid | | | | | |")
                continue
            for metric, key, src in (("RMS e_c (measured, includes the 10 Nm sensor noise)", "rms_error", "summary"),
                                     ("RMS y_true − y_m (true tracking error)", "rms_true", "log_metrics"),
                                     (f"RMS e_c from {g['run'].late_from_s:g} s", "rms_late", "log_metrics"),
                                     (f"RMS y_true − y_m from {g['run'].late_from_s:g} s", "rms_true_late",
                                      "log_metrics")):
                c_v, p_v = g[src].get(key), p[src].get(key)
                ratio = c_v / p_v if c_v is not None and p_v else float("nan")
                lines.append(f"| {name} | {p['run'].label} | {metric} | {fmt(c_v)} | {fmt(p_v)} | {fmt(ratio)} | "
                             f"{'met' if ratio <= GOAL_RATIO else 'not met'} |")
            lines.append(f"| {name} | {p['run'].label} | RMS Δu per tick [V] | {fmt(g['summary']['u_step_rms'])} | "
                         f"{fmt(p['summary']['u_step_rms'])} | "
                         f"{fmt(g['summary']['u_step_rms'] / p['summary']['u_step_rms'])} | |")
        lines.append("")

    for bench, b in plan.items():
        c = b["config"]
        lines += [f"## {c['title']}", "", f"Profile `{c['profile']}`, {c['duration_s']:g} s per run.", ""]
        for ref, rc in c["references"].items():
            late = rc.get("late_from_s")
            lines += [f"### Reference '{ref}': {rc['label']}", "", header(c["units"], late)]
            for ctrl in c["controllers"]:
                for suffix in ("", "_dz"):
                    r = results.get((bench, f"{ctrl['id']}.{ref}{suffix}"))
                    if r:
                        lines.append(row(r, ctrl["label"], c["units"]))
            best, act = pis[bench][ref]
            if best:
                lines.append(row(best, f"PI, best of grid: {best['run'].label}", c["units"]))
            if act:
                lines.append(row(act, f"PI, activity ≤ CMRAC-RLS's: {act['run'].label}", c["units"]))
            lines.append("")
        lines += [f"PI grid: {c['pi']['grid']} ({len([r for r in result_list if r['run'].bench == bench and r['run'].controller_id == 'pi'])} runs); "
                  "the rows above are its best point and its best point whose RMS Δu does not exceed the default "
                  "CMRAC-RLS's on the same reference.", ""]
        lines += ["### Figures", ""]
        for fid in c.get("figures", []):
            made = figure(results, bench, fid, pis[bench], docs_dir)
            if made:
                lines += [f"![{made[1]}](results/{made[0]})", ""]
    path = os.path.join(docs_dir, "results.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    return path
