#!/usr/bin/python3
"""results/baselines' report tables (results/baselines/PLAN.md, "Evaluation"), written into
OUT/table.md from what baselines_summary.sh wrote with `seer report` (OUT/summary_dmc.csv and
its _pairs.csv: final scores and the bootstrap comparisons) and the runs' own files:

- per DMC task, each method's final score and its score over SAC with the true reward, and the
  mean of that ratio over the two tasks beside the later version's Table 1;
- the committed η = 6 seer runs (results/dmc/runs), labelled, beside the η = 0.1 ones;
- SEER (η = 0.1) against pebble, surf and mrn per task: the verdict by the 95% bootstrap CI;
- the value bias of every method, (Σ min(Q_1, Q_2) − Σ G) / |Σ G| from values.csv over the
  evaluations from step 20,000 (`seer report`'s definition), beside the later version's figure;
- CPU hours per run from cputime.csv, with the runs whose record misses a session named;
- quadruped walk (exploratory): scores and n only, no verdict.

Usage: baselines_table.py OUT GROUPS_FILE
GROUPS_FILE: one line per group, `task<TAB>label<TAB>folder` (folder holds seed*/ run folders).
"""
import glob
import math
import os
import sys

from report_lib import cpu_record, read_csv, write_whole

FINISHED_AT = 100000
VALUES_FROM = 20000
DMC = ["dmc-cheetah-run", "dmc-walker-walk"]
ORDER = ["sac", "pebble", "surf", "mrn", "seer", "seer (η = 6)"]
# The later version's Table 1 (mean over its DMC tasks of the score over SAC) and its value-bias
# figure on cheetah run: quoted as the later version's, not targets.
TABLE1 = {"pebble": 0.704, "surf": 0.55, "mrn": 0.781, "seer": 0.881}
PAPER_BIAS = {"surf": 0.32, "mrn": 0.25, "seer": 0.07}


def finished(folder):
    """The seed folders under `folder` whose eval.csv reached FINISHED_AT."""
    runs = []
    for d in sorted(glob.glob(os.path.join(folder, "seed*"))):
        rows = read_csv(os.path.join(d, "eval.csv"))
        if rows and float(rows[-1]["step"]) >= FINISHED_AT:
            runs.append(d)
    return runs


def final_score(run, last=5):
    rows = read_csv(os.path.join(run, "eval.csv"))[-last:]
    return sum(float(r["true_episode_reward"]) for r in rows) / len(rows)


def relative_bias(run):
    """(Σ q_min − Σ soft_mc_return) / |Σ soft_mc_return| over evaluations at steps ≥ 20,000."""
    sq = sg = 0.0
    n = 0
    for r in read_csv(os.path.join(run, "values.csv")):
        try:
            step, q, g = float(r["step"]), float(r["q_min"]), float(r["soft_mc_return"])
        except (KeyError, ValueError):
            continue
        if step < VALUES_FROM or not (math.isfinite(q) and math.isfinite(g)):
            continue
        sq, sg, n = sq + q, sg + g, n + 1
    return (sq - sg) / abs(sg) if n and sg else None


def mean_std(xs):
    if not xs:
        return None, None
    m = sum(xs) / len(xs)
    s = (sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) ** 0.5 if len(xs) > 1 else None
    return m, s


def fmt(m, s, digits=1, pct=False):
    if m is None:
        return "—"
    k = 100 if pct else 1
    unit = "%" if pct else ""
    text = f"{k * m:+.{digits}f}{unit}" if pct else f"{m:.{digits}f}"
    return text if s is None else f"{text} ± {k * s:.{digits}f}{unit}"


