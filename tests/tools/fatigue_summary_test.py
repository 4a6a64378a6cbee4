#!/usr/bin/env python3
"""tools/fatigue_summary.py: the contractions it finds in a drive (on periods of an intermittent E, windows of a
sustained one, the whole run without E), and its table and figure of a tiny run it makes (scenarios/quick.prm with
an intermittent drive of 3 cycles, 15 ms on, 10 ms off: about 10 s) against that run's force.csv, cell_states.csv,
motor_unit_states.csv and firings.csv, and the same run without motor_unit_states.csv (an older run). If these fail,
the force per contraction, the fatigue index or the per-MU A_2 peaks are taken over the wrong samples.

The program: $MUSCULUS_BINARY (ctest sets it to the built musculus), else build/musculus.
Needs numpy (ctest runs this with a Python that has it); the figure test needs matplotlib.
Run: /usr/bin/python3 tests/tools/fatigue_summary_test.py   (ctest: tools.fatigue_summary)
"""
import contextlib
import csv
import io
import math
import os
import shutil
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import fatigue_summary  # noqa: E402
import musculus  # noqa: E402

try:
    import numpy as np
except ImportError:
    np = None
needs_numpy = unittest.skipIf(np is None, f"no numpy in {sys.executable} (Debian: python3-numpy)")


@needs_numpy
class Contractions(unittest.TestCase):
    def test_intermittent_on_periods(self):
        t = np.arange(0.0, 66.0)
        E = np.where((t % 25) < 15, 0.5, 0.0)
        E[t > 65] = 0
        self.assertEqual(fatigue_summary.contractions(t, E), [(0.0, 15.0), (25.0, 40.0), (50.0, 65.0)])

    def test_a_late_start_and_the_threshold(self):
        t = np.arange(0.0, 10.0)
        E = np.array([0, 0, 0.1, 0.6, 0.6, 0.1, 0, 0, 0.6, 0.6])
        self.assertEqual(fatigue_summary.on_periods(t, E), [(2.0, 6.0), (8.0, 9.0)])
        self.assertEqual(fatigue_summary.on_periods(t, E, threshold=0.5), [(3.0, 5.0), (8.0, 9.0)])

    def test_sustained_in_windows(self):
        t = np.arange(0.0, 2501.0)
        E = np.full_like(t, 0.3)
        self.assertEqual(fatigue_summary.contractions(t, E),
                         [(0.0, 1000.0), (1000.0, 2000.0), (2000.0, 2500.0)])
        self.assertEqual(fatigue_summary.contractions(t, E, window=2500), [(0.0, 2500.0)])
        with self.assertRaisesRegex(ValueError, "--window"):
            fatigue_summary.contractions(t, E, window=0)

    def test_no_drive_is_one_period(self):
        t = np.arange(0.0, 11.0)
        self.assertEqual(fatigue_summary.contractions(t, np.full_like(t, math.nan), window=100), [(0.0, 10.0)])

    def test_missing_run_is_named(self):
        with tempfile.TemporaryDirectory() as d, contextlib.redirect_stderr(io.StringIO()) as err:
            self.assertEqual(fatigue_summary.main([os.path.join(d, "none"), "--no-figure"]), 1)
        self.assertIn("none", err.getvalue())


