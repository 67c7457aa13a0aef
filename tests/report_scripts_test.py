#!/usr/bin/python3
"""The experiments' report scripts on hand-made run folders whose answers are known:
scripts/experiments/craftenv_fraction.py (the "30% of the samples" reading).

Usage: report_scripts_test.py SOURCE_DIR (run by ctest; /usr/bin/python3 with python3-numpy).
"""
import os
import subprocess
import sys
import tempfile
import unittest

SRC = os.path.abspath(sys.argv.pop(1) if len(sys.argv) > 1 else os.getcwd())
SCRIPTS = os.path.join(SRC, "scripts", "experiments")


def write_eval(folder, steps, returns):
    """A seed folder's eval.csv with the columns the scripts read."""
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "eval.csv"), "w") as f:
        f.write("step,true_episode_reward,success_rate\n")
        for s, r in zip(steps, returns):
            f.write(f"{s},{r},0\n")


def run(script, *args):
    p = subprocess.run(["/usr/bin/python3", os.path.join(SCRIPTS, script), *map(str, args)],
                       capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


class CraftenvFraction(unittest.TestCase):
    """pebble's final means are 5 and 7 (target 6); seer's curves climb by 1 every 10 steps."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = self.tmp.name
        self.grid = list(range(10, 101, 10))
        for k, level in ((1, 5.0), (2, 7.0)):
            write_eval(f"{self.root}/pebble/seed{k}", self.grid, [level] * 10)

    def tearDown(self):
        self.tmp.cleanup()

    def test_first_crossing_and_its_interval(self):
        for k in (1, 2):
            write_eval(f"{self.root}/seer/seed{k}", self.grid, [s / 10 for s in self.grid])
        rc, out, err = run("craftenv_fraction.py", f"{self.root}/seer", f"{self.root}/pebble", 100,
                           "--resamples", 2000)
        self.assertEqual(rc, 0, err)
        self.assertIn("the target): 6.000", out)
        # The mean curve reaches 6 at step 60; resampled targets are 5, 6 or 7.
        self.assertIn("of the run: 0.60 (step 60 of 100)", out)
        self.assertIn("[0.50, 0.70]; not reached in 0.0% of resamples", out)
        self.assertIn("reproduced (CI upper end <= 0.3): no", out)

    def test_a_curve_that_stays_below_is_not_reached(self):
        for k in (1, 2):
            write_eval(f"{self.root}/seer/seed{k}", self.grid, [4.0] * 10)
        # An unfinished run is left out, not averaged in.
        write_eval(f"{self.root}/seer/seed3", self.grid[:5], [100.0] * 5)
        rc, out, err = run("craftenv_fraction.py", f"{self.root}/seer", f"{self.root}/pebble", 100,
                           "--resamples", 500)
        self.assertEqual(rc, 0, err)
        self.assertIn("seer runs: 2 (seed1, seed2)", out)
        self.assertIn("left out (not at 100)", err)
        self.assertIn("of the run: not reached", out)
        self.assertIn("[not reached, not reached]; not reached in 100.0%", out)

    def test_an_early_win_is_reproduced(self):
        write_eval(f"{self.root}/seer/seed1", self.grid, [0, 0, 9] + [9] * 7)
        write_eval(f"{self.root}/seer/seed2", self.grid, [0, 8, 8] + [8] * 7)
        rc, out, _ = run("craftenv_fraction.py", f"{self.root}/seer", f"{self.root}/pebble", 100,
                         "--resamples", 1000)
        self.assertEqual(rc, 0)
        # Means 0, 4, 8.5: first >= 6 at step 30; a resample of seed 2 alone reaches 7 at step 20.
        self.assertIn("of the run: 0.30 (step 30 of 100)", out)
        self.assertIn("reproduced (CI upper end <= 0.3): yes", out)

    def test_mismatched_evaluation_steps_are_refused(self):
        write_eval(f"{self.root}/seer/seed1", self.grid, [1] * 10)
        write_eval(f"{self.root}/seer/seed2", [s + 1 for s in self.grid[:-1]] + [100], [1] * 10)
        rc, _, err = run("craftenv_fraction.py", f"{self.root}/seer", f"{self.root}/pebble", 100)
        self.assertNotEqual(rc, 0)
        self.assertIn("evaluation steps differ", err)


if __name__ == "__main__":
    unittest.main()
