#!/usr/bin/python3
"""The offline experiment's table in the shape of the paper's (results/offline/PLAN.md, "Report").

Reads what scripts/experiments/offline_summary.sh wrote with `seer report` (OUT/<dataset>.csv
and OUT/<dataset>_pairs.csv, D4RL-normalised final scores) and each finished run's own files
(eval.csv, config.yaml, reward_model.csv or IPL's updates.csv, values.csv, cputime.csv), and
writes OUT/table.md: per dataset and method the mean ± std over seeds beside the paper's number
(and the mean over the datasets beside the paper's "locomotion-v2 total"), PT's
`pt.weighted_sum`, the verdict of seer against every other method, the reward models' held-out
accuracy and r̂–r correlation, the value accuracy (Q_θ, and seer's Q_ξ, against the discounted
Monte-Carlo return of the method's own reward), the CPU time per run, and the noisy-label arm
(NOISY/<dataset>-<teacher>/, one seed: each method's score beside its oracle-label run of the
same seed).

Usage: offline_table.py OUT RUNS FINISHED_AT [NOISY]
"""
import os
import sys

from report_lib import cpu_record, read_csv, write_whole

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

# Its "locomotion-v2 total" row, as printed (the mean of the four rows above, rounded).
PAPER_TOTAL = [84.37, 90.31, 62.43, 70.98, 83.72, 79.13, 91.52]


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


def config_value(run, dotted):
    """A key of the run's resolved config.yaml (`a.b`: key b in the top-level block a)."""
    parts = dotted.split(".")
    block = None
    with open(os.path.join(run, "config.yaml")) as f:
        for line in f:
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            key, _, value = line.strip().partition(":")
            if not line.startswith(" "):
                block = key
                if len(parts) == 1 and key == parts[0]:
                    return value.strip().strip('"')
            elif len(parts) == 2 and block == parts[0] and key == parts[1]:
                return value.strip().strip('"')
    return None


def method_of(run):
    return config_value(run, "method") or "?"


def final_of(rows, column, last=5):
    """The mean of `column` over the last `last` rows that have a number in it (seer report's
    final score); None when none has."""
    xs = []
    for r in reversed(rows):
        v = r.get(column, "")
        if v not in ("", "nan"):
            xs.append(float(v))
        if len(xs) == last:
            break
    return sum(xs) / len(xs) if xs else None


def heldout_accuracy(run):
    """The reward model's held-out accuracy and r̂–r correlation (reward_model.csv, the last
    row); IPL has no reward model and logs its held-out accuracy in updates.csv."""
    rm = read_csv(os.path.join(run, "reward_model.csv"))
    if rm:
        return float(rm[-1]["heldout_accuracy"]), float(rm[-1]["reward_correlation"])
    acc = final_of(read_csv(os.path.join(run, "updates.csv")), "heldout_accuracy", last=1)
    return acc, None


def epochs_of(run):
    """The reward model's epochs run and kept (reward_model.csv's epochs, best_epoch); None for
    either where the file has no such column (IPL, older files)."""
    rm = read_csv(os.path.join(run, "reward_model.csv"))
    if not rm:
        return None, None
    get = lambda k: float(rm[-1][k]) if rm[-1].get(k) not in (None, "") else None
    return get("epochs"), get("best_epoch")


def cpu_hours(run):
    cpu, _, rows, _ = cpu_record(run)
    return cpu if rows else None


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


def noisy_section(noisy_root, by_dataset, finished_at):
    """The noisy-label arm: NOISY/<dataset>-<teacher>/ holds seed 1 of mr, pt and seer under that
    teacher's labels; each is set beside the same method's oracle-label run of seed 1."""
    lines = ["", "## The noisy-label arm (seed 1)", "",
             "Labels from B-Pref's `mistake` teacher (ε = 0.1) or the oracle with a calibrated "
             "share of equal labels (`equal`: PT's human files' shares), on the medium-replay "
             "datasets; one seed (PLAN.md), so no confidence interval and no verdict: the "
             "differences below are single runs. Final D4RL-normalised score (last 5 "
             "evaluations); the oracle column is the main arm's seed 1; held-out accuracy is "
             "against the teacher's own (noisy) held-out labels, the r̂–r correlation against "
             "the true reward.", "",
             "| dataset | teacher | method | score | oracle labels, seed 1 | difference | "
             "held-out accuracy | r̂–r correlation | CPU hours |",
             "|---|---|---|---:|---:|---:|---:|---:|---:|"]
    for arm in sorted(os.listdir(noisy_root)):
        ds, _, teacher = arm.rpartition("-")
        if ds not in by_dataset:
            continue
        runs = finished_runs(os.path.join(noisy_root, arm), finished_at)
        for m in METHODS:
            for run in (r for r in runs if method_of(r) == m):
                score = final_of(read_csv(os.path.join(run, "eval.csv")), "d4rl_score")
                oracle = [final_of(read_csv(os.path.join(r, "eval.csv")), "d4rl_score")
                          for r in by_dataset[ds].get(m, [])
                          if os.path.basename(r) == os.path.basename(run)]
                ref = oracle[0] if oracle else None
                acc, cor = heldout_accuracy(run)
                h = cpu_hours(run)
                num = lambda x, d=1: "—" if x is None else f"{x:.{d}f}"
                diff = None if score is None or ref is None else score - ref
                lines.append(f"| {ds} | {teacher} | {m} | {num(score)} | {num(ref)} | "
                             f"{'—' if diff is None else f'{diff:+.1f}'} | {num(acc, 3)} | "
                             f"{num(cor, 3)} | {num(h, 2)} |")
    return lines


