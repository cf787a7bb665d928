"""emaphm.design, .diagnose, .campaign and .prognose against the CLI for the same inputs."""
import json
import os
import signal
import threading
import time

import numpy as np
import pytest

import emaphm
from conftest import cli_error, read_csv, run_cli, without_wall_clock

MODEL = "examples/models/ema-generic.yaml"
DIAG = "examples/diagnosis/landing-gear.yaml"
WS = "examples/diagnosis/scenarios/winding-short.yaml"
PROG = "examples/prognostics/winding-insulation.yaml"


def test_design_analyze_equals_the_cli_json():
    cli = json.loads(run_cli("design", "analyze", MODEL, "-f", "json").stdout)
    assert emaphm.design.analyze(MODEL) == cli
    cli = json.loads(run_cli("design", "analyze", MODEL, "-f", "json", "-a", "reachability",
                             "-t", "motor.bearing_wear", "--horizon", "5000").stdout)
    py = emaphm.design.analyze(MODEL, ["reachability"], targets=["motor.bearing_wear"],
                               horizon_h=5000)
    assert py == cli and list(py) != []


def test_design_analyze_measured_equals_the_cli(tmp_path):
    # A run-to-failure evaluation of prog.friction_trend (the fields `prognose evaluate
    # --scenario --json` writes): its timely-warning probability and lead replace the declared.
    ev = tmp_path / "eval.json"
    ev.write_text(json.dumps({
        "schema": "emaphm.prognostics.evaluation/1", "runs": 40,
        "warning": {"algorithm": "prog.friction_trend", "required_lead_s": 14400,
                    "lower_quantile": 0.05, "lead_median_s": 7200, "lead_p10_s": 3600,
                    "timely_probability": 0.5}}))
    cli = run_cli("design", "analyze", MODEL, "-f", "json", "-a", "coverage", "--measured", ev)
    py = emaphm.design.analyze(MODEL, "coverage", measured=ev)
    table = py.pop("measured_comparison")
    assert py == json.loads(cli.stdout)
    assert table == cli.stderr and "prog.friction_trend" in table
    assert emaphm.design.analyze(MODEL, "coverage", measured=[ev])["measured_comparison"] == table


def test_design_bad_input(tmp_path):
    with pytest.raises(emaphm.InputError, match="unknown value 'criticalty'"):
        emaphm.design.analyze(MODEL, ["criticalty"])
    bad = tmp_path / "m.yaml"
    bad.write_text("name: x\nblocks: 3\n")
    msg = cli_error("design", "analyze", bad)
    with pytest.raises(emaphm.InputError) as e:
        emaphm.design.analyze(bad)
    assert str(e.value) == msg and e.value.file == str(bad)


@pytest.fixture(scope="module")
def winding_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("ws")
    h5 = d / "ws.h5"
    run_cli("simulate", WS, "--set", "duration=16", "-o", h5, "-q")
    run_cli("diagnose", "run", DIAG, h5, "-o", d / "diag.csv", "--summary-json", d / "diag.json")
    return d


def test_diagnose_run_equals_the_cli(winding_run):
    cli = json.loads((winding_run / "diag.json").read_text())
    cli_windows = read_csv(winding_run / "diag.csv")
    from_file = emaphm.diagnose.run(DIAG, winding_run / "ws.h5")
    assert from_file.summary == cli
    assert list(from_file.channels) == list(cli_windows)
    for name, v in cli_windows.items():
        np.testing.assert_array_equal(from_file[name], v, err_msg=name)
    # A run simulated in Python gives the same diagnosis as the CLI's file of the same run.
    sim = emaphm.simulate(WS, overrides={"duration": 16})
    in_memory = emaphm.diagnose.run(DIAG, sim)
    strip = lambda s: {k: v for k, v in s.items() if k != "input"}
    assert strip(in_memory.summary) == strip(cli)
    events = [e["mode"] for e in cli["detections"]]
    assert "winding_short" in events, cli["detections"]
    assert in_memory.report.splitlines()[0].endswith("windows over 16.0 s")


