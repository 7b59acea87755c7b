"""The trial plan: config/trials/thesis_trials.yaml expanded into runs.

A run is one cmracd invocation: a base profile, --set overrides and a
duration. Every bench gets, for every reference:
  - each controller as given ("<id>.<reference>"),
  - each controller with its dead zone, when it has one ("<id>.<reference>_dz"),
  - every point of the PI grid ("pi[<point>].<reference>").
"""
import itertools
import json
import re

import yaml

# A PI template value such as "{kp} / {ti}" becomes a number after the grid
# point is substituted; only digits, signs, dots, exponents, * / + - ( ) and
# spaces may remain, so the evaluation can run nothing but arithmetic.
_ARITHMETIC = re.compile(r"^[0-9eE.+\-*/() ]+$")


class PlanError(Exception):
    pass


class Run:
    def __init__(self, bench, trial_id, reference, controller_id, label, form, dead_zone, profile, duration_s, sets,
                 pi_point=None, late_from_s=None):
        self.bench = bench
        self.id = trial_id                # "<controller>.<reference>[_dz]"
        self.reference = reference
        self.controller_id = controller_id
        self.label = label
        self.form = form
        self.dead_zone = dead_zone
        self.profile = profile
        self.duration_s = duration_s
        self.sets = sets                  # [(key path, value)]
        self.pi_point = pi_point          # the grid point, for PI runs
        self.late_from_s = late_from_s    # the reference's late window (e.g. after a plant change)

    def set_arguments(self):
        """--set key=value arguments; values as JSON, which is YAML flow syntax."""
        args = []
        for key, value in self.sets:
            args += ["--set", f"{key}={json.dumps(value)}"]
        if self.form == "seed":
            # The seed's laws as the thesis ran them, without a supervisor to stop
            # their failures (docs/supervisor.md): the control detectors are off.
            # The measurement, HAL and timing detectors stay on.
            for detector in SEED_FORM_DETECTORS_OFF:
                args += ["--set", f"supervisor.{detector}={{enabled: false}}"]
        return args


SEED_FORM_DETECTORS_OFF = ("control_nonfinite", "control_pinned", "control_identifier", "control_tracking",
                           "control_latch")


def _substitute(value, point):
    if isinstance(value, dict):
        return {k: _substitute(v, point) for k, v in value.items()}
    if isinstance(value, list):
        return [_substitute(v, point) for v in value]
    if isinstance(value, str) and "{" in value:
        text = value.format(**point)
        if not _ARITHMETIC.match(text):
            raise PlanError(f"PI template value '{value}' gives '{text}', which is not arithmetic")
        return eval(text, {"__builtins__": {}}, {})  # noqa: S307 -- checked to be arithmetic above
    return value


def _sets(mapping, where):
    if mapping is None:
        return []
    if not isinstance(mapping, dict):
        raise PlanError(f"{where}: 'set' must be a mapping of key paths to values")
    return list(mapping.items())


def _need(d, key, where):
    if key not in d:
        raise PlanError(f"{where}: '{key}' is required")
    return d[key]


def load_plan(path):
    with open(path) as f:
        doc = yaml.safe_load(f)
    benches = _need(doc, "benches", path)
    plan = {}
    for bench_id, b in benches.items():
        where = f"{path}: benches.{bench_id}"
        runs = []
        duration = float(_need(b, "duration_s", where))
        refs = _need(b, "references", where)
        for ref_id, ref in refs.items():
            profile = ref.get("profile", _need(b, "profile", where))
            ref_sets = _sets(ref.get("set"), f"{where}.references.{ref_id}")
            late = ref.get("late_from_s")
            for c in _need(b, "controllers", where):
                cwhere = f"{where}.controllers.{c.get('id', '?')}"
                cid = _need(c, "id", cwhere)
                base = ref_sets + _sets(c.get("set"), cwhere)
                runs.append(Run(bench_id, f"{cid}.{ref_id}", ref_id, cid, _need(c, "label", cwhere),
                                _need(c, "form", cwhere), False, profile, duration, base, late_from_s=late))
                if c.get("dead_zone"):
                    runs.append(Run(bench_id, f"{cid}.{ref_id}_dz", ref_id, cid, c["label"], c["form"], True, profile,
                                    duration, base + _sets(c["dead_zone"], cwhere + ".dead_zone"), late_from_s=late))
            pi = _need(b, "pi", where)
            grid = _need(pi, "grid", f"{where}.pi")
            names = list(grid)
            for values in itertools.product(*(grid[n] for n in names)):
                point = dict(zip(names, values))
                tag = ",".join(f"{n}={v}" for n, v in point.items())
                sets = ref_sets + _sets(_substitute(_need(pi, "template", f"{where}.pi"), point), f"{where}.pi")
                runs.append(Run(bench_id, f"pi[{tag}].{ref_id}", ref_id, "pi", f"PI ({tag})", "pi", False, profile,
                                duration, sets, pi_point=point, late_from_s=late))
        plan[bench_id] = {"config": b, "runs": runs}
    return plan
