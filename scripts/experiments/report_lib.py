"""What the experiments' report scripts share: reading a run's CSV files, its CPU record, and
writing a report whole (temp file, rename), so that a stopped script leaves no half table."""
import csv
import os


def read_csv(path):
    """The rows of a CSV file as dicts; [] when the file does not exist."""
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def cpu_record(run):
    """(CPU hours, wall hours, rows, sessions) of a run folder: the sums over cputime.csv's rows
    (one a trainer process), and the training sessions its log.txt started. A run with fewer rows
    than sessions lost a session's record (a process killed before the driver sampled it), so its
    hours are a lower bound."""
    rows = read_csv(os.path.join(run, "cputime.csv"))
    cpu = sum(float(r["cpu_s"]) for r in rows) / 3600
    wall = sum(float(r.get("wall_s") or 0) for r in rows) / 3600
    sessions = 0
    log = os.path.join(run, "log.txt")
    if os.path.exists(log):
        with open(log, errors="replace") as f:
            sessions = sum(1 for line in f if line.startswith("train ") and " steps " in line)
    return cpu, wall, len(rows), sessions


def write_whole(path, lines):
    """Writes the lines to path through a temp file and a rename."""
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, path)
