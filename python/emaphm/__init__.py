"""ema-phm from Python: simulate electro-mechanical actuators, run the design analyses, diagnose,
run fault-insertion campaigns and prognostics, with numpy arrays (docs/python.md).

Every function calls the same C++ library functions as the CLI command named in its docstring and
returns the same values: Python dicts equal to the CLI's JSON, and emaphm.Result objects whose
numpy arrays view C++ memory (no copy). All quantities are SI (m, s, A, V, N, K, rad) unless a
unit string says otherwise. Bad input raises emaphm.InputError (a ValueError) with the CLI's
message and .file, .line, .column, .key; long calls release the GIL and stop on Ctrl-C.

    import emaphm
    r = emaphm.simulate("examples/scenarios/winding-short.yaml", overrides={"duration": 10})
    r["test.sensor.ram_position"]        # numpy array [m]
    r.summary["peak_phase_current"]      # [A]
"""

import json as _json
import os as _os

from . import _core
from ._core import InputError, Result

__version__ = _core.__version__
__all__ = ["simulate", "targets", "design", "diagnose", "campaign", "prognose", "InputError",
           "Result"]


def _to_pandas(self):
    """This result as a pandas.DataFrame indexed by time [s] (a copy; pandas must be installed).
    Units are in df.attrs["units"], the summary in df.attrs["summary"]."""
    import pandas as pd
    channels = self.channels
    index = pd.Index(channels.pop("time"), name="time")
    df = pd.DataFrame(channels, index=index, copy=True)
    df.attrs["units"] = self.units
    df.attrs["summary"] = self.summary
    return df


Result.to_pandas = _to_pandas


def _path(p):
    return _os.fspath(p)


def _override_list(overrides):
    """{"duration": 30, "test.motor.resistance": 0.9} or ["duration=30"] -> ["duration=30", ...]"""
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        out = []
        for k, v in overrides.items():
            if isinstance(v, bool):
                v = "true" if v else "false"
            elif isinstance(v, (dict, list)):
                v = _json.dumps(v)
            out.append(f"{k}={v}")
        return out
    return [str(s) for s in overrides]


def simulate(scenario, overrides=None, channels=None, name="scenario"):
    """Simulates a test-bed scenario (the CLI's `emaphm simulate`).

    scenario:  a scenario file path (YAML, docs/scenario-format.md), or a dict in the scenario
               format (relative table files resolve against the working directory).
    overrides: {key: value} or ["key=value", ...], applied like --set: a parameter name
               ("test.motor.resistance": 0.95 [ohm]) or a dotted path into the scenario
               ("duration": 60 [s], "solver.step", "faults.0.value").
    channels:  glob patterns of the channels to keep ("test.sensor.*"); default: the scenario's
               logging.channels.
    name:      the scenario's name in messages when `scenario` is a dict.

    Returns an emaphm.Result: .channels (dict of float64 arrays viewing C++ memory, "time" [s]
    first, then the outputs at the logging rate, e.g. "test.ram.position" [m],
    "test.motor.phase_a_current" [A]), .units, .metadata (seed, solver, resolved parameters
    and faults as JSON strings), .summary (the dict of --summary-json: termination, steps,
    max_tracking_error [m], peak_phase_current [A], electrical_energy [J], ...), .report (the
    CLI's printed summary) and .to_pandas(). A run that stops on a non-finite state or solver
    failure returns normally with summary["termination"] != "finished" and the data up to there.
    """
    over = _override_list(overrides)
    pats = None if channels is None else ([channels] if isinstance(channels, str) else list(channels))
    if isinstance(scenario, dict):
        return _core._simulate("", _json.dumps(scenario), name, over, pats)
    return _core._simulate(_path(scenario), "", name, over, pats)


def targets(scenario=None):
    """Every signal and parameter a fault can address, with units (the CLI's `emaphm targets`).

    scenario: optional scenario file; selects the configuration and the parameter values.
    Returns {"configuration": str, "signals": [{name, unit, description}], "parameters":
    [{name, unit, value (SI, in unit), range, description}], "presets": [{name, description,
    keys}]}. Signals take the fault kinds gain, bias, noise, stuck, drift; parameters gain and
    offset.
    """
    return _core._targets("" if scenario is None else _path(scenario))


class _Namespace:
    def __init__(self, name, doc):
        self.__name__ = name
        self.__doc__ = doc

    def __repr__(self):
        return f"<emaphm.{self.__name__}>"


# ---- data conversion shared by diagnose and prognose ------------------------------------------

_SIGNAL_UNITS = None


def _signal_units():
    global _SIGNAL_UNITS
    if _SIGNAL_UNITS is None:
        _SIGNAL_UNITS = {s["name"]: s["unit"] for s in targets()["signals"]}
    return _SIGNAL_UNITS