def main():
    out, runs_root, finished_at = sys.argv[1], sys.argv[2], float(sys.argv[3])
    noisy_root = sys.argv[4] if len(sys.argv) > 4 else None
    lines = ["# The offline table: D4RL-normalised final scores", "",
             "Written by scripts/experiments/offline_table.py (through offline_summary.sh) from "
             "the `seer report` tables beside it and the finished runs' own files. A run's score "
             "is the mean `d4rl_score` of its last 5 evaluations; each cell is the mean ± sample "
             "std over seeds (n in brackets), then the paper's number (D4RL's own -v2 files, "
             "human labels, 1M updates: not directly comparable; results/offline/PLAN.md).", "",
             "| dataset | " + " | ".join(HEADERS[m] for m in METHODS) + " |",
             "|---|" + "---:|" * len(METHODS)]
    verdicts = []
    means = {m: [] for m in METHODS}  # per method, its mean score on each dataset that has it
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
            if r is not None:
                means[m].append(float(r["mean"]))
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
    # The paper's "locomotion-v2 total" is the mean of its four rows.
    cells = []
    for i, m in enumerate(METHODS):
        total = PAPER_TOTAL[i]
        ours = (f"{sum(means[m]) / len(means[m]):.1f}" if len(means[m]) == len(DATASETS)
                else f"— ({len(means[m])} of {len(DATASETS)} datasets)")
        cells.append(f"{ours} [paper {total:.2f}]")
    lines.append("| mean over the datasets | " + " | ".join(cells) + " |")
    pt_settings = sorted({config_value(r, "pt.weighted_sum") or "?"
                          for ds in DATASETS
                          for r in finished_runs(os.path.join(runs_root, ds), finished_at)
                          if method_of(r) == "pt"})
    if pt_settings:
        lines += ["", "PT's runs in this table: `pt.weighted_sum=" + ", ".join(pt_settings) +
                  "` (false: the segment score is the mean of the per-step rewards, PT's README "
                  "run; true: the preference attention's weighted sum, the paper's description)."]
    lines += ["", "## SEER against each method", "",
              "95% percentile bootstrap CI of the difference of the means over seeds "
              "(`seer report`'s rule, PLAN.md \"Protocol\").", "",
              "| dataset | pair | seer − other | 95% CI | verdict |", "|---|---|---:|---|---|"]
    lines += verdicts
    # Reward models and CPU time, from every finished run.
    lines += ["", "## Reward models and CPU time", "",
              "Held-out preference accuracy and the correlation of r̂ with the true reward "
              "(reward_model.csv, the last row); the reward model's epochs run and the epoch "
              "kept (PT and LSTM: the best held-out loss; the ensemble: its last); CPU hours per "
              "run (cputime.csv, all its sessions). Mean ± std over seeds.", "",
              "| dataset | method | runs | held-out accuracy | r̂–r correlation | epochs run | "
              "epoch kept | CPU hours |",
              "|---|---|---:|---:|---:|---:|---:|---:|"]
    by_dataset = {}
    for ds in DATASETS:
        by = {}
        for run in finished_runs(os.path.join(runs_root, ds), finished_at):
            by.setdefault(method_of(run), []).append(run)
        by_dataset[ds] = by
        for m in METHODS:
            rs = by.get(m, [])
            if not rs:
                continue
            acc, cor, cpu, run_e, kept_e = [], [], [], [], []
            for run in rs:
                a, c = heldout_accuracy(run)
                if a is not None:
                    acc.append(a)
                if c is not None:
                    cor.append(c)
                e, k = epochs_of(run)
                if e is not None:
                    run_e.append(e)
                if k is not None:
                    kept_e.append(k)
                h = cpu_hours(run)
                if h is not None:
                    cpu.append(h)
            lines.append(f"| {ds} | {m} | {len(rs)} | {fmt(mean_std(acc), 3)} | "
                         f"{fmt(mean_std(cor), 3)} | {fmt(mean_std(run_e), 1)} | "
                         f"{fmt(mean_std(kept_e), 1)} | {fmt(mean_std(cpu), 2)} |")
    lines += ["", "IPL has no reward model: its held-out accuracy is that of its implied "
              "segment returns (updates.csv), and it has no r̂–r correlation."]

    # Value accuracy (values.csv): (mean Q − mean MC return) / |mean MC return| on each
    # evaluation's episodes, averaged over the last 5 evaluations, then over seeds.
    lines += ["", "## Value accuracy", "",
              "Relative bias of Q against the discounted Monte-Carlo return of the method's own "
              "training reward (the dataset's reward transform applied; IPL's r = Q − γV(s′)) on "
              "the evaluation episodes under the mean action (values.csv; the last 5 "
              "evaluations, then mean ± std over seeds). 0 is exact, +0.1 overestimates by 10%. "
              "For seer both its critic Q_θ and its conservative Q_ξ.", "",
              "| dataset | method | runs | Q_θ relative bias | Q_ξ relative bias |",
              "|---|---|---:|---:|---:|"]
    for ds in DATASETS:
        for m in METHODS:
            rs = by_dataset[ds].get(m, [])
            if not rs:
                continue
            qt, qx = [], []
            for run in rs:
                rows = read_csv(os.path.join(run, "values.csv"))
                for col, xs in (("q_theta_relative_bias", qt), ("q_xi_relative_bias", qx)):
                    v = final_of(rows, col)
                    if v is not None:
                        xs.append(v)
            lines.append(f"| {ds} | {m} | {len(rs)} | {fmt(mean_std(qt), 3)} | "
                         f"{fmt(mean_std(qx), 3) if qx else '—'} |")

    if noisy_root and os.path.isdir(noisy_root):
        lines += noisy_section(noisy_root, by_dataset, finished_at)
    write_whole(os.path.join(out, "table.md"), lines)


if __name__ == "__main__":
    main()
