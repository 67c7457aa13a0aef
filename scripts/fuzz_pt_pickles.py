#!/usr/bin/python3
"""Mutation fuzzing of scripts/pt_labels.py, the reader of Preference Transformer's label pickles
(docs/reliability.md). libFuzzer cannot drive Python, so this is the documented equivalent.

    fuzz_pt_pickles.py [--seconds S] [--seed N] [--out DIR]

Starts from valid PT folders (indices_num<Q>, indices_2_num<Q>, label_human, as PT writes them:
pickled int32 arrays and a list of ints; protocols 2 to 5) and valid seer label files, mutates
them (bit flips, byte changes, insertions, deletions, truncation, splices of pickle opcodes and of
other seeds), and runs `to-text` and `to-pt` on them in this process. A clean outcome is a
SystemExit with a message naming the file (or success); any other exception, and any input that
runs longer than 10 s, is a finding: its files are written to DIR/finding-<n>/ and the run exits 1.
The input running is kept in DIR/current/ (a crash of the interpreter leaves it there).
Prints the inputs run and the findings.
"""
import argparse
import io
import os
import pickle
import random
import resource
import shutil
import signal
import sys
import tempfile
import time
import traceback
import types

import numpy as np

# SEER_PT_LABELS_DIR: another pt_labels.py to fuzz (an older version, to reproduce a finding).
sys.path.insert(0, os.environ.get("SEER_PT_LABELS_DIR", os.path.dirname(os.path.abspath(__file__))))
import pt_labels  # noqa: E402


class Hang(Exception):
    pass


def on_alarm(signum, frame):
    raise Hang()


def seed_folders(rng):
    """Valid PT folders' file contents: {name: bytes}."""
    out = []
    for q in (1, 5, 40):
        for proto in (2, 3, 4, 5):
            s1 = np.asarray(rng.sample(range(0, 900), q), dtype=np.int32)
            s2 = np.asarray(rng.sample(range(0, 900), q), dtype=np.int32)
            lab = [rng.choice((0, 1, -1)) for _ in range(q)]
            out.append({f"indices_num{q}": pickle.dumps(s1, protocol=proto),
                        f"indices_2_num{q}": pickle.dumps(s2, protocol=proto),
                        "label_human": pickle.dumps(lab, protocol=proto)})
    return out


def seed_label_files():
    return [b"format: seer-offline-labels 1\ndataset: d.hdf5\npairs:\n0 100 0\n5 200 1\n7 300 -1\n",
            b"# comment\nformat: seer-offline-labels 1\npairs:\n"]


def mutate(data, rng, others):
    b = bytearray(data)
    for _ in range(rng.randint(1, 4)):
        op = rng.randrange(7)
        if op == 0 and b:
            i = rng.randrange(len(b))
            b[i] ^= 1 << rng.randrange(8)
        elif op == 1 and b:
            b[rng.randrange(len(b))] = rng.randrange(256)
        elif op == 2:
            i = rng.randrange(len(b) + 1)
            b[i:i] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 8)))
        elif op == 3 and b:
            i = rng.randrange(len(b))
            del b[i:i + rng.randint(1, 8)]
        elif op == 4 and b:
            del b[rng.randrange(len(b)):]
        elif op == 5:
            # Pickle opcodes that build big or odd objects.
            i = rng.randrange(len(b) + 1)
            b[i:i] = rng.choice([b"(", b"t", b"l", b"d", b"N", b"\x88", b"K\xff", b"J\xff\xff\xff\x7f",
                                 b"\x8c\x05numpy", b"c__builtin__\neval\n", b"0", b"2", b"}", b"R",
                                 b"\x94", b"h\x00", b"X\xff\xff\xff\x0f"])
        else:
            o = rng.choice(others)
            i, j = rng.randrange(len(b) + 1), rng.randrange(len(o) + 1)
            b[i:] = o[j:j + rng.randint(1, 64)] + b[i:]
    return bytes(b)


def run_to_text(folder, out):
    args = types.SimpleNamespace(pt_dir=folder, queries=None, out=out)
    pt_labels.to_text(args)


def run_to_pt(path, out_dir):
    args = types.SimpleNamespace(labels=path, out_dir=out_dir)
    pt_labels.to_pt(args)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=600)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="build-fuzz/artifacts/pt_pickles")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    # 4 GiB of address space: a pickle asking for more gets MemoryError (a finding), not the OOM
    # killer.
    resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))
    signal.signal(signal.SIGALRM, on_alarm)
    folders = seed_folders(rng)
    label_files = seed_label_files()
    all_bytes = [v for f in folders for v in f.values()] + label_files
    work = tempfile.mkdtemp(prefix="seer_fuzz_pt_")
    end = time.monotonic() + a.seconds
    runs = clean = findings = 0
    sys.stderr = io.StringIO()  # sys.exit messages of clean refusals are not shown
    while time.monotonic() < end:
        runs += 1
        folder = os.path.join(work, "pt")
        shutil.rmtree(folder, ignore_errors=True)
        os.makedirs(folder)
        files = dict(rng.choice(folders))
        victim = rng.choice(list(files))
        files[victim] = mutate(files[victim], rng, all_bytes)
        for name, data in files.items():
            with open(os.path.join(folder, name), "wb") as f:
                f.write(data)
        label_path = os.path.join(work, "labels.txt")
        label_bytes = mutate(rng.choice(label_files), rng, all_bytes)
        with open(label_path, "wb") as f:
            f.write(label_bytes)
        # The input about to run, kept in DIR/current/ until the next: if the interpreter itself
        # dies (a segmentation fault), the input that killed it is there.
        current = os.path.join(a.out, "current")
        os.makedirs(current, exist_ok=True)
        for name in os.listdir(current):
            os.remove(os.path.join(current, name))
        for name, data in list(files.items()) + [("labels.txt", label_bytes)]:
            with open(os.path.join(current, name), "wb") as f:
                f.write(data)
        for fn, fargs in ((run_to_text, (folder, os.path.join(work, "out.txt"))),
                          (run_to_pt, (label_path, os.path.join(work, "pt_out")))):
            signal.alarm(10)
            try:
                fn(*fargs)
                clean += 1
            except SystemExit:
                clean += 1
            except BaseException as e:  # noqa: B902 - every other outcome is a finding
                if isinstance(e, KeyboardInterrupt):
                    raise
                findings += 1
                d = os.path.join(a.out, f"finding-{findings}")
                os.makedirs(d, exist_ok=True)
                for name, data in files.items():
                    with open(os.path.join(d, name), "wb") as f:
                        f.write(data)
                with open(os.path.join(d, "labels.txt"), "wb") as f:
                    f.write(label_bytes)
                with open(os.path.join(d, "traceback.txt"), "w") as f:
                    f.write(f"{fn.__name__}\n" + "".join(traceback.format_exception(e)))
            finally:
                signal.alarm(0)
    shutil.rmtree(work, ignore_errors=True)
    shutil.rmtree(os.path.join(a.out, "current"), ignore_errors=True)
    sys.stderr = sys.__stderr__
    print(f"fuzz pt_pickles: {a.seconds:.0f}s, {runs} inputs (x2 commands), {findings} findings"
          + (f" in {a.out}" if findings else ""))
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
