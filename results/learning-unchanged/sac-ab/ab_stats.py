#!/usr/bin/python3
"""The SAC A/B of results/learning-unchanged/sac-ab (README.md there): held-out return at 10k and
20k steps per arm, and per arm against `old` (d327ebb) the difference of means, Welch's t and
the 95% percentile bootstrap CI over seeds (10,000 resamples, fixed seed). Reads runs/<arm>/s<k>/eval.csv."""
import csv
import os
import random
import statistics as st
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'runs')
ARMS = ['old', 'new', 'novec', 'nosample']


def returns(arm, seed):
    path = os.path.join(ROOT, arm, f's{seed}', 'eval.csv')
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return {int(r['step']): float(r['true_episode_reward']) for r in csv.DictReader(f)}


def bootstrap(a, b, rng, n=10000):
    diffs = sorted(st.mean(rng.choices(b, k=len(b))) - st.mean(rng.choices(a, k=len(a)))
                   for _ in range(n))
    return diffs[int(0.025 * n)], diffs[int(0.975 * n) - 1]


def main():
    seeds = range(1, 31)
    print('| step | arm | n | mean ± std | − old | Welch t | 95% CI |')
    print('|---:|---|---:|---:|---:|---:|---|')
    for step in (10000, 20000):
        vals = {}
        for arm in ARMS:
            v = [returns(arm, s).get(step) for s in seeds]
            vals[arm] = [x for x in v if x is not None]
        for arm in ARMS:
            v = vals[arm]
            if len(v) < 2:
                continue
            row = f'| {step} | {arm} | {len(v)} | {st.mean(v):.1f} ± {st.stdev(v):.1f} |'
            if arm == 'old':
                print(row + ' | | |')
                continue
            o = vals['old']
            d = st.mean(v) - st.mean(o)
            se = (st.variance(o) / len(o) + st.variance(v) / len(v)) ** 0.5
            lo, hi = bootstrap(o, v, random.Random(0))
            print(row + f' {d:+.1f} | {d / se:.2f} | [{lo:.1f}, {hi:.1f}] |')
    print()
    print('Per seed, held-out return at 20k (' + ' / '.join(ARMS) + '):')
    for s in seeds:
        r = [returns(a, s).get(20000) for a in ARMS]
        if any(x is not None for x in r):
            print(f'- s{s}: ' + ' / '.join('—' if x is None else f'{x:.1f}' for x in r))


if __name__ == '__main__':
    sys.exit(main())