def main():
    out, groups_file = sys.argv[1], sys.argv[2]
    groups = {}  # (task, label) -> finished runs
    with open(groups_file) as f:
        for line in f:
            if line.strip():
                task, label, folder = line.rstrip("\n").split("\t")
                groups.setdefault((task, label), []).extend(finished(folder))
    labels = sorted({l for _, l in groups}, key=lambda l: ORDER.index(l) if l in ORDER else 99)
    lines = ["# SURF and MRN beside PEBBLE, SEER and SAC: the tables", "",
             "Written by scripts/experiments/baselines_table.py (through baselines_summary.sh) "
             f"from the runs finished at {FINISHED_AT} steps. Final score = the mean true return "
             "of a run's last 5 evaluations (60k–100k); mean ± sample std over seeds (n). "
             "`seer` is the continuous preset at η = 0.1 (results/dmc/eta/eta0.1); "
             "`seer (η = 6)` is results/dmc's committed runs at the earlier default, kept and "
             "labelled.", ""]

    # Scores and score over SAC.
    lines += ["## Scores and score over SAC (true reward)", "",
              "| task | " + " | ".join(labels) + " |", "|---|" + "---:|" * len(labels)]
    ratios = {l: [] for l in labels}
    for task in DMC + ["dmc-quadruped-walk"]:
        if not any(t == task for t, _ in groups):
            continue
        sac = mean_std([final_score(r) for r in groups.get((task, "sac"), [])])[0]
        cells = []
        for l in labels:
            runs = groups.get((task, l), [])
            m, s = mean_std([final_score(r) for r in runs])
            if m is None:
                cells.append("—")
                continue
            cell = f"{fmt(m, s)} ({len(runs)})"
            if sac:
                cell += f", {m / sac:.3f} of sac"
                if task in DMC:
                    ratios[l].append(m / sac)
            cells.append(cell)
        lines.append(f"| {task} | " + " | ".join(cells) + " |")
    cells = []
    for l in labels:
        r = ratios[l]
        ours = f"{sum(r) / len(r):.3f}" if len(r) == len(DMC) else f"— ({len(r)} of {len(DMC)})"
        paper = TABLE1.get(l)
        cells.append(ours + (f" [later version {paper:.3f}]" if paper else ""))
    lines.append("| mean over cheetah and walker, of sac | " + " | ".join(cells) + " |")
    lines += ["", "The later version's Table 1 averages its own DMC tasks at its scale (1M-step "
              "runs, 1024-wide networks, GPU); ours is two tasks at 100k steps (results/dmc's "
              "protocol). Quadruped walk is exploratory (3 seeds, 100k steps): no verdict."]

    # SEER against each method, from seer report's pairs.
    lines += ["", "## SEER (η = 0.1) against each method", "",
              "95% percentile bootstrap CI of mean(seer) − mean(X) over seeds (10,000 resamples; "
              "`seer report`, summary_dmc_pairs.csv). Quadruped walk has none (PLAN.md).", "",
              "| task | X | seer − X | 95% CI | verdict |", "|---|---|---:|---|---|"]
    for p in read_csv(os.path.join(out, "summary_dmc_pairs.csv")):
        a, b = p["method_a"], p["method_b"]
        if "seer" not in (a, b) or p["task"] not in DMC:
            continue
        sign = 1.0 if a == "seer" else -1.0
        other = b if a == "seer" else a
        ci = "—"
        if p["ci_low"] and p["ci_high"]:
            lo, hi = sorted([sign * float(p["ci_low"]), sign * float(p["ci_high"])])
            ci = f"[{lo:.1f}, {hi:.1f}]"
        lines.append(f"| {p['task']} | {other} | {sign * float(p['diff']):.1f} | {ci} | "
                     f"{p['verdict']} |")

    # Value bias.
    lines += ["", "## Value bias", "",
              "(Σ min(Q_1, Q_2) − Σ G) / |Σ G| over the evaluations from step 20,000, G the "
              "soft Monte-Carlo return of the reward the critic is trained on (r̂; the true "
              "reward for sac) under the policy; mean ± std over runs. Positive = "
              "overestimation. The later version's figure (cheetah run): SURF +32%, MRN +25%, "
              "SEER +7%.", "",
              "| task | method | runs | relative bias | later version |", "|---|---|---:|---:|---:|"]
    for task in DMC + ["dmc-quadruped-walk"]:
        for l in labels:
            runs = groups.get((task, l), [])
            b = [x for x in (relative_bias(r) for r in runs) if x is not None]
            if not b:
                continue
            m, s = mean_std(b)
            paper = PAPER_BIAS.get(l) if task == "dmc-cheetah-run" else None
            lines.append(f"| {task} | {l} | {len(b)} | {fmt(m, s, pct=True)} | "
                         f"{'—' if paper is None else f'+{100 * paper:.0f}%'} |")

    # CPU time.
    lines += ["", "## CPU time per run", "",
              "CPU hours from cputime.csv (getrusage of the trainer through the driver, one row "
              "per session). A run whose log.txt has more training sessions than cputime.csv has "
              "rows lost a session's record (its CPU is then a lower bound) and is named below.",
              "", "| task | method | runs | CPU hours | complete records |",
              "|---|---|---:|---:|---:|"]
    partial = []
    for task in DMC + ["dmc-quadruped-walk"]:
        for l in labels:
            runs = groups.get((task, l), [])
            if not runs:
                continue
            hours, complete = [], 0
            for r in runs:
                h, _, rows, sessions = cpu_record(r)
                if rows == 0:
                    continue
                hours.append(h)
                if rows >= sessions:
                    complete += 1
                else:
                    partial.append(f"{r}: {rows} of {sessions} sessions recorded, "
                                   f"≥ {h:.2f} CPU hours")
            if hours:
                m, s = mean_std(hours)
                lines.append(f"| {task} | {l} | {len(hours)} | {fmt(m, s, 2)} | "
                             f"{complete} of {len(hours)} |")
    if partial:
        lines += ["", "Runs with a lost session record:", ""] + [f"- {p}" for p in partial]

    write_whole(os.path.join(out, "table.md"), lines)


if __name__ == "__main__":
    main()
