#!/usr/bin/env python3
"""Issue 13's diagnosis targets against the evaluation reports of envelope-scorecard.sh.

    envelope-scorecard.py DIR [--json FILE] [--fail-on-miss]

DIR holds one `emaphm diagnose evaluate -o` report per draw, named as envelope-scorecard.sh
names them (healthy-0.json ... or healthy.json, winding-short.json, ...; a draw whose report is
absent is skipped; the healthy reports are pooled).
Prints one row per target: the measured figure, the target and whether it is met; --json writes
the same rows (schema emaphm.diagnosis.scorecard/1), through a temporary file and a rename.
Python standard library only. Exit 2 on a report that is not an evaluation report; with
--fail-on-miss, exit 1 when a target is not met (for a pipeline that gates on the targets).

The figures (docs/diagnosis.md §7 for the report's fields):
  false alarms     alarm rising edges in fault-free time, per hour, pooled over the healthy
                   reports, with the exact one-sided 95 % Poisson upper bound; met if the rate is <= 0.1 per hour over
                   at least 10 h
  detection        onsets detected within the evaluation's horizon / onsets
  isolation        correctly isolated / detected single-fault windows
  delay            median over the detected onsets
  severity RMSE    the tracked severity over every steady faulty window, mild and
                   moderate-severe pooled (for bearing wear in % of the torque capacity)
  another mode     runs that reported, at any window, a mode other than the fault's (and, for
                   the groups of docs/diagnosis.md §10, other than its group partner)
  final error      |estimate - truth| / |truth| of the severity at the run's last window
  separation       per run: the fault's mode named (alone or in its group), `unknown` only,
                   another mode without it, or nothing; met if no run names another mode
                   without it
"""

import argparse
import json
import math
import os
import sys
import tempfile

MODES = ["winding_short", "bearing_wear", "position_sensor", "unknown", "demagnetization",
         "backlash", "jam"]

# Draws of the separation rows: the mode the fault should be reported as (None: the
# diagnosis has no mode for it, so `unknown`), and the modes it may be grouped with because the
# signals cannot tell them apart (docs/diagnosis.md §10).
SEPARATION = {
    "demagnetization": ("demagnetization", set()),
    "current-sensor-bias": (None, set()),
    "backlash": ("backlash", {"position_sensor"}),
    "jam-partial": ("jam", {"bearing_wear"}),
    "jam-stalled": ("jam", {"bearing_wear"}),
}


class BadReport(Exception):
    pass


CURRENT = [""]  # the report being read, for the messages


def load(path):
    CURRENT[0] = path
    try:
        with open(path, encoding="utf-8") as f:
            j = json.load(f)
    except json.JSONDecodeError as e:
        raise BadReport(f"{path}:{e.lineno}:{e.colno}: not JSON: {e.msg}") from e
    for key in ("runs", "runs_detail", "detection_delay", "false_alarms", "severity"):
        if key not in j:
            raise BadReport(f"{path}: key '{key}' missing: not an `emaphm diagnose evaluate` "
                            "report written with -o")
    return j


def run_modes(run):
    return {m for m in MODES if run["runs_isolated"].get(m, {}).get("runs", 0) > 0}


def pooled_rmse(sev, fs_scale):
    """Pooled RMSE of the tracked severity over mild and moderate-severe windows, scaled."""
    total, n = 0.0, 0
    for cls in ("mild", "moderate_severe"):
        k = sev.get(f"windows_{cls}", 0)
        v = sev.get(f"rmse_{cls}_tracked_pct_fs")
        if k and v is not None:
            total += v * v * k
            n += k
    return math.sqrt(total / n) * fs_scale if n else None


def poisson_upper_95(k):
    """Exact one-sided 95 % upper bound on a Poisson mean after k events (core/statistics.h)."""
    def cdf(lam):
        return sum(math.exp(i * math.log(lam) - lam - math.lgamma(i + 1)) for i in range(k + 1))
    lo, hi = 0.0, k + 20.0 * math.sqrt(k + 1.0) + 20.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if cdf(mid) > 0.05 else (lo, mid)
    return 0.5 * (lo + hi)


def row(draw, target, figure, goal, met, detail=""):
    return {"draw": draw, "target": target, "figure": figure, "goal": goal, "met": met,
            "detail": detail}


