#!/usr/bin/python3
"""Writes a tiny Preference Transformer human-label folder for hopper_tiny.hdf5 (labels_test.cc).

Run with Debian's interpreter (python3-numpy):

    /usr/bin/python3 src/seer/data/testdata/make_pt_fixture.py src/seer/data/testdata/pt_hopper_tiny

PT's layout (environments.md §7.4): pickled numpy int32 arrays indices_num<Q> and indices_2_num<Q>
(segment starts in the qlearning view) and a pickled list label_human (0 first, 1 second, -1
equal). hopper_tiny's qlearning view has 10 transitions from raw rows 0-3, 5-7, 8-10; with
segments of 2 transitions the valid starts are 0, 1, 2, 4, 5, 7, 8. Four labels; a reader asked
for 3 uses the last three: (4, 5, 0), (1, 8, -1), (7, 0, 1).
"""
import os
import pickle
import sys

import numpy as np

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
files = {
    "indices_num4": np.array([0, 4, 1, 7], dtype=np.int32),
    "indices_2_num4": np.array([2, 5, 8, 0], dtype=np.int32),
    "label_human": [1, 0, -1, 1],
}
for name, value in files.items():
    with open(os.path.join(out, name), "wb") as f:
        pickle.dump(value, f)
