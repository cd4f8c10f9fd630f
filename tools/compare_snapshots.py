#!/usr/bin/env python3
"""Compares two snapshots.h5 files dataset by dataset (every numeric dataset, value for value).

    python3 tools/compare_snapshots.py A.h5 B.h5

Prints one line per file pair and exits 1 if any dataset differs in shape or value (NaN equals NaN)."""
import sys

import h5py
import numpy as np


def datasets(f):
    out = {}
    f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    return out


def main(a_path, b_path):
    with h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b:
        x, y = datasets(a), datasets(b)
    bad = sorted(set(x) ^ set(y))
    for name in sorted(set(x) & set(y)):
        u, v = np.asarray(x[name]), np.asarray(y[name])
        if u.shape != v.shape or not np.array_equal(u, v, equal_nan=u.dtype.kind == "f"):
            bad.append(name)
    frames = len(x.get("time", []))
    if bad:
        print(f"DIFFERENT: snapshots.h5: {len(bad)} of {len(x)} datasets differ: {', '.join(bad[:8])}")
        return 1
    print(f"equal: snapshots.h5 ({len(x)} datasets, {frames} frames, value for value)")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