def test_diagnose_dataframe_and_units(winding_run):
    pd = pytest.importorskip("pandas")
    sim = emaphm.simulate(WS, overrides={"duration": 16})
    df = sim.to_pandas()
    assert isinstance(df, pd.DataFrame) and df.index.name == "time"
    assert df.attrs["units"]["test.sensor.ram_position"] == "m"
    ref = emaphm.diagnose.run(DIAG, sim).summary
    assert emaphm.diagnose.run(DIAG, df).summary["detections"] == ref["detections"]
    # Plain arrays: units come from the simulator's signal table; mm given explicitly converts.
    arrays = {k: np.array(v) for k, v in sim.channels.items()}
    assert emaphm.diagnose.run(DIAG, arrays).summary["detections"] == ref["detections"]
    arrays["test.sensor.ram_position"] = arrays["test.sensor.ram_position"] * 1000.0
    mm = emaphm.diagnose.run(DIAG, arrays, units={"test.sensor.ram_position": "mm"})
    assert len(mm.summary["detections"]) == len(ref["detections"])
    with pytest.raises(emaphm.InputError, match="time"):
        emaphm.diagnose.run(DIAG, {"x": np.zeros(3)})


def test_diagnose_bad_calibration(tmp_path):
    with pytest.raises(emaphm.InputError):
        emaphm.diagnose.run(DIAG, {"time": np.arange(3.0)}, calibration=tmp_path / "none.json")


def test_prognose_run_equals_the_cli(winding_run, tmp_path):
    js = tmp_path / "rul.json"
    run_cli("prognose", "run", PROG, winding_run / "diag.csv", "--summary-json", js)
    cli = json.loads(js.read_text())
    py = emaphm.prognose.run(PROG, winding_run / "diag.csv")
    assert py.summary == cli
    # From the diagnosis result in memory: same tracking.
    mem = emaphm.prognose.run(PROG, emaphm.diagnose.run(DIAG, winding_run / "ws.h5"))
    strip = lambda s: {k: v for k, v in s.items() if k != "input"}
    assert strip(mem.summary) == strip(cli)


def test_prognose_evaluate_equals_the_cli(tmp_path):
    cfg = "examples/prognostics/bearing-wear.yaml"
    js = tmp_path / "eval.json"
    run_cli("prognose", "evaluate", cfg, "--synthetic", "--runs", 4, "--threads", 2, "--json", js)
    py = emaphm.prognose.evaluate(cfg, synthetic=True, runs=4, threads=1)
    assert without_wall_clock(py) == without_wall_clock(json.loads(js.read_text()))
    msg = cli_error("prognose", "evaluate", cfg, "--json", tmp_path / "x.json")
    with pytest.raises(emaphm.InputError) as e:
        emaphm.prognose.evaluate(cfg)
    assert str(e.value) == msg and "either --synthetic" in msg


def test_campaign_run_and_summary_equal_the_cli(tmp_path):
    spec = "examples/campaigns/ema-generic.yaml"
    run_cli("campaign", "run", spec, "-o", tmp_path / "cli.sqlite", "--threads", 2,
            "--max-runs", 2)
    run_cli("campaign", "summary", tmp_path / "cli.sqlite", "--json", tmp_path / "cli.json")
    s = emaphm.campaign.run(spec, tmp_path / "py.sqlite", threads=2, max_runs=2)
    assert s["ran"] == 2 and s["planned"] > 2 and sum(s["by_status"].values()) == 2
    py = emaphm.campaign.summary(tmp_path / "py.sqlite")
    cli = json.loads((tmp_path / "cli.json").read_text())
    assert without_wall_clock(py) == without_wall_clock(cli)
    table = run_cli("campaign", "summary", tmp_path / "cli.sqlite").stdout
    assert emaphm.campaign.summary(tmp_path / "py.sqlite", table=True) == table
    with pytest.raises(emaphm.InputError):
        emaphm.campaign.summary(tmp_path / "missing.sqlite")


