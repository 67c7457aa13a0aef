#!/usr/bin/python3
"""Converts Preference Transformer's human-label files to and from seer's offline labels.

Run with Debian's interpreter, which has python3-numpy (the `python3` on PATH may lack numpy).

PT's files (environments.md §7.4, algorithms.md §c.9), one folder per dataset:
  indices_num<Q>    pickled numpy int32 array (Q,): start of segment 1, an index into the
                    qlearning view (d4rl.qlearning_dataset), not a raw HDF5 row
  indices_2_num<Q>  the same for segment 2
  label_human       pickled Python list of ints: 0 = segment 1 preferred, 1 = segment 2, -1 = equal

    to-text PT_DIR [--queries N] --out FILE
        writes "start_1 start_2 label" lines (PT's integers), the last N labels when N is
        smaller than the folder's count (PT's rule); then
        `seer dataset labels --dataset D --import-pt FILE --out LABELS` checks them against the
        dataset and writes seer's label file (docs/formats.md).
    to-pt LABELS OUT_DIR
        writes seer's label file LABELS as PT's three pickles into OUT_DIR.
"""
import argparse
import os
import pickle
import re
import sys

import numpy as np


def find_pt_files(folder):
    """The three files of a PT label folder: (indices, indices_2, labels)."""
    names = sorted(os.listdir(folder))
    first = [n for n in names if re.fullmatch(r"indices_num\d+(_q\d+)?", n)]
    second = [n for n in names if re.fullmatch(r"indices_2_num\d+(_q\d+)?", n)]
    labels = [n for n in names if n == "label_human"]
    if len(first) != 1 or len(second) != 1 or len(labels) != 1:
        sys.exit(f"{folder}: expected one each of indices_num<Q>, indices_2_num<Q> and "
                 f"label_human, found {names}")
    return [os.path.join(folder, n) for n in (first[0], second[0], labels[0])]


class ArraysOnly(pickle.Unpickler):
    """Unpickles numpy arrays and plain Python values only: a pickle may name any callable, and
    these files come from elsewhere, so every other global is refused."""

    ALLOWED = {
        ("numpy", "ndarray"), ("numpy", "dtype"),
        ("numpy.core.multiarray", "_reconstruct"), ("numpy.core.multiarray", "scalar"),
        ("numpy._core.multiarray", "_reconstruct"), ("numpy._core.multiarray", "scalar"),
    }

    def find_class(self, module, name):
        if (module, name) in self.ALLOWED:
            return super().find_class(module, name)
        raise pickle.UnpicklingError(f"refusing to load {module}.{name}")


def load_flat_ints(path):
    """The pickle's array as a flat list of Python ints, or sys.exit with a message naming the file.

    numpy's array reconstruction trusts the state a pickle gives it (a dtype, raw bytes), and a
    hostile or damaged file can make it crash the interpreter (fuzz_pt_pickles.py found a
    segmentation fault). So the file is unpickled in a forked child, which sends back the
    integers as text; a crash there is an error here."""
    read_end, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: unpickle, check, send "ok" and the values, or "error" and why
        os.close(read_end)
        try:
            with open(path, "rb") as f:
                try:
                    obj = ArraysOnly(f).load()
                except Exception as e:  # a damaged, foreign or hostile file
                    raise ValueError(f"not a readable pickle of arrays ({e})")
            try:
                a = np.asarray(obj).reshape(-1)
            except (ValueError, TypeError) as e:  # nested or ragged values: not PT's flat arrays
                raise ValueError(f"not a flat array of integers ({e})")
            if not np.issubdtype(a.dtype, np.integer):
                raise ValueError(f"dtype {a.dtype}, expected integers")
            message = "ok\n" + " ".join(str(int(v)) for v in a.tolist())
        except BaseException as e:  # noqa: B902 - whatever it is, the parent reports it
            message = f"error\n{e}"
        with os.fdopen(write_end, "w") as w:
            w.write(message)
        os._exit(0)
    os.close(write_end)
    with os.fdopen(read_end) as r:
        message = r.read()
    _, status = os.waitpid(pid, 0)
    if os.WIFSIGNALED(status):
        sys.exit(f"{path}: reading the pickle crashed its reader (signal {os.WTERMSIG(status)}): "
                 "the file is damaged or hostile")
    kind, _, rest = message.partition("\n")
    if kind == "ok":
        return [int(v) for v in rest.split()]
    if kind == "error":
        sys.exit(f"{path}: {rest}")
    sys.exit(f"{path}: its reader exited without a result (status {status})")


