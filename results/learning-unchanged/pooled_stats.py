#!/usr/bin/python3
"""PLAN.md change 5's pooled reading: final scores (the mean of a run's last 5 evaluations of the
true return, as `seer report`) of groups of run folders, each group's mean ± sample std and count
of runs below 10 (staying at the maximum entropy), and for each pair the 95% percentile bootstrap
CI of mean(A) − mean(B) (seeds resampled within each group, 10,000 resamples, seed 0).

Usage: pooled_stats.py NAME=RUN[,RUN...] NAME=RUN[,RUN...] ...   (only runs at step 100000 count)
"""
import csv
import os
import random
import statistics as st
import sys

STEPS = 100000


def final(run):
    with open(os.path.join(run, 'eval.csv')) as f:
        rows = [(int(r['step']), float(r['true_episode_reward'])) for r in csv.DictReader(f)]
    if not rows or rows[-1][0] != STEPS:
        return None
    return st.mean(r for _, r in rows[-5:])


def bootstrap(a, b, rng, n=10000):
    d = sorted(st.mean(rng.choices(a, k=len(a))) - st.mean(rng.choices(b, k=len(b)))
               for _ in range(n))
    return d[int(0.025 * n)], d[int(0.975 * n) - 1]


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    groups = {}
    for arg in sys.argv[1:]:
        name, _, runs = arg.partition('=')
        scores = [final(r) for r in runs.split(',')]
        left = [r for r, s in zip(runs.split(','), scores) if s is None]
        if left:
            print(f'left out (not at {STEPS}): {", ".join(left)}', file=sys.stderr)
        groups[name] = [s for s in scores if s is not None]
    print('| group | n | final scores | mean ± std | runs < 10 |')
    print('|---|---:|---|---:|---:|')
    for name, v in groups.items():
        sd = f'{st.stdev(v):.1f}' if len(v) > 1 else '—'
        print(f'| {name} | {len(v)} | {", ".join(f"{x:.1f}" for x in v)} | {st.mean(v):.1f} ± {sd} |'
              f' {sum(x < 10 for x in v)} of {len(v)} |')
    print()
    print('| A | B | A − B | 95% CI |')
    print('|---|---|---:|---|')
    names = list(groups)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            lo, hi = bootstrap(groups[a], groups[b], random.Random(0))
            d = st.mean(groups[a]) - st.mean(groups[b])
            print(f'| {a} | {b} | {d:+.1f} | [{lo:.1f}, {hi:.1f}] |')


if __name__ == '__main__':
    main()
