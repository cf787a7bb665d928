"""Shared fixtures: the CLI of the same build (EMAPHM_CLI, set by ctest) and the repository root
(the working directory under ctest), so each test compares the module with the CLI."""
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
CLI = os.environ.get("EMAPHM_CLI", str(ROOT / "build" / "apps" / "emaphm" / "emaphm"))


def run_cli(*args, expect=0):
    p = subprocess.run([CLI, *map(str, args)], cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == expect, p.stderr
    return p


def cli_error(*args):
    """The CLI's message for bad input (exit code 2), without the 'emaphm: error: ' prefix."""
    p = run_cli(*args, expect=2)
    line = p.stderr.strip().splitlines()[-1]
    assert line.startswith("emaphm: error: "), p.stderr
    return line[len("emaphm: error: "):]


def read_csv(path):
    """An emaphm CSV (comment lines '# key: value', header 'name [unit]') as {name: [floats]}."""
    import numpy as np
    lines = [l for l in pathlib.Path(path).read_text().splitlines() if not l.startswith("#")]
    names = [h.rsplit(" [", 1)[0] for h in lines[0].split(",")]
    data = np.array([[float(x) for x in l.split(",")] for l in lines[1:]])
    return {n: data[:, i] for i, n in enumerate(names)}


WALL_CLOCK = {"wall_seconds", "real_time_factor", "wall_s"}


def without_wall_clock(obj):
    if isinstance(obj, dict):
        return {k: without_wall_clock(v) for k, v in obj.items() if k not in WALL_CLOCK}
    if isinstance(obj, list):
        return [without_wall_clock(v) for v in obj]
    return obj


@pytest.fixture
def root():
    return ROOT
