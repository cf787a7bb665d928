"""Simulate a winding short, diagnose it, and compare the diagnosed severity with the truth.

The fault (examples/diagnosis/scenarios/winding-short.yaml) shorts a growing fraction of phase
a's turns: severity = 1 - n, n the turns fraction test.motor.phase_a.turns_fraction, which the
simulator logs as the fault-truth channel fault.test.motor.phase_a.turns_fraction.gain (0.1
from 4 s, 0.8 at 24-28 s, healed at 36 s). The diagnosis estimates the same quantity per
1 s window (diag.severity.winding_short) and given every window so far
(diag.severity_tracked.winding_short, docs/diagnosis.md §4). With matplotlib installed the
comparison is also plotted to severity.png.

    PYTHONPATH=build/python python3 examples/python/diagnose_fault.py [--duration 40]
"""
import argparse
import pathlib

import numpy as np

import emaphm

EXAMPLES = pathlib.Path(__file__).resolve().parents[1]  # examples/, from any directory
TRUTH = "fault.test.motor.phase_a.turns_fraction.gain"  # n [1]

p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
p.add_argument("--duration", type=float, default=40.0, help="simulated time [s]")
p.add_argument("--plot", default="severity.png", help="figure file (needs matplotlib)")
args = p.parse_args()

run = emaphm.simulate(EXAMPLES / "diagnosis/scenarios/winding-short.yaml",
                      overrides={"duration": args.duration})
diag = emaphm.diagnose.run(EXAMPLES / "diagnosis/landing-gear.yaml", run)
print(diag.report, end="")

t_win = diag["time"]                                     # window end [s]
estimate = diag["diag.severity.winding_short"]          # shorted fraction [1], this window's
tracked = diag["diag.severity_tracked.winding_short"]  # given every window so far
truth = 1.0 - np.interp(t_win, run["time"], run[TRUTH])
isolated = diag["diag.mode.winding_short"] > 0.5
ok = isolated & np.isfinite(estimate)                 # windows with an estimate
err = estimate[ok] - truth[ok]
if err.size:
    print(f"severity while isolated: {err.size} windows, RMS error {np.sqrt(np.mean(err**2)):.4f}"
          f", max |error| {np.max(np.abs(err)):.4f} (fraction of phase a's turns)")
    err_t = tracked[ok] - truth[ok]
    print(f"tracked severity, same windows: RMS error {np.sqrt(np.mean(err_t**2)):.4f}"
          f", max |error| {np.max(np.abs(err_t)):.4f}")

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib not installed: no plot")
else:
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(run["time"], 1.0 - run[TRUTH], label="truth")
    ax.plot(t_win, np.where(isolated, estimate, np.nan), "o", ms=3, label="window (isolated)")
    ax.plot(t_win, np.where(isolated, tracked, np.nan), "-", label="tracked (isolated)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("winding short severity [fraction of turns]")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.plot, dpi=120)
    print(f"wrote {args.plot}")
