"""emaphm.simulate and emaphm.targets against the CLI; zero-copy arrays; InputError; Ctrl-C with
the GIL released; no leak over 1,000 calls."""
import json
import os
import re
import signal
import threading
import time

import numpy as np
import pytest

import emaphm
from conftest import cli_error, read_csv, run_cli, without_wall_clock

SCENARIO = "examples/scenarios/winding-short.yaml"


def test_values_equal_the_cli(tmp_path):
    csv, js = tmp_path / "ws.csv", tmp_path / "ws.json"
    run_cli("simulate", SCENARIO, "--set", "duration=6", "--channels", "test.sensor.*,fault.*",
            "-o", csv, "--summary-json", js, "-q")
    r = emaphm.simulate(SCENARIO, overrides={"duration": 6},
                        channels=["test.sensor.*", "fault.*"])
    cli = read_csv(csv)
    assert list(r.channels) == list(cli)          # same channels, same order, time first
    assert len(r) == 6001                          # 6 s at 1 kHz, both ends
    for name, values in cli.items():
        np.testing.assert_array_equal(r[name], values, err_msg=name)  # CSV round-trips exactly
    assert without_wall_clock(r.summary) == without_wall_clock(json.loads(js.read_text()))
    assert r.summary["termination"] == "finished"
    # The fault from 5 s lowers the shorted phase's turns fraction to 1 - 0.4 * 0.6 = 0.76.
    t, frac = r["time"], r["fault.test.motor.phase_a.turns_fraction.gain"]
    assert frac[t < 4.99].max() == 1.0
    assert abs(frac[t > 5.01].min() - 0.76) < 1e-12
    assert r.units["time"] == "s" and r.units["test.sensor.ram_position"] == "m"
    assert r.metadata["seed"] == "4"
    assert r.report.startswith("scenario winding-short: test-bed, full fidelity, 6 s\n")


def test_arrays_are_zero_copy_views_kept_alive_by_the_result():
    r = emaphm.simulate(SCENARIO, overrides={"duration": 0.5}, channels=["test.sensor.*"])
    a = r["test.sensor.ram_position"]
    b = r.channels["test.sensor.ram_position"]
    assert not a.flags.owndata and not a.flags.writeable
    assert a.base is r                            # the C++ object owns the memory
    assert a.__array_interface__["data"][0] == b.__array_interface__["data"][0]
    expected = a.copy()
    del r, b
    import gc
    gc.collect()
    np.testing.assert_array_equal(a, expected)     # still valid: the base keeps it alive


def test_scenario_as_dict_equals_the_file():
    scenario = {
        "name": "dict-run", "configuration": "test-bed", "duration": 1, "seed": 4,
        "solver": {"method": "rk4", "step": 1.0e-4}, "logging": {"rate": 1000},
        "parameters": {"test.ram.initial_position": 0.02, "load.ram.initial_position": 0.08},
        "profiles": {
            "position": {"type": "sine", "offset": 0.05, "amplitude": 0.03, "frequency": 0.5,
                         "phase": -1.5707963267948966},
            "load": {"type": "rectangular", "low": 2000, "high": 8500, "period": 4,
                     "duty": 0.5, "start": 2}},
    }
    a = emaphm.simulate(scenario, channels=["test.sensor.*"])
    b = emaphm.simulate(SCENARIO, overrides=["duration=1", "faults=[]"],
                        channels=["test.sensor.*"])
    for name in b.channels:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


def test_targets_equal_the_cli():
    out = run_cli("targets", SCENARIO).stdout.splitlines()
    t = emaphm.targets(SCENARIO)
    signals = [l for l in out if l.startswith("signal ")]
    params = [l for l in out if l.startswith("parameter ")]
    assert len(signals) == len(t["signals"]) and len(params) == len(t["parameters"])
    for line, s in zip(signals, t["signals"]):
        assert line == f"signal     {s['name']:<40} [{s['unit']}]  {s['description']}"
    for line, p in zip(params, t["parameters"]):
        value = "%.6g" % p["value"]
        assert line == (f"parameter  {p['name']:<40} [{p['unit']}]  {value} in {p['range']}  "
                        f"{p['description']}")
    ram = next(p for p in t["parameters"] if p["name"] == "test.ram.initial_position")
    assert ram["value"] == 0.02 and ram["unit"] == "m"   # the scenario's value
    assert {p["name"] for p in t["presets"]} >= {"winding-short"}


def test_bad_override_raises_input_error_with_the_cli_message():
    msg = cli_error("simulate", SCENARIO, "--set", "test.motor.resistence=1")
    with pytest.raises(emaphm.InputError) as e:
        emaphm.simulate(SCENARIO, overrides={"test.motor.resistence": 1})
    assert str(e.value) == msg
    assert "did you mean 'test.motor.resistance'" in msg
    assert isinstance(e.value, ValueError)


def test_bad_key_names_file_line_column(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nconfiguration: test-bed\nduration: 1\nsolver: {methd: rk4}\n")
    msg = cli_error("simulate", bad)
    with pytest.raises(emaphm.InputError) as e:
        emaphm.simulate(bad)
    err = e.value
    assert str(err) == msg
    assert (err.file, err.line) == (str(bad), 4)
    assert err.column is not None and err.column > 1
    assert "methd" in (err.key or "") + err.detail
    assert msg.startswith(f"{bad}:4:{err.column}: ")


def test_unknown_channel_pattern():
    with pytest.raises(emaphm.InputError, match="test.nothing"):
        emaphm.simulate(SCENARIO, overrides={"duration": 0.1}, channels="test.nothing*")


def test_ctrl_c_interrupts_a_long_run_while_other_threads_run():
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()  # the timer thread needs the GIL: it fires only because simulate released it
    with pytest.raises(KeyboardInterrupt):
        emaphm.simulate(SCENARIO, overrides={"duration": 600}, channels=["test.sensor.*"])
    elapsed = time.monotonic() - start
    assert 0.4 < elapsed < 10.0   # 600 s of simulation take minutes; stopped within a progress step


def rss_kib():
    with open("/proc/self/status") as f:
        return int(re.search(r"VmRSS:\s+(\d+)", f.read()).group(1))


def test_no_leak_over_1000_calls():
    def once():
        r = emaphm.simulate("examples/scenarios/motor-alone.yaml", overrides={"duration": 0.002},
                            channels=["*"])
        _ = r.channels, r.summary, r.metadata, r.units
        try:
            emaphm.simulate(SCENARIO, overrides={"test.motor.resistence": 1})
        except emaphm.InputError:
            pass
    for _ in range(100):
        once()
    before = rss_kib()
    for _ in range(1000):
        once()
    grown = rss_kib() - before
    assert grown < 4096, f"RSS grew by {grown} KiB over 1,000 calls"
