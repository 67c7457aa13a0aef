"""Tabulates bench/one_run_table.sh's raw outputs: medians over the repetitions, before and after."""
import json
import re
import statistics
import sys

out, reps, before = sys.argv[1], int(sys.argv[2]), sys.argv[3][:7]


def bench_runs(kind, version):
    runs = []
    for r in range(1, reps + 1):
        with open(f"{out}/{kind}.{version}.{r}.json") as f:
            runs.append({b["name"]: b for b in json.load(f)["benchmarks"]})
    return runs


def loop_windows(version):
    """{window: {method: [s per 1000 steps, one per repetition]}} from loop_bench's summary."""
    table = {}
    for r in range(1, reps + 1):
        window = None
        with open(f"{out}/loop.{version}.{r}.txt") as f:
            for line in f:
                if re.match(r"^\S.*:$", line.rstrip()) and not line.startswith("seconds"):
                    window = line.strip().rstrip(":")
                    continue
                m = re.match(r"^  (\S+)\s+([0-9.]+)", line)
                if m and window:
                    table.setdefault(window, {}).setdefault(m.group(1), []).append(float(m.group(2)))
    return table


def med(xs):
    return statistics.median(xs) if xs else float("nan")


sac = {v: bench_runs("sac", v) for v in ("before", "after")}
pref = {v: bench_runs("pref", v) for v in ("before", "after")}
loop = {v: loop_windows(v) for v in ("before", "after")}


def update_row(prefix, label):
    """ms before and after, and both as a share of the after run's floor for the after count."""
    cells = {}
    for v in ("before", "after"):
        name = next(n for n in sac[v][0] if n.startswith(prefix))
        ms = [run[name]["real_time"] for run in sac[v]]
        cells[v] = ms
    name_after = next(n for n in sac["after"][0] if n.startswith(prefix))
    gflop = sac["after"][0][name_after]["GFLOP"]
    floors = [run[name_after]["matmul_GFLOP/s"] for run in sac["after"]]
    floor = med(floors)
    ratio = {v: gflop / (med(cells[v]) / 1e3) / floor for v in cells}
    floor_ms = gflop / floor * 1e3
    return (f"| {label} | {med(cells['before']):.2f} ms ({ratio['before']:.3f}) | "
            f"{med(cells['after']):.2f} ms ({ratio['after']:.3f}) | {floor_ms:.2f} ms |")


print(f"Before: {before} (its own presets). After: this tree's build. {reps} repetitions, the two "
      "programs alternating; medians. Ratios: the update's multiply-adds (the lean count of the "
      "after program) per second over the same-run floor, a [batch, width] × [width, width] "
      "product (the after program's bench/floor.h, median of 10 blocks).\n")
print("| figure | before | after | floor |")
print("|---|---:|---:|---:|")
print(update_row("BM_SacUpdate/256", "SAC update, 256×2, batch 256"))
print(update_row("BM_SacUpdate/1024", "SAC update, 1024×2, batch 1024"))
print(update_row("BM_ConservativeCriticUpdate/256", "Q_ξ/V_ξ update, 256"))
print(update_row("BM_ConservativeCriticUpdate/1024", "Q_ξ/V_ξ update, 1024"))
for window in sorted(set(loop["before"]) | set(loop["after"])):
    for method in ("pebble", "pebble-dqn", "seer"):
        b = med(loop["before"].get(window, {}).get(method, []))
        a = med(loop["after"].get(window, {}).get(method, []))
        if b == b or a == a:
            print(f"| {window}: {method}, s per 1000 steps | {b:.3f} | {a:.3f} | |")
    for v in ("before", "after"):
        w = loop[v].get(window, {})
        if "seer" in w:
            base = "pebble-dqn" if "pebble-dqn" in w else "pebble"
            if base in w:
                print(f"| {window}: seer against {base} ({v}) | | "
                      f"{100 * (med(w['seer']) / med(w[base]) - 1):+.1f}% | |")
rb = [run[n]["real_time"] for run in pref["before"] for n in run]
print(f"| r̂ of a new transition, one row at a time (before), µs per step | {med(rb):.1f} | | |")
for n in pref["after"][0]:
    ra = [run[n]["us_per_step"] for run in pref["after"]]
    steps = n.split("/")[1]
    print(f"| r̂ of new transitions, late in blocks, {steps} at a time (after), µs per step | | "
          f"{med(ra):.1f} | |")