def test_campaign_ctrl_c_keeps_the_stored_runs_and_resumes(tmp_path):
    spec, store = "examples/campaigns/ema-generic.yaml", tmp_path / "c.sqlite"
    # Ctrl-C is seen between runs (one thread): the runs stored before it stay, the rest are not
    # run. How many were stored depends on the machine's speed (a run takes 0.2-0.5 s), so the
    # test asserts the accounting, not a count.
    threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
    with pytest.raises(KeyboardInterrupt):
        emaphm.campaign.run(spec, store, threads=1)
    runs = emaphm.campaign.summary(store)["runs"]
    stored = runs["stored"]
    assert 1 <= stored < 50 and runs["planned"] == 50
    s = emaphm.campaign.run(spec, store, threads=1, resume=True, max_runs=1)
    assert (s["already_done"], s["ran"]) == (stored, 1)
    assert emaphm.campaign.summary(store)["runs"]["stored"] == stored + 1


def test_prognose_evaluate_ctrl_c_stops_between_trajectories():
    cfg = "examples/prognostics/bearing-wear.yaml"
    threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):   # 100,000 trajectories would take hours
        emaphm.prognose.evaluate(cfg, synthetic=True, runs=100000, threads=2)
    assert time.monotonic() - start < 20.0   # seen before the next trajectory


def test_help_has_units():
    for f in (emaphm.simulate, emaphm.targets, emaphm.design.analyze, emaphm.diagnose.run,
              emaphm.campaign.run, emaphm.campaign.summary, emaphm.prognose.run,
              emaphm.prognose.evaluate):
        assert f.__doc__ and "emaphm " in f.__doc__, f.__name__
    assert "[m]" in emaphm.simulate.__doc__ and "[s]" in emaphm.diagnose.run.__doc__


def test_diagnose_evaluate_equals_the_cli(tmp_path):
    # Three envelope units of 20 s with a winding short from 10 s, dispersed: the module's dict
    # is the CLI's -o report, and threads do not change it.
    args = dict(scenario="examples/diagnosis/envelope/winding-short.yaml", runs=3,
                first_seed=41, overrides={"duration": 20, "faults.0.profile.start": 10},
                disperse={"test.motor.resistance": 0.05},
                envelope="examples/diagnosis/envelope.yaml",
                draws={"faults.0.severity": (0.2, 0.3)})
    js = tmp_path / "eval.json"
    run_cli("diagnose", "evaluate", DIAG, "--scenario", args["scenario"], "--runs", 3,
            "--first-seed", 41, "--set", "duration=20", "--set", "faults.0.profile.start=10",
            "--disperse", "test.motor.resistance=0.05", "--envelope", args["envelope"],
            "--draw", "faults.0.severity=0.2:0.3", "-o", js)
    cli = json.loads(js.read_text())
    one = emaphm.diagnose.evaluate(DIAG, **args)
    two = emaphm.diagnose.evaluate(DIAG, threads=2, **args)
    assert one == cli and two == cli
    assert cli["runs"] == 3 and len(cli["runs_detail"]) == 3
    d = cli["detection_delay"]["winding_short"]
    assert d["onsets"] == 3 and d["missed"] == 0 and 0 < d["all"]["median_s"] <= 5
    msg = cli_error("diagnose", "evaluate", DIAG, "--scenario", args["scenario"], "--draw",
                    "faults.0.severity=0.2:0.3")
    with pytest.raises(emaphm.InputError) as e:
        emaphm.diagnose.evaluate(DIAG, scenario=args["scenario"],
                                 draws={"faults.0.severity": (0.2, 0.3)})
    assert str(e.value) == msg and "--draw needs --envelope" in msg
