#!/usr/bin/python3
"""The experiments' report scripts on hand-made run folders whose answers are known:
scripts/experiments/craftenv_fraction.py (the "30% of the samples" reading),
offline_table.py (results/offline's table), baselines_table.py (results/baselines') and
sokoban_1m_cost.py (results/sokoban-1m's cost table).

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


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def offline_run(folder, method, scores, extra_config="", reward_model=None, updates=None,
                values=None, cpu_s=(3600.0,)):
    """An offline run folder: config.yaml, eval.csv (d4rl_score per evaluation), and the
    optional files the table reads."""
    write(f"{folder}/config.yaml", f"task: gym-hopper\nmethod: {method}\n{extra_config}")
    write(f"{folder}/eval.csv", "step,true_episode_reward,d4rl_score,success_rate\n" +
          "".join(f"{4000 * (i + 1)},0,{x},0\n" for i, x in enumerate(scores)))
    if reward_model:  # rows (accuracy, correlation) or (accuracy, correlation, epochs, kept)
        if len(reward_model[0]) == 4:
            write(f"{folder}/reward_model.csv",
                  "step,heldout_accuracy,reward_correlation,epochs,best_epoch\n" +
                  "".join(f"0,{a},{c},{e},{k}\n" for a, c, e, k in reward_model))
        else:
            write(f"{folder}/reward_model.csv", "step,heldout_accuracy,reward_correlation\n" +
                  "".join(f"0,{a},{c}\n" for a, c in reward_model))
    if updates:
        write(f"{folder}/updates.csv", "step,heldout_accuracy\n" +
              "".join(f"{s},{a}\n" for s, a in updates))
    if values:
        write(f"{folder}/values.csv", "step,q_theta_relative_bias,q_xi_relative_bias\n" +
              "".join(f"{4000 * (i + 1)},{t},{x}\n" for i, (t, x) in enumerate(values)))
    write(f"{folder}/cputime.csv", "cpu_s\n" + "".join(f"{c}\n" for c in cpu_s))


class OfflineTable(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.out = f"{self.tmp.name}/out"
        self.runs = f"{self.tmp.name}/runs"
        self.noisy = f"{self.tmp.name}/runs-noisy"
        os.makedirs(self.out)
        ds = "hopper-medium-replay"
        base = f"{self.runs}/{ds}/gym-hopper"
        for k in (1, 2):
            # Final score = the mean of the last 5 evaluations: seer 60 + k, pt 40.
            offline_run(f"{base}/seer/seed{k}", "seer", [0, 0] + [60 + k] * 5,
                        reward_model=[(0.5, 0.1), (0.9, 0.8)],
                        values=[(9, 9), (9, 9)] + [(0.1 * k, -0.2)] * 5, cpu_s=(1800.0, 1800.0))
            offline_run(f"{base}/pt/seed{k}", "pt", [40] * 7, "pt:\n  weighted_sum: false\n",
                        reward_model=[(0.7, 0.5, 10, 3 + k)], values=[(0.5, "nan")] * 7)
            offline_run(f"{base}/ipl/seed{k}", "ipl", [50] * 7,
                        updates=[(4000, 0.6), (8000, ""), (12000, 0.8)])
        # An unfinished run is left out.
        offline_run(f"{base}/seer/seed3", "seer", [99] * 3)
        write(f"{self.out}/{ds}.csv", "task,method,n,mean,std\n"
              "gym-hopper,seer,2,62.5,0.7\ngym-hopper,pt,2,40,0\ngym-hopper,ipl,2,50,0\n")
        write(f"{self.out}/{ds}_pairs.csv",
              "task,method_a,method_b,n_a,n_b,diff,ci_low,ci_high,verdict\n"
              "gym-hopper,ipl,seer,2,2,-12.5,-13,-12,seer beats ipl\n"
              "gym-hopper,ipl,pt,2,2,10,10,10,ipl beats pt\n")
        # The noisy arm: seed 1 of seer and pt under the mistake teacher.
        arm = f"{self.noisy}/{ds}-mistake/gym-hopper"
        offline_run(f"{arm}/seer/seed1", "seer", [55] * 7, reward_model=[(0.8, 0.7)])
        offline_run(f"{arm}/pt/seed1", "pt", [30] * 7, reward_model=[(0.6, 0.4)])

    def tearDown(self):
        self.tmp.cleanup()

    def table(self):
        rc, _, err = run("offline_table.py", self.out, self.runs, 28000, self.noisy)
        self.assertEqual(rc, 0, err)
        with open(f"{self.out}/table.md") as f:
            return f.read()

    def test_scores_verdicts_and_the_paper(self):
        t = self.table()
        self.assertIn("| hopper-medium-replay | — [paper 83.1 ± 15.8]", t)
        self.assertIn("62.5 ± 0.7 (2) [paper 85.3 ± 5.1]", t)
        # seer − ipl, oriented from the pair ipl − seer; pairs without seer are left out.
        self.assertIn("| hopper-medium-replay | seer − ipl | 12.5 | [12.0, 13.0] | seer beats ipl |",
                      t)
        self.assertNotIn("ipl beats pt", t)
        # The paper's "locomotion-v2 total" is the mean of its four rows (SEER 91.52); ours
        # needs all four datasets.
        self.assertIn("— (1 of 4 datasets) [paper 91.52]", t)
        self.assertIn("`pt.weighted_sum=false`", t)

    def test_the_papers_totals_are_the_means_of_its_rows(self):
        # A check of the transcription: each printed total is the mean of its four rows.
        sys.path.insert(0, SCRIPTS)
        import offline_table
        for i, total in enumerate(offline_table.PAPER_TOTAL):
            rows = [offline_table.PAPER[ds][i][0] for ds in offline_table.DATASETS]
            self.assertAlmostEqual(sum(rows) / len(rows), total, delta=0.011)

    def test_reward_models_values_and_cpu(self):
        t = self.table()
        self.assertIn("| hopper-medium-replay | seer | 2 | 0.900 ± 0.000 | 0.800 ± 0.000 | — | "
                      "— | 1.00 ± 0.00 |", t)
        # PT's epochs run and kept (4 and 5 over the seeds).
        self.assertIn("| hopper-medium-replay | pt | 2 | 0.700 ± 0.000 | 0.500 ± 0.000 | "
                      "10.0 ± 0.0 | 4.5 ± 0.7 | 1.00 ± 0.00 |", t)
        # IPL: the last logged held-out accuracy in updates.csv, no correlation.
        self.assertIn("| hopper-medium-replay | ipl | 2 | 0.800 ± 0.000 | — | — | — | "
                      "1.00 ± 0.00 |", t)
        # Value accuracy: the last 5 evaluations of each run, then over seeds (0.1 and 0.2).
        self.assertIn("| hopper-medium-replay | seer | 2 | 0.150 ± 0.071 | -0.200 ± 0.000 |", t)
        self.assertIn("| hopper-medium-replay | pt | 2 | 0.500 ± 0.000 | — |", t)

    def test_the_noisy_arm_beside_its_oracle_seed(self):
        t = self.table()
        self.assertIn("| hopper-medium-replay | mistake | seer | 55.0 | 61.0 | -6.0 | 0.800 | "
                      "0.700 | 1.00 |", t)
        self.assertIn("| hopper-medium-replay | mistake | pt | 30.0 | 40.0 | -10.0 | 0.600 | "
                      "0.400 | 1.00 |", t)


def online_run(folder, returns, values=(), cpu_s=(), sessions=1):
    """An online run folder: eval.csv every 10k steps to 100k, values.csv rows
    (step, q_min, soft_mc_return), cputime.csv rows and a log.txt with `sessions` sessions."""
    write(f"{folder}/eval.csv", "step,true_episode_reward\n" +
          "".join(f"{10000 * (i + 1)},{r}\n" for i, r in enumerate(returns)))
    write(f"{folder}/values.csv", "step,q_min,soft_mc_return\n" +
          "".join(f"{a},{b},{c}\n" for a, b, c in values))
    if cpu_s:
        write(f"{folder}/cputime.csv", "started_utc,wall_s,cpu_s,exit,commit\n" +
              "".join(f"t,0,{c},0,x\n" for c in cpu_s))
    write(f"{folder}/log.txt", "".join(f"train task with m: steps 0..100000, seed 1\nstep 5\n"
                                       for _ in range(sessions)))


class BaselinesTable(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        root = self.tmp.name
        self.out = f"{root}/out"
        os.makedirs(self.out)
        levels = {"dmc-cheetah-run": {"sac": 100, "pebble": 50, "seer": 80, "seer6": 1},
                  "dmc-walker-walk": {"sac": 200, "pebble": 100, "seer": 100, "seer6": 2}}
        lines = []
        for task, by in levels.items():
            for m, level in by.items():
                for k in (1, 2):
                    # Final score = the mean of the last 5 of 10 evaluations.
                    online_run(f"{root}/{task}/{m}/seed{k}", [0] * 5 + [level + k - 1.5] * 5,
                               values=[(10000, 99, 1), (20000, 11, 10), (30000, 11, 10)],
                               cpu_s=(1800, 1800), sessions=2 if k == 1 else 3)
                label = "seer (η = 6)" if m == "seer6" else m
                lines.append(f"{task}\t{label}\t{root}/{task}/{m}")
        # An unfinished run is left out.
        online_run(f"{root}/dmc-cheetah-run/pebble/seed3", [1000] * 4)
        self.groups = f"{root}/groups.tsv"
        write(self.groups, "\n".join(lines) + "\n")
        write(f"{self.out}/summary_dmc_pairs.csv",
              "task,method_a,method_b,n_a,n_b,diff,ci_low,ci_high,verdict\n"
              "dmc-cheetah-run,pebble,seer,2,2,-30,-31,-29,seer beats pebble\n"
              "dmc-cheetah-run,pebble,sac,2,2,-50,-51,-49,sac beats pebble\n")

    def tearDown(self):
        self.tmp.cleanup()

    def test_tables(self):
        rc, _, err = run("baselines_table.py", self.out, self.groups)
        self.assertEqual(rc, 0, err)
        with open(f"{self.out}/table.md") as f:
            t = f.read()
        self.assertIn("| dmc-cheetah-run | 100.0 ± 0.7 (2), 1.000 of sac | 50.0 ± 0.7 (2), 0.500 "
                      "of sac | 80.0 ± 0.7 (2), 0.800 of sac | 1.0 ± 0.7 (2), 0.010 of sac |", t)
        # The mean over the two tasks of the score over sac, beside the later version's.
        self.assertIn("| mean over cheetah and walker, of sac | 1.000 | 0.500 [later version "
                      "0.704] | 0.650 [later version 0.881] | 0.010 |", t)
        # seer − pebble from the pair pebble − seer; pairs without seer are left out.
        self.assertIn("| dmc-cheetah-run | pebble | 30.0 | [29.0, 31.0] | seer beats pebble |", t)
        self.assertNotIn("sac beats pebble", t)
        # Value bias: (22 − 20) / 20 over the evaluations from 20k.
        self.assertIn("| dmc-cheetah-run | seer | 2 | +10.0% ± 0.0% | +7% |", t)
        # CPU: 1 hour a run; seed 2's log has a third session without a row.
        self.assertIn("| dmc-walker-walk | pebble | 2 | 1.00 ± 0.00 | 1 of 2 |", t)
        self.assertIn("dmc-walker-walk/pebble/seed2: 2 of 3 sessions recorded, ≥ 1.00 CPU", t)


class Sokoban1mCost(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.runs = f"{self.tmp.name}/runs"
        self.out = f"{self.tmp.name}/out"

    def tearDown(self):
        self.tmp.cleanup()

    def run_folder(self, method, seed, cpu_s, sessions, last_step=1000000):
        d = f"{self.runs}/sokoban-push-7x7-2/{method}/seed{seed}"
        write(f"{d}/eval.csv", f"step,true_episode_reward\n500000,0\n{last_step},0\n")
        write(f"{d}/cputime.csv", "started_utc,wall_s,cpu_s,exit,commit\n" +
              "".join(f"t,{2 * c},{c},0,x\n" for c in cpu_s))
        write(f"{d}/log.txt", "".join(f"train sokoban-push-7x7-2 with {method}: steps 0..1000000\n"
                                      for _ in range(sessions)))

    def test_ratios_per_seed_and_lost_records(self):
        self.run_folder("seer", 1, [3600, 1800], 2)           # 1.5 h
        self.run_folder("pebble-dqn", 1, [3600], 1)           # 1.0 h
        self.run_folder("pebble", 1, [5400], 1)               # 1.5 h
        self.run_folder("seer", 2, [2400], 1)                 # 0.667 h
        self.run_folder("pebble-dqn", 2, [1800], 1)           # 0.5 h
        self.run_folder("pebble", 2, [3600], 2)               # lost a session: no ratio
        self.run_folder("pebble-dqn", 3, [3600], 1, 990000)   # unfinished: left out
        rc, _, err = run("sokoban_1m_cost.py", self.runs, self.out)
        self.assertEqual(rc, 0, err)
        with open(f"{self.out}/cost.md") as f:
            t = f.read()
        self.assertIn("| sokoban-push-7x7-2 | 1 | 1.50 | +50.0% | +0.0% |", t)
        self.assertIn("| sokoban-push-7x7-2 | 2 | 0.67 | +33.3% | — |", t)
        # Means over seeds 1-2: (50 + 33.3) / 2; pebble's only complete pair is seed 1.
        self.assertIn("| sokoban-push-7x7-2 | +41.7% ± 11.8% | +0.0% |", t)
        # CPU and wall hours over the complete records; the lost one is named, not averaged.
        self.assertIn("| sokoban-push-7x7-2 | pebble-dqn | 2 | 0.75 ± 0.35 | 1.50 ± 0.71 | 2 of 2 |", t)
        self.assertIn("| sokoban-push-7x7-2 | pebble | 2 | 1.50 | 3.00 | 1 of 2 |", t)
        self.assertIn("sokoban-push-7x7-2/pebble/seed2: 1 of 2 sessions recorded, ≥ 1.00 CPU", t)
        self.assertNotIn("seed3", t)


if __name__ == "__main__":
    unittest.main()