@needs_numpy
class IntermittentRun(unittest.TestCase):
    """scenarios/quick.prm with 3 cycles of 15 ms on, 10 ms off (65 ms), no plot: about 10 s."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = os.path.join(cls.tmp.name, "intermittent")
        cls.result = musculus.run({"Recruitment/Drive": "intermittent", "Recruitment/Intermittent level": 0.5,
                                "Recruitment/Intermittent on time": 15, "Recruitment/Intermittent off time": 10,
                                "Recruitment/Intermittent cycles": 3, "Recruitment/End time": 65},
                               scenario=os.path.join(ROOT, "scenarios", "quick.prm"), output_dir=cls.dir,
                               plot=False, echo=False)
        with contextlib.redirect_stdout(io.StringIO()) as out:
            cls.status = fatigue_summary.main([cls.dir])
        cls.out = out.getvalue()
        with open(os.path.join(cls.dir, "fatigue.csv"), newline="") as f:
            rows = list(csv.reader(f))
        cls.columns, cls.rows = rows[0], [[float(v) for v in r] for r in rows[1:]]

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def value(self, row, name):
        return self.rows[row][self.columns.index(name)]

    def test_three_contractions_of_the_duty_cycle(self):
        self.assertEqual(self.status, 0, self.out)
        self.assertEqual(len(self.rows), 3)
        for k in range(3):
            self.assertEqual(self.value(k, "contraction"), k + 1)
            self.assertEqual(self.value(k, "start_ms"), 25 * k)
            self.assertEqual(self.value(k, "end_ms"), 25 * k + 15)

    def test_force_per_contraction_from_force_csv(self):
        f = self.result.force
        t, F = f["t_ms"], f["force_above_rest_N"]
        for k in range(3):
            a, b = 25 * k, 25 * k + 15
            until = 25 * (k + 1) if k < 2 else 65
            window = (t >= a) & (t <= until)
            self.assertAlmostEqual(self.value(k, "peak_force_above_rest_N"), F[window].max(), delta=1e-12)
            self.assertAlmostEqual(self.value(k, "peak_force_N"), f["force_N"][window].max(), delta=1e-12)
            self.assertIn(self.value(k, "peak_time_ms"), t[window])
            on = (t >= a) & (t <= b)
            self.assertAlmostEqual(self.value(k, "mean_force_above_rest_N"),
                                   np.trapz(F[on], t[on]) / (b - a), delta=1e-9)
            self.assertLessEqual(self.value(k, "mean_force_above_rest_N"),
                                 self.value(k, "peak_force_above_rest_N"))

    def test_fatigue_index_is_last_over_first(self):
        first, last = self.value(0, "peak_force_above_rest_N"), self.value(2, "peak_force_above_rest_N")
        self.assertEqual(self.value(0, "peak_relative"), 1.0)
        self.assertAlmostEqual(self.value(2, "peak_relative"), last / first, delta=1e-12)
        self.assertIn(f"peak {last / first:.4g}", self.out)

    def test_cell_states_per_contraction(self):
        s = self.result.cell_states
        for ty in ("slow", "fast"):
            for state in ("K_t", "P", "P_SR", "P_C_SR"):
                self.assertIn(f"end_{ty}_{state}", self.columns)
            self.assertIn(f"peak_{ty}_A_2", self.columns)
        for k in range(3):
            row = list(s["t_ms"]).index(25 * k + 15)
            self.assertEqual(self.value(k, "end_slow_K_t"), s["slow_K_t"][row])
            self.assertEqual(self.value(k, "end_fast_P"), s["fast_P"][row])
            window = (s["t_ms"] >= 25 * k) & (s["t_ms"] <= (25 * (k + 1) if k < 2 else 65))
            self.assertEqual(self.value(k, "peak_slow_A_2"), s["slow_A_2"][window].max())

    def test_motor_units_per_contraction(self):
        states = self.result.motor_unit_states
        firings = self.result.firings
        units = fatigue_summary.motor_unit_columns(states)
        self.assertEqual([mu for mu, _, _ in units], list(range(1, 6)), "quick.prm has 5 MUs, 1-based")
        self.assertEqual([ty for _, ty, _ in units], ["slow"] * 4 + ["fast"])
        with open(os.path.join(self.dir, "fatigue_motor_units.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(list(rows[0].keys()), ["contraction", "mu", "type", "firings", "peak_A_2", "peak_relative"])
        self.assertEqual(len(rows), 3 * len(units))
        t = states["t_ms"]
        for row in rows:
            k, mu = int(row["contraction"]) - 1, int(row["mu"])
            _, ty, column = units[mu - 1]
            self.assertEqual(row["type"], ty)
            a, until = 25 * k, (25 * (k + 1) if k < 2 else 65)
            window = (t >= a) & (t <= until)
            self.assertEqual(float(row["peak_A_2"]), states[column][window].max())
            first = states[column][(t >= 0) & (t <= 25)].max()
            self.assertAlmostEqual(float(row["peak_relative"]), float(row["peak_A_2"]) / first, delta=1e-12)
            f = firings["time_ms"][firings["mu"] == mu]
            self.assertEqual(int(row["firings"]), ((f >= a) & ((f < until) if k < 2 else (f <= until))).sum())
        fired = [r for r in rows if r["contraction"] == "1" and int(r["firings"]) > 0]
        self.assertTrue(fired, "the drive at 0.5 recruits in the first contraction")
        for r in fired:
            self.assertGreater(float(r["peak_A_2"]), 2 * states[units[int(r["mu"]) - 1][2]][0],
                               "a recruited MU's A_2 rises well above rest")

    def test_a_run_without_motor_unit_states(self):
        with tempfile.TemporaryDirectory() as d:
            for name in ("force.csv", "cell_states.csv", "firings.csv"):
                shutil.copy(os.path.join(self.dir, name), d)
            with contextlib.redirect_stdout(io.StringIO()):
                self.assertEqual(fatigue_summary.main([d, "--no-figure"]), 0)
            self.assertTrue(os.path.exists(os.path.join(d, "fatigue.csv")))
            self.assertFalse(os.path.exists(os.path.join(d, "fatigue_motor_units.csv")))

    def test_figure(self):
        try:
            import matplotlib  # noqa: F401
        except ImportError:
            self.skipTest(f"no matplotlib in {sys.executable}")
        with open(os.path.join(self.dir, "fatigue.png"), "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")


if __name__ == "__main__":
    unittest.main()
