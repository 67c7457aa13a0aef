#!/usr/bin/python3
"""Writes the tiny D4RL-layout HDF5 fixtures of src/seer/data/*_test.cc.

Run with Debian's interpreter, which has python3-h5py and python3-numpy (the `python3` on PATH
may be another one without numpy):

    /usr/bin/python3 src/seer/data/testdata/make_fixtures.py src/seer/data/testdata

The layout follows D4RL's gym-MuJoCo v2 files (../shared/reference/environments.md §7.1): numpy
bool terminals and timeouts (h5py stores them as an HDF5 enum of int8), (N,) rewards, gzip
chunks, infos/* and metadata/* with strings, an int and the behaviour policy's weights. Values are
simple functions of the row so that tests can assert them by hand:
  observations[i, j] = i + j / 100, next_observations[i, j] = i + 0.5 + j / 100 (deliberately not
  row i + 1, so a test sees which one a reader uses), actions[i, k] = (k + 1) / 10 - i / 100,
  rewards[i] = i / 2, infos/qpos[i, k] = 10 i + k, infos/qvel[i, k] = -i - k / 10,
  infos/action_log_probs[i] = -i / 4.
"""
import os
import sys

import h5py
import numpy as np

N, OBS, ACT, NQ, NV = 12, 11, 3, 6, 6
# Rows 0-4: a trajectory cut by the time limit at row 4; rows 5-7: one that falls (terminal at
# row 7); rows 8-11: the last, unfinished one.
TIMEOUT_ROWS = [4]
TERMINAL_ROWS = [7]


def columns(dtype):
    i = np.arange(N, dtype=np.float64)[:, None]
    obs = (i + np.arange(OBS)[None, :] / 100.0).astype(dtype)
    nxt = (i + 0.5 + np.arange(OBS)[None, :] / 100.0).astype(dtype)
    act = ((np.arange(ACT)[None, :] + 1) / 10.0 - i / 100.0).astype(dtype)
    rew = (np.arange(N) / 2.0).astype(dtype)
    term = np.zeros(N, dtype=bool)
    term[TERMINAL_ROWS] = True
    tout = np.zeros(N, dtype=bool)
    tout[TIMEOUT_ROWS] = True
    qpos = (i * 10 + np.arange(NQ)[None, :]).astype(dtype)
    qvel = (-i - np.arange(NV)[None, :] / 10.0).astype(dtype)
    logp = (-np.arange(N) / 4.0).astype(dtype)
    return obs, nxt, act, rew, term, tout, qpos, qvel, logp


def write(path, dtype, metadata=True, mutate=None, gzip=True):
    obs, nxt, act, rew, term, tout, qpos, qvel, logp = columns(dtype)
    data = {
        "observations": obs, "next_observations": nxt, "actions": act, "rewards": rew,
        "terminals": term, "timeouts": tout, "infos/qpos": qpos, "infos/qvel": qvel,
        "infos/action_log_probs": logp,
    }
    if mutate:
        mutate(data)
    if os.path.exists(path):
        os.remove(path)
    with h5py.File(path, "w") as f:
        for key, value in data.items():
            if gzip:
                f.create_dataset(key, data=value, compression="gzip", chunks=True)
            else:
                f.create_dataset(key, data=value)
        if metadata:
            f["metadata/algorithm"] = "SAC"
            f["metadata/iteration"] = np.int64(300)
            f["metadata/policy/nonlinearity"] = "relu"
            f["metadata/policy/output_distribution"] = "tanh_gaussian"
            w = np.arange(2 * OBS, dtype=np.float32).reshape(2, OBS) / 8.0
            f["metadata/policy/fc0/weight"] = w
            f["metadata/policy/fc0/bias"] = np.array([0.5, -0.5], dtype=np.float32)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    p = lambda name: os.path.join(out, name)
    write(p("hopper_tiny.hdf5"), np.float32)
    write(p("hopper_tiny_f64.hdf5"), np.float64, metadata=False)

    # Bad input, one defect per file (contiguous and without metadata, to stay small).
    bad = lambda name, mutate: write(p(name), np.float32, metadata=False, mutate=mutate, gzip=False)
    bad("bad_missing_actions.hdf5", lambda d: d.pop("actions"))
    bad("bad_rewards_shape.hdf5", lambda d: d.update(rewards=d["rewards"].reshape(N, 1)))
    bad("bad_rows.hdf5", lambda d: d.update(actions=d["actions"][:-1]))
    bad("bad_rewards_dtype.hdf5", lambda d: d.update(rewards=np.arange(N, dtype=np.int32)))
    bad("bad_terminals_dtype.hdf5",
        lambda d: d.update(terminals=d["terminals"].astype(np.float32)))

    def nan(d):
        d["observations"][3, 2] = np.nan
    bad("bad_nan.hdf5", nan)

    def inf(d):
        d["rewards"][5] = np.inf
    bad("bad_inf.hdf5", inf)
    with h5py.File(p("bad_no_layout.hdf5"), "w") as f:
        f["data/demo_0/actions"] = np.zeros((2, 7), dtype=np.float32)


if __name__ == "__main__":
    main()