def _arrays(data, units):
    """(path, arrays, units) from a path, an emaphm.Result, a dict of arrays or a DataFrame."""
    if isinstance(data, (str, bytes, _os.PathLike)):
        return _path(data), {}, {}
    given = {}
    if isinstance(data, Result):
        arrays, given = data.channels, data.units
    elif hasattr(data, "to_dict") and hasattr(data, "columns"):  # a pandas DataFrame
        arrays = {}
        if "time" not in data.columns:
            arrays["time"] = data.index.to_numpy(dtype=float)
        for c in data.columns:
            arrays[str(c)] = data[c].to_numpy(dtype=float)
        given = dict(data.attrs.get("units", {}))
    elif isinstance(data, dict):
        arrays = data
    else:
        raise TypeError("data: expected a file path, an emaphm.Result, a dict of arrays or a "
                        f"pandas.DataFrame, not {type(data).__name__}")
    u = dict(given)
    u.update(units or {})
    known = _signal_units()
    for k in arrays:
        if k not in u and k in known:
            u[k] = known[k]
    return "", dict(arrays), u


# ---- design -------------------------------------------------------------------------------------

design = _Namespace("design", "Design analyses of a PHM design model (FMECA graph).")


def _analyze(model, analyses=None, measured=None, *, targets=None, operating_time_h=None,
             horizon_h=None, steps=None, lead_time_h=None, budget_cost=None,
             budget_weight_kg=None, weight_false_alarm=None, method="auto", lazy_greedy=True,
             sensors_as_tests=True):
    """Runs design analyses on a model (the CLI's `emaphm design analyze -f json`).

    model:    design model file (YAML, docs/design-model.md).
    analyses: names from criticality, reliability, reachability, diagnosability, coverage,
              trade (or "all", the default).
    measured: a campaign summary JSON file (emaphm.campaign.summary / `campaign summary
              --json`) and/or prognostics evaluation JSONs (`prognose evaluate --scenario
              --json`), one path or a list: measured detection, false-alarm, timely-warning
              and lead-time figures replace the declared ones, and the result gains
              "measured_comparison" (the CLI's side-by-side table).
    Keyword settings override the model's: targets (reachability ids), operating_time_h [h],
    horizon_h [h], steps, lead_time_h [h], budget_cost, budget_weight_kg [kg],
    weight_false_alarm, method ("auto", "greedy", "exact"), lazy_greedy, sensors_as_tests.

    Returns the JSON report as plain dicts and lists (schema in docs/design-model.md).
    """
    if analyses is None:
        analyses = ["all"]
    elif isinstance(analyses, str):
        analyses = [analyses]
    return _core.design._analyze(
        _path(model), list(analyses),
        [] if measured is None else [_path(x) for x in
                                     (measured if isinstance(measured, (list, tuple)) else [measured])],
        list(targets or []), operating_time_h or 0.0, horizon_h or 0.0, steps or 0,
        lead_time_h or 0.0, -1.0 if budget_cost is None else budget_cost,
        -1.0 if budget_weight_kg is None else budget_weight_kg,
        -1.0 if weight_false_alarm is None else weight_false_alarm, method, lazy_greedy,
        sensors_as_tests)


design.analyze = _analyze

# ---- diagnose -----------------------------------------------------------------------------------

diagnose = _Namespace("diagnose", "Model-based diagnosis of a run (docs/diagnosis.md).")


def _diagnose_run(config, data, calibration=None, units=None):
    """Diagnoses one run (the CLI's `emaphm diagnose run`).

    config:      diagnosis config (YAML, e.g. examples/diagnosis/landing-gear.yaml).
    data:        a recorded or simulated run: a file path (HDF5 or CSV), an emaphm.Result (from
                 simulate), a dict of 1-D arrays or a pandas DataFrame, with the channel names
                 the config's signals name ("time" [s] required, or a DataFrame's index).
                 Arrays are read in SI; a channel named like a simulator signal takes that
                 signal's unit unless `units` or the Result/DataFrame (attrs["units"]) give one.
    calibration: calibration JSON overriding the config's `calibration:`.
    units:       {channel: unit} for arrays ("mm", "A", "degC", ...).

    Returns an emaphm.Result of the per-window estimates (time [s] = window end; e.g.
    "winding_short.severity" [1], "bearing_wear.severity" [1], alarms, isolated mode), with
    .summary the dict of --summary-json (detections with confirmed time [s], max severity,
    confidence) and .report the CLI's printed lines.
    """
    path, arrays, u = _arrays(data, units)
    return _core.diagnose._run(_path(config), path, arrays, u,
                               "" if calibration is None else _path(calibration))