def fmt(x, spec=".3g"):
    return "-" if x is None else format(x, spec)


def detection_rows(name, j, mode):
    d = j["detection_delay"][mode]
    onsets, missed = d["onsets"], d["missed"]
    rows = []
    if onsets:
        p = (onsets - missed) / onsets
        rows.append(row(name, "detection", p, ">= 0.99", p >= 0.99,
                        f"{onsets - missed} of {onsets} onsets"))
    return rows, d


def other_mode_runs(j, allowed):
    runs = [r for r in j["runs_detail"] if run_modes(r) - allowed]
    return len(runs), [r["seed"] for r in runs]


def score(dirname):
    rows = []
    path = lambda n: os.path.join(dirname, n + ".json")
    healthy = sorted(f for f in os.listdir(dirname)
                     if f == "healthy.json" or (f.startswith("healthy-") and f.endswith(".json")))
    if healthy:
        k, h, by_mode = 0, 0.0, {m: 0 for m in MODES}
        for f in healthy:
            j = load(os.path.join(dirname, f))
            a = j["false_alarms"]["any_mode_in_healthy_time"]
            k += a["count"]
            h += a["healthy_hours"]
            for m in MODES:
                by_mode[m] += j["false_alarms"].get(m, {}).get("count", 0)
        rate = k / h if h > 0 else None
        upper = poisson_upper_95(k) / h if h > 0 else None
        modes = ", ".join(f"{m} {c}" for m, c in by_mode.items() if c)
        rows.append(row("healthy", "false alarms per hour", rate, "<= 0.1 over >= 10 h",
                        rate is not None and rate <= 0.1 and h >= 10.0 - 1e-6,
                        f"{k} in {h:.2f} h, 95 % upper bound {fmt(upper)} per h" +
                        (f" ({modes})" if modes else "")))
    if os.path.exists(path("winding-short")):
        n = "winding-short"
        j = load(path(n))
        r, d = detection_rows(n, j, "winding_short")
        rows += r
        iso = j["isolation"].get("accuracy_of_detected")
        rows.append(row(n, "isolation", iso, ">= 0.97", iso is not None and iso >= 0.97,
                        f"{j['isolation']['correct_windows']} of "
                        f"{j['isolation']['detected_windows']} windows"))
        med = d["all"].get("median_s")
        rows.append(row(n, "median delay [s]", med, "<= 1", med is not None and med <= 1.0,
                        f"mean {fmt(d['all'].get('mean_s'))}, 90 % {fmt(d['all'].get('p90_s'))}, "
                        f"max {fmt(d['all'].get('max_s'))} s"))
        rmse = pooled_rmse(j["severity"]["winding_short"], 1.0)
        rows.append(row(n, "severity RMSE [% FS]", rmse, "<= 3", rmse is not None and rmse <= 3.0))
        before = sum(x["false_alarms"]["any_mode_in_healthy_time"]["count"]
                     for x in j["runs_detail"])
        rows.append(row(n, "alarms before the onset", before, "0", before == 0))
        k, seeds = other_mode_runs(j, {"winding_short"})
        rows.append(row(n, "runs with another mode", k / j["runs"], "(not a target)", None,
                        f"{k} of {j['runs']}" + (f": {seeds[:8]}" if seeds else "")))
    if os.path.exists(path("bearing-wear")):
        n = "bearing-wear"
        j = load(path(n))
        r, _ = detection_rows(n, j, "bearing_wear")
        rows += r
        k, seeds = other_mode_runs(j, {"bearing_wear"})
        rows.append(row(n, "runs with another mode", k / j["runs"], "<= 0.02",
                        k / j["runs"] <= 0.02,
                        f"{k} of {j['runs']}" + (f": {seeds[:8]}" if seeds else "")))
        sev = j["severity"]["bearing_wear"]
        rmse = pooled_rmse(sev, sev["full_scale"])  # % FS x FS = % of the torque capacity
        rows.append(row(n, "severity RMSE [% of capacity]", rmse, "<= 0.3",
                        rmse is not None and rmse <= 0.3))
    for n in ("position-bias-pos", "position-bias-neg"):
        if not os.path.exists(path(n)):
            continue
        j = load(path(n))
        r, _ = detection_rows(n, j, "position_sensor")
        rows += r
        f = j.get("final_severity", {}).get("position_sensor", {})
        runs = f.get("runs", 0)
        if runs:
            mx = f["max_relative_error"]
            rows.append(row(n, "final bias error", mx, "<= 0.05 (every run)", mx <= 0.05,
                            f"median {f['median_relative_error']:.4f}, {f['runs_within_5pct']} of "
                            f"{runs} runs within 5 %"))
    for n, (mode, group) in SEPARATION.items():
        if not os.path.exists(path(n)):
            continue
        j = load(path(n))
        counts = {"named": 0, "unknown only": 0, "another mode": 0, "nothing": 0}
        wrong = []
        for run in j["runs_detail"]:
            got = run_modes(run)
            if mode is not None and mode in got:
                counts["named"] += 1
            elif not got:
                counts["nothing"] += 1
            elif got == {"unknown"}:
                counts["unknown only"] += 1
            elif got - group - {"unknown"}:
                counts["another mode"] += 1
                wrong.append(run["seed"])
            else:
                counts["unknown only"] += 1  # only its group partner or unknown
        total = j["runs"]
        detected = total - counts["nothing"]
        target = (f"isolated as {mode} (or unknown), not as another mode" if mode else
                  "reported as unknown, not as another mode")
        rows.append(row(n, target,
                        counts["another mode"] / total, "0 runs another mode",
                        counts["another mode"] == 0,
                        (f"{mode} {counts['named']}, " if mode else "") +
                        f"unknown {counts['unknown only']}, another "
                        f"mode {counts['another mode']}, no alarm {counts['nothing']} of {total}; "
                        f"detected {detected}" + (f"; another mode: {wrong[:8]}" if wrong else "")))
        if n == "demagnetization":
            end = j["runs_isolated"]
            first = sum(1 for run in j["runs_detail"]
                        if "winding_short" in run_modes(run) and "demagnetization" in run_modes(run))
            rows.append(row(n, "runs that reported winding_short before demagnetization",
                            first / total, "(transient misisolation)", None,
                            f"{first} of {total}"))
            rows.append(row(n, "at the end: demagnetization / winding_short",
                            end["demagnetization"]["runs_at_end"] / total, "(separated)", None,
                            f"{end['demagnetization']['runs_at_end']} / "
                            f"{end['winding_short']['runs_at_end']} of {total}"))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir", help="directory of envelope-scorecard.sh's evaluation reports")
    ap.add_argument("--json", metavar="FILE", help="also write the rows as JSON")
    ap.add_argument("--fail-on-miss", action="store_true",
                    help="exit 1 when a target is not met")
    a = ap.parse_args()
    if not os.path.isdir(a.dir):
        print(f"envelope-scorecard: {a.dir}: not a directory", file=sys.stderr)
        return 2
    try:
        rows = score(a.dir)
    except BadReport as e:
        print(f"envelope-scorecard: {e}", file=sys.stderr)
        return 2
    except (KeyError, TypeError) as e:
        print(f"envelope-scorecard: {CURRENT[0]}: key {e} missing or of the wrong type: not an "
              "`emaphm diagnose evaluate` report of this version", file=sys.stderr)
        return 2
    if not rows:
        print(f"envelope-scorecard: {a.dir}: no evaluation report of a known draw",
              file=sys.stderr)
        return 2
    print("| draw | target | figure | goal | met | detail |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        met = "-" if r["met"] is None else ("yes" if r["met"] else "**no**")
        print(f"| {r['draw']} | {r['target']} | {fmt(r['figure'], '.4g')} | {r['goal']} | {met} "
              f"| {r['detail']} |")
    if a.json:
        d = os.path.dirname(os.path.abspath(a.json))
        fd, tmp = tempfile.mkstemp(dir=d, prefix=".scorecard-", suffix=".json")
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump({"schema": "emaphm.diagnosis.scorecard/1", "rows": rows}, f, indent=1)
            f.write("\n")
        os.replace(tmp, a.json)
    missed = [r for r in rows if r["met"] is False]
    if a.fail_on_miss and missed:
        print(f"envelope-scorecard: {len(missed)} target(s) not met", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
