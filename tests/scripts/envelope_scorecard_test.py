"""examples/diagnosis/envelope-scorecard.py on hand-made evaluation reports: each row's figure,
its target and its verdict, worked out by hand; bad reports exit 2 without writing the JSON."""

import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "examples", "diagnosis", "envelope-scorecard.py")
spec = importlib.util.spec_from_file_location("scorecard", SCRIPT)
sc = importlib.util.module_from_spec(spec)
spec.loader.exec_module(sc)

NO_MODES = {m: {"runs": 0, "runs_at_end": 0} for m in sc.MODES}


def run(seed, modes, healthy_alarms=0):
    iso = {m: {"runs": 1 if m in modes else 0, "runs_at_end": 1 if m in modes else 0}
           for m in sc.MODES}
    return {"seed": seed, "runs_isolated": iso,
            "false_alarms": {"any_mode_in_healthy_time": {"count": healthy_alarms}}}


def delays(onsets=0, missed=0, median=None, mean=None):
    d = {"onsets": onsets, "missed": missed, "all": {"count": onsets - missed}}
    if median is not None:
        d["all"].update(median_s=median, mean_s=mean, p90_s=median, max_s=median)
    return d


def report(runs, **kw):
    j = {"runs": len(runs), "runs_detail": runs, "runs_isolated": dict(NO_MODES),
         "detection_delay": {m: delays() for m in ("winding_short", "bearing_wear",
                                                   "position_sensor")},
         "false_alarms": {"any_mode_in_healthy_time": {"count": 0, "healthy_hours": 0.0}},
         "severity": {}, "isolation": {"accuracy_of_detected": None}}
    j.update(kw)
    return j