def to_text(args):
    f1, f2, fl = find_pt_files(args.pt_dir)
    s1, s2, labels = (load_flat_ints(path) for path in (f1, f2, fl))
    if not (len(s1) == len(s2) == len(labels)):
        sys.exit(f"{args.pt_dir}: lengths differ: {f1} {len(s1)}, {f2} {len(s2)}, {fl} {len(labels)}")
    bad = [i for i, v in enumerate(labels) if v not in (0, 1, -1)]
    if bad:
        sys.exit(f"{fl}: label {labels[bad[0]]} at position {bad[0]} is not 0, 1 or -1")
    total = len(labels)
    q = total if args.queries is None else args.queries
    if q <= 0 or q > total:
        sys.exit(f"--queries {q}: the folder holds {total} labels")
    # PT uses the last q labels when asked for fewer.
    s1, s2, labels = s1[total - q:], s2[total - q:], labels[total - q:]
    lines = [f"# source: {os.path.abspath(args.pt_dir)} (last {q} of {total} labels)\n",
             "# start_1 start_2 label (PT: 0 first, 1 second, -1 equal), qlearning-view indices\n"]
    lines += [f"{int(a)} {int(b)} {int(c)}\n" for a, b, c in zip(s1, s2, labels)]
    tmp = args.out + ".tmp"
    with open(tmp, "w") as f:
        f.writelines(lines)
    os.replace(tmp, args.out)


def read_seer_labels(path):
    """The pairs of a seer label file: lists of start_1, start_2, label."""
    s1, s2, labels = [], [], []
    in_pairs = False
    try:
        with open(path, "rb") as f:
            text = f.read().decode("utf-8")
    except OSError as e:
        sys.exit(f"{path}: cannot read ({e.strerror})")
    except UnicodeDecodeError as e:
        sys.exit(f"{path}: not a seer label file (not UTF-8 text: {e.reason} at byte {e.start})")
    if True:
        for n, line in enumerate(text.splitlines(), 1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            if not in_pairs:
                if line.startswith("format:") and line != "format: seer-offline-labels 1":
                    sys.exit(f"{path} line {n}: not a seer label file ({line})")
                in_pairs = line.startswith("pairs:")
                continue
            parts = line.split()
            if len(parts) != 3:
                sys.exit(f"{path} line {n}: expected 'start_1 start_2 label', got '{line}'")
            try:
                a, b, c = (int(x) for x in parts)
            except ValueError:
                sys.exit(f"{path} line {n}: expected three integers, got '{line}'")
            if not (0 <= a < 2**31 and 0 <= b < 2**31):
                sys.exit(f"{path} line {n}: segment starts must be in [0, 2^31), got '{line}'")
            if c not in (0, 1, -1):
                sys.exit(f"{path} line {n}: label {c} is not PT's 0, 1 or -1")
            s1.append(a)
            s2.append(b)
            labels.append(c)
    if not in_pairs:
        sys.exit(f"{path}: no 'pairs:' line; not a seer label file")
    return s1, s2, labels


def to_pt(args):
    s1, s2, labels = read_seer_labels(args.labels)
    q = len(labels)
    os.makedirs(args.out_dir, exist_ok=True)
    files = {f"indices_num{q}": np.asarray(s1, dtype=np.int32),
             f"indices_2_num{q}": np.asarray(s2, dtype=np.int32),
             "label_human": [int(v) for v in labels]}
    for name, value in files.items():
        path = os.path.join(args.out_dir, name)
        with open(path + ".tmp", "wb") as f:
            pickle.dump(value, f)
        os.replace(path + ".tmp", path)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    t = sub.add_parser("to-text", help="PT's pickles -> text for `seer dataset labels --import-pt`")
    t.add_argument("pt_dir")
    t.add_argument("--queries", type=int, default=None, help="use the last N labels (PT's rule)")
    t.add_argument("--out", required=True)
    t.set_defaults(fn=to_text)
    e = sub.add_parser("to-pt", help="seer's label file -> PT's pickles")
    e.add_argument("labels")
    e.add_argument("out_dir")
    e.set_defaults(fn=to_pt)
    args = p.parse_args()
    args.fn(args)


if __name__ == "__main__":
    main()
