"""A 20-run severity sweep in a few lines: insert a constant winding short of 20 severities,
diagnose each run, and print the diagnosed severity against the inserted one.

The preset's severity s sets the turns fraction n = 1 - level * s; the scenario's profile is
replaced by a constant level 1 from 2 s, so the true severity (1 - n) is s.

    PYTHONPATH=build/python python3 examples/python/severity_sweep.py [--duration 12]
"""
import argparse
import pathlib

import numpy as np

import emaphm

EXAMPLES = pathlib.Path(__file__).resolve().parents[1]  # examples/, from any directory

p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
p.add_argument("--duration", type=float, default=12.0, help="simulated time per run [s]")
p.add_argument("--runs", type=int, default=20)
args = p.parse_args()

print(f"{'inserted':>9} {'diagnosed':>10} {'sigma':>8}  isolated")
for s in np.linspace(0.05, 0.5, args.runs):
    run = emaphm.simulate(EXAMPLES / "diagnosis/scenarios/winding-short.yaml", overrides={
        "duration": args.duration, "faults.0.severity": s,
        "faults.0.profile": {"shape": "step", "start": 2.0}}, channels=["*"])
    d = emaphm.diagnose.run(EXAMPLES / "diagnosis/landing-gear.yaml", run)
    late = d["time"] > args.duration - 4.0                         # the last windows
    sev = np.nanmedian(d["diag.severity.winding_short"][late])
    sig = np.nanmedian(d["diag.severity.winding_short.sigma"][late])
    iso = bool((d["diag.mode.winding_short"][late] > 0.5).any())
    print(f"{s:9.3f} {sev:10.4f} {sig:8.4f}  {iso}")
