#!/usr/bin/python3
"""results/craftenv/PLAN.md's test of the paper's sentence "in the Strip-shaped building task,
SEER surpasses PEBBLE's average performance using only 30% of the total samples".

The target is pebble's final mean score (per run: the mean of its last 5 evaluations of the true
return; then the mean over seeds). The reading is the first evaluation step at which seer's mean
curve over its seeds reaches that target, as a fraction of the run's steps. Its 95% CI resamples
the seeds of both methods (10,000 resamples, seeded); a resample whose seer curve never reaches
its target is "not reached" (ranked above every fraction), and the share of those is given.
"Reproduced" = the CI's upper end is at most 0.3.

Usage: craftenv_fraction.py SEER_DIR PEBBLE_DIR STEPS [--resamples N] [--seed S]
(SEER_DIR, PEBBLE_DIR: folders of seed*/eval.csv; runs that have not reached STEPS are left out.)
"""
import argparse
import csv
import glob
import os
import sys

import numpy as np


def curves(folder, steps):
    """The finished runs' true-return curves, as (steps array, runs × evaluations array)."""
    runs, names, grid = [], [], None
    for d in sorted(glob.glob(os.path.join(folder, "seed*"))):
        path = os.path.join(d, "eval.csv")
        if not os.path.exists(path):
            continue
        with open(path) as f:
            rows = [(int(r["step"]), float(r["true_episode_reward"])) for r in csv.DictReader(f)]
        if not rows or rows[-1][0] != steps:
            print(f"left out (not at {steps}): {d}", file=sys.stderr)
            continue
        s = np.array([r[0] for r in rows])
        if grid is None:
            grid = s
        elif not np.array_equal(grid, s):
            sys.exit(f"{d}: evaluation steps differ from the other runs of {folder}")
        runs.append([r[1] for r in rows])
        names.append(os.path.basename(d))
    if not runs:
        sys.exit(f"no run of {folder} has reached step {steps}")
    return grid, np.array(runs), names


def first_fraction(grid, seer, target, steps):
    """First step whose mean over `seer`'s rows is ≥ target, over steps; inf when never."""
    mean = seer.mean(axis=0)
    hit = np.nonzero(mean >= target)[0]
    return grid[hit[0]] / steps if hit.size else np.inf


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("seer")
    ap.add_argument("pebble")
    ap.add_argument("steps", type=int)
    ap.add_argument("--resamples", type=int, default=10000)
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args()
    grid, seer, seer_names = curves(a.seer, a.steps)
    _, pebble, pebble_names = curves(a.pebble, a.steps)
    finals = pebble[:, -5:].mean(axis=1)
    target = finals.mean()
    point = first_fraction(grid, seer, target, a.steps)
    rng = np.random.default_rng(a.seed)
    boot = np.empty(a.resamples)
    for i in range(a.resamples):
        s = seer[rng.integers(0, len(seer), len(seer))]
        t = finals[rng.integers(0, len(finals), len(finals))].mean()
        boot[i] = first_fraction(grid, s, t, a.steps)
    # Order statistics, not interpolation: inf ("not reached") sorts last and stays inf.
    lo = np.percentile(boot, 2.5, method="lower")
    hi = np.percentile(boot, 97.5, method="higher")
    fmt = lambda x: "not reached" if np.isinf(x) else f"{x:.2f}"
    print(f"seer runs: {len(seer)} ({', '.join(seer_names)}); pebble runs: {len(pebble)} "
          f"({', '.join(pebble_names)})")
    print(f"pebble's final mean score (the target): {target:.3f} "
          f"(seeds: {', '.join(f'{x:.2f}' for x in finals)})")
    print("first step at which seer's mean curve reaches it, as a fraction of the run: "
          + ("not reached" if np.isinf(point)
             else f"{point:.2f} (step {int(round(point * a.steps))} of {a.steps})"))
    print(f"95% bootstrap CI ({a.resamples} resamples of seeds, seed {a.seed}): "
          f"[{fmt(lo)}, {fmt(hi)}]; not reached in {np.isinf(boot).mean():.1%} of resamples")
    print("reproduced (CI upper end <= 0.3):", "yes" if hi <= 0.3 else "no")


if __name__ == "__main__":
    main()