def _diagnose_evaluate(config, scenario=None, data=None, runs=1, first_seed=1, overrides=None,
                       disperse=None, envelope=None, draws=None, calibration=None, threads=1):
    """Evaluates the diagnosis against fault-truth channels (the CLI's `emaphm diagnose
    evaluate`, its -o report as a dict: false alarms per hour with the 95 % upper bound,
    detection delays [s], severity errors, confusion matrix, and each run in "runs_detail").

    config:      diagnosis config (YAML).
    scenario:    simulate this scenario in memory for `runs` seeds from `first_seed`.
    data:        recorded runs with truth channels (a file path or a list of them).
    overrides:   {key: value} or ["key=value"], applied to every run like --set.
    disperse:    {parameter: relative_sigma} or ["key=sigma"], per-run dispersion.
    envelope:    draw each run's duty cycle from this envelope (YAML); draws adds uniform
                 draws of scenario keys, {key: (lo, hi)} or ["key=lo:hi"].
    calibration: calibration JSON overriding the config's.
    threads:     runs at once; the report does not depend on it.
    """
    if isinstance(draws, dict):
        draws = [f"{k}={lo!r}:{hi!r}" for k, (lo, hi) in draws.items()]
    files = [] if data is None else [data] if isinstance(data, (str, _os.PathLike)) else list(data)
    return _core.diagnose._evaluate(
        _path(config), "" if scenario is None else _path(scenario), [_path(f) for f in files],
        runs, first_seed, _override_list(overrides), _override_list(disperse),
        "" if envelope is None else _path(envelope), [str(d) for d in draws or []],
        "" if calibration is None else _path(calibration), threads)


diagnose.run = _diagnose_run
diagnose.evaluate = _diagnose_evaluate

# ---- campaign -----------------------------------------------------------------------------------

campaign = _Namespace("campaign", "Fault-insertion campaigns (docs/campaigns.md).")


def _campaign_run(spec, store, threads=None, resume=False, max_runs=0):
    """Runs (or resumes) a campaign into a SQLite store (the CLI's `emaphm campaign run`).

    spec:     campaign specification (YAML).
    store:    result store path (SQLite); replaced unless resume=True.
    threads:  worker threads (default: the hardware's); results do not depend on it.
    resume:   complete an interrupted campaign of the same spec.
    max_runs: stop after this many runs (0 = no limit).
    Ctrl-C stops it after the runs in progress; every stored run stays, resume=True goes on.

    Returns {"planned", "already_done", "ran", "wall_s" [s], "threads", "by_status": {...}}.
    """
    return _core.campaign._run(_path(spec), _path(store), threads or 0, resume, max_runs)


def _campaign_summary(store, table=False):
    """Detection, isolation, delays [s], severity errors and false alarms of a store (the CLI's
    `emaphm campaign summary`): the dict of --json, or with table=True the printed table."""
    return _core.campaign._summary(_path(store), table)


campaign.run = _campaign_run
campaign.summary = _campaign_summary

# ---- prognose -----------------------------------------------------------------------------------

prognose = _Namespace("prognose", "Prognostics: track a severity, predict the remaining useful "
                      "life (docs/prognostics.md).")


def _prognose_run(config, data, truth_eol=None, units=None):
    """Tracks a severity series and predicts the RUL (the CLI's `emaphm prognose run`).

    config:    prognostics config (YAML, e.g. examples/prognostics/winding-insulation.yaml).
    data:      the severity series: a file (HDF5 or CSV, e.g. diagnose run's output), an
               emaphm.Result (from diagnose.run), a dict of arrays or a DataFrame.
    truth_eol: the true end of life [s]; adds the metrics (prognostic horizon, alpha-lambda).

    Returns an emaphm.Result of the predictions (time [s], RUL median and interval [s]) with
    .summary the dict of --summary-json.
    """
    path, arrays, u = _arrays(data, units)
    return _core.prognose._run(_path(config), path, arrays, u, truth_eol)


def _prognose_evaluate(config, synthetic=None, scenario=None, runs=100, first_seed=None,
                       threads=1):
    """Scores the prognoser over seeded trajectories with known end of life (the CLI's
    `emaphm prognose evaluate`, its --json report as a dict).

    Either synthetic=True (trajectories from the degradation laws, the config's evaluation
    section) or scenario=RTF.yaml (simulated run-to-failure). runs, first_seed, threads as
    the CLI's options; the result does not depend on threads.
    """
    return _core.prognose._evaluate(_path(config), bool(synthetic),
                                    "" if scenario is None else _path(scenario), runs,
                                    first_seed, threads)


prognose.run = _prognose_run
prognose.evaluate = _prognose_evaluate