class Scorecard(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp()

    def write(self, name, j):
        with open(os.path.join(self.dir, name + ".json"), "w") as f:
            json.dump(j, f)

    def rows(self):
        return {(r["draw"], r["target"]): r for r in sc.score(self.dir)}

    def test_healthy_chunks_are_pooled(self):
        # 1 alarm in 4.0 h and none in 6.0 h: 1 in 10 h, 0.1 per h, met (<= 0.1 over >= 10 h);
        # upper bound chi2_0.95(4) / 2 / 10 h = 0.4744 per h.
        self.write("healthy-0", report([], false_alarms={
            "any_mode_in_healthy_time": {"count": 1, "healthy_hours": 4.0},
            "unknown": {"count": 1}}))
        self.write("healthy-1", report([], false_alarms={
            "any_mode_in_healthy_time": {"count": 0, "healthy_hours": 6.0}}))
        r = self.rows()[("healthy", "false alarms per hour")]
        self.assertAlmostEqual(r["figure"], 0.1)
        self.assertTrue(r["met"])
        self.assertIn("1 in 10.00 h, 95 % upper bound 0.474 per h (unknown 1)", r["detail"])
        self.assertAlmostEqual(sc.poisson_upper_95(0), 2.995732, places=5)
        self.assertAlmostEqual(sc.poisson_upper_95(2), 6.295794, places=5)
        # The same rate over 9 h is not shown: not met.
        os.remove(os.path.join(self.dir, "healthy-1.json"))
        self.write("healthy-1", report([], false_alarms={
            "any_mode_in_healthy_time": {"count": 0, "healthy_hours": 5.0}}))
        self.assertFalse(self.rows()[("healthy", "false alarms per hour")]["met"])

    def test_winding_rows(self):
        # 99 of 100 detected (met), median 1.2 s (missed), severity pooled over 30 mild windows
        # at 2 % FS and 10 moderate-severe at 6 % FS: sqrt((30 * 4 + 10 * 36) / 40) = 3.4641.
        runs = [run(1, {"winding_short"}), run(2, {"winding_short", "bearing_wear"}),
                run(3, {"winding_short"}, healthy_alarms=1)]
        sev = {"windows_mild": 30, "rmse_mild_tracked_pct_fs": 2.0,
               "windows_moderate_severe": 10, "rmse_moderate_severe_tracked_pct_fs": 6.0,
               "full_scale": 1.0}
        self.write("winding-short", report(
            runs, severity={"winding_short": sev},
            detection_delay={"winding_short": delays(100, 1, 1.2, 1.3)},
            isolation={"accuracy_of_detected": 0.975, "correct_windows": 39,
                       "detected_windows": 40}))
        r = self.rows()
        self.assertAlmostEqual(r[("winding-short", "detection")]["figure"], 0.99)
        self.assertTrue(r[("winding-short", "detection")]["met"])
        self.assertTrue(r[("winding-short", "isolation")]["met"])
        self.assertFalse(r[("winding-short", "median delay [s]")]["met"])
        self.assertAlmostEqual(r[("winding-short", "severity RMSE [% FS]")]["figure"], 3.4641016,
                               places=6)
        self.assertFalse(r[("winding-short", "severity RMSE [% FS]")]["met"])
        self.assertEqual(r[("winding-short", "alarms before the onset")]["figure"], 1)
        self.assertFalse(r[("winding-short", "alarms before the onset")]["met"])
        self.assertAlmostEqual(r[("winding-short", "runs with another mode")]["figure"], 1 / 3)

    def test_bearing_rmse_in_percent_of_capacity(self):
        # 1.0 % FS with FS 0.2 of capacity: 0.2 % of capacity (met); 1 of 50 runs with
        # another mode: 2 % (met, <= 2 %).
        runs = [run(s, {"bearing_wear"}) for s in range(49)] + [run(99, {"bearing_wear",
                                                                       "winding_short"})]
        sev = {"windows_mild": 5, "rmse_mild_tracked_pct_fs": 1.0, "full_scale": 0.2}
        self.write("bearing-wear", report(runs, severity={"bearing_wear": sev}))
        r = self.rows()
        self.assertAlmostEqual(r[("bearing-wear", "severity RMSE [% of capacity]")]["figure"], 0.2)
        self.assertTrue(r[("bearing-wear", "runs with another mode")]["met"])
        self.assertIn("[99]", r[("bearing-wear", "runs with another mode")]["detail"])

    def test_final_bias_error_every_run(self):
        self.write("position-bias-pos", report([], final_severity={"position_sensor": {
            "runs": 4, "median_relative_error": 0.01, "max_relative_error": 0.06,
            "runs_within_5pct": 3}}))
        r = self.rows()[("position-bias-pos", "final bias error")]
        self.assertFalse(r["met"])
        self.assertIn("3 of 4", r["detail"])

    def test_separation_classes(self):
        # Backlash: its group partner position_sensor is allowed; bearing_wear is another mode.
        runs = [run(1, {"backlash", "position_sensor"}), run(2, {"position_sensor"}),
                run(3, {"unknown"}), run(4, set()), run(5, {"bearing_wear"})]
        self.write("backlash", report(runs))
        r = self.rows()[("backlash", "isolated as backlash (or unknown), not as another mode")]
        self.assertAlmostEqual(r["figure"], 0.2)
        self.assertFalse(r["met"])
        self.assertIn("backlash 1, unknown 2, another mode 1, no alarm 1 of 5; detected 4",
                      r["detail"])
        # A current-sensor bias has no mode: unknown is right, winding_short is not.
        self.write("current-sensor-bias", report([run(1, {"unknown"}), run(2, {"unknown"})]))
        r = self.rows()[("current-sensor-bias", "reported as unknown, not as another mode")]
        self.assertTrue(r["met"])

    def test_fail_on_miss(self):
        # One met row: exit 0 with or without the flag; add a missed one: exit 1 with it only,
        # and the JSON is written either way.
        self.write("healthy", report([], false_alarms={
            "any_mode_in_healthy_time": {"count": 0, "healthy_hours": 10.0}}))
        cmd = [sys.executable, SCRIPT, self.dir, "--fail-on-miss"]
        self.assertEqual(subprocess.run(cmd, capture_output=True).returncode, 0)
        self.write("position-bias-pos", report([], final_severity={"position_sensor": {
            "runs": 2, "median_relative_error": 0.04, "max_relative_error": 0.06,
            "runs_within_5pct": 1}}))
        out = os.path.join(self.dir, "sc.json")
        p = subprocess.run(cmd + ["--json", out], capture_output=True, text=True)
        self.assertEqual(p.returncode, 1)
        self.assertIn("1 target(s) not met", p.stderr)
        self.assertTrue(os.path.exists(out))
        self.assertEqual(subprocess.run(cmd[:-1], capture_output=True).returncode, 0)

    def test_bad_report_exits_2_and_writes_nothing(self):
        with open(os.path.join(self.dir, "healthy-0.json"), "w") as f:
            f.write('{"runs": 3,\n "oops"}')
        out = os.path.join(self.dir, "scorecard.json")
        p = subprocess.run([sys.executable, SCRIPT, self.dir, "--json", out],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 2)
        self.assertIn("healthy-0.json:2:", p.stderr)
        self.assertFalse(os.path.exists(out))
        self.write("healthy-0", {"runs": 3})
        p = subprocess.run([sys.executable, SCRIPT, self.dir], capture_output=True, text=True)
        self.assertEqual(p.returncode, 2)
        self.assertIn("key 'runs_detail' missing", p.stderr)


if __name__ == "__main__":
    unittest.main()
