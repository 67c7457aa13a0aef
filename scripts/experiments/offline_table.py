#!/usr/bin/python3
"""The offline experiment's table in the shape of the paper's (results/offline/PLAN.md, "Report").

Reads what scripts/experiments/offline_summary.sh wrote with `seer report` (OUT/<dataset>.csv
and OUT/<dataset>_pairs.csv, D4RL-normalised final scores) and each finished run's own files
(reward_model.csv, cputime.csv), and writes OUT/table.md: per dataset and method the mean ± std
over seeds beside the paper's number, the verdict of seer against every other method, the reward
models' held-out accuracy and r̂–r correlation, and the CPU time per run.

Usage: offline_table.py OUT RUNS FINISHED_AT
"""
import csv
import os
import sys

DATASETS = ["hopper-medium-replay", "hopper-medium-expert", "walker2d-medium-replay",
            "walker2d-medium-expert"]
METHODS = ["iql", "td3bc", "mr", "lstm", "pt", "ipl", "seer"]
HEADERS = {"iql": "IQL (reward)", "td3bc": "TD3+BC (reward)", "mr": "MR", "lstm": "LSTM",
           "pt": "PT", "ipl": "IPL", "seer": "SEER"}
# The paper's offline table (mean, std over its runs), on D4RL's -v2 files with human labels at
# 1M updates: the reference beside each number, not a target.
PAPER = {
    "hopper-medium-replay": [(83.06, 15.80), (64.42, 21.52), (11.56, 30.27), (57.88, 40.63),
                             (84.54, 4.07), (73.57, 6.7), (85.29, 5.11)],
    "hopper-medium-expert": [(73.55, 41.47), (101.17, 9.07), (57.75, 23.70), (38.63, 35.58),
                             (68.96, 33.86), (74.52, 0.1), (96.75, 4.31)],
    "walker2d-medium-replay": [(73.11, 8.07), (85.62, 4.01), (72.07, 1.96), (77.00, 3.03),
                               (71.27, 10.30), (59.92, 5.1), (73.91, 1.33)],
    "walker2d-medium-expert": [(107.75, 2.02), (110.03, 0.36), (108.32, 3.87), (110.39, 0.93),
                               (110.13, 0.21), (108.51, 0.6), (110.12, 0.24)],
}


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def finished_runs(root, finished_at):
    """Run folders under root (those with a config.yaml) whose eval.csv reached finished_at."""
    runs = []
    for dirpath, _, files in os.walk(root):
        if "config.yaml" not in files or "eval.csv" not in files:
            continue
        rows = read_csv(os.path.join(dirpath, "eval.csv"))
        if rows and float(rows[-1]["step"]) >= finished_at:
            runs.append(dirpath)
    return sorted(runs)


def method_of(run):
    with open(os.path.join(run, "config.yaml")) as f:
        for line in f:
            if line.startswith("method:"):
                return line.split(":", 1)[1].strip().strip('"')
    return "?"


def mean_std(xs):
    if not xs:
        return None
    m = sum(xs) / len(xs)
    if len(xs) < 2:
        return m, float("nan")
    return m, (sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) ** 0.5


def fmt(ms, digits=1):
    if ms is None:
        return "—"
    m, s = ms
    return f"{m:.{digits}f}" if s != s else f"{m:.{digits}f} ± {s:.{digits}f}"


def main():
    out, runs_root, finished_at = sys.argv[1], sys.argv[2], float(sys.argv[3])
    lines = ["# The offline table: D4RL-normalised final scores", "",
             "Written by scripts/experiments/offline_table.py (through offline_summary.sh) from "
             "the `seer report` tables beside it and the finished runs' own files. A run's score "
             "is the mean `d4rl_score` of its last 5 evaluations; each cell is the mean ± sample "
             "std over seeds (n in brackets), then the paper's number (D4RL's own -v2 files, "
             "human labels, 1M updates: not directly comparable; results/offline/PLAN.md).", "",
             "| dataset | " + " | ".join(HEADERS[m] for m in METHODS) + " |",
             "|---|" + "---:|" * len(METHODS)]
    verdicts = []
    for ds in DATASETS:
        groups = {r["method"]: r for r in read_csv(os.path.join(out, ds + ".csv"))}
        if not groups:
            continue
        cells = []
        for i, m in enumerate(METHODS):
            paper = PAPER[ds][i]
            r = groups.get(m)
            ours = "—" if r is None else (
                f"{float(r['mean']):.1f} ± {float(r['std']):.1f} ({r['n']})")
            cells.append(f"{ours} [paper {paper[0]:.1f} ± {paper[1]:.1f}]")
        lines.append(f"| {ds} | " + " | ".join(cells) + " |")
        for p in read_csv(os.path.join(out, ds + "_pairs.csv")):
            a, b = p["method_a"], p["method_b"]
            if "seer" not in (a, b):
                continue
            # Oriented as seer − other (the verdict names the winner either way).
            sign = 1.0 if a == "seer" else -1.0
            other = b if a == "seer" else a
            diff = sign * float(p["diff"])
            if p["ci_low"] and p["ci_high"]:
                lo, hi = sorted([sign * float(p["ci_low"]), sign * float(p["ci_high"])])
                ci = f"[{lo:.1f}, {hi:.1f}]"
            else:
                ci = "—"
            verdicts.append(f"| {ds} | seer − {other} | {diff:.1f} | {ci} | {p['verdict']} |")
    lines += ["", "## SEER against each method", "",
              "95% percentile bootstrap CI of the difference of the means over seeds "
              "(`seer report`'s rule, PLAN.md \"Protocol\").", "",
              "| dataset | pair | seer − other | 95% CI | verdict |", "|---|---|---:|---|---|"]
    lines += verdicts
    # Reward models and CPU time, from every finished run.
    lines += ["", "## Reward models and CPU time", "",
              "Held-out preference accuracy and the correlation of r̂ with the true reward "
              "(reward_model.csv, the last row); CPU hours per run (cputime.csv, all its "
              "sessions). Mean ± std over seeds.", "",
              "| dataset | method | runs | held-out accuracy | r̂–r correlation | CPU hours |",
              "|---|---|---:|---:|---:|---:|"]
    for ds in DATASETS:
        by = {}
        for run in finished_runs(os.path.join(runs_root, ds), finished_at):
            by.setdefault(method_of(run), []).append(run)
        for m in METHODS:
            rs = by.get(m, [])
            if not rs:
                continue
            acc, cor, cpu = [], [], []
            for run in rs:
                rm = read_csv(os.path.join(run, "reward_model.csv"))
                if rm:
                    acc.append(float(rm[-1]["heldout_accuracy"]))
                    cor.append(float(rm[-1]["reward_correlation"]))
                ct = read_csv(os.path.join(run, "cputime.csv"))
                if ct:
                    cpu.append(sum(float(r["cpu_s"]) for r in ct) / 3600)
            lines.append(f"| {ds} | {m} | {len(rs)} | {fmt(mean_std(acc), 3)} | "
                         f"{fmt(mean_std(cor), 3)} | {fmt(mean_std(cpu), 2)} |")
    tmp = os.path.join(out, "table.md.tmp")
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, os.path.join(out, "table.md"))


if __name__ == "__main__":
    main()
