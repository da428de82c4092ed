"""Reference figures for BENCHMARKS.md: the same 6-channel, 1.25 M-sample record read with
h5py and the Python mcap package (what a lab would otherwise use), best of 5.

  .venv-xtest/bin/python benches/python_read.py FILE.h5 FILE.mcap
"""
import struct
import sys
import time

import h5py
import numpy as np
from mcap.reader import make_reader


def h5(path):
    with h5py.File(path, "r") as f:
        return {k: d[...] for k, d in f["channels"].items()}


def mc(path):
    parts = {}
    with open(path, "rb") as fh:
        for _, ch, m in make_reader(fh).iter_messages(log_time_order=False):
            (count,) = struct.unpack_from("<I", m.data, 16)
            parts.setdefault(ch.topic, []).append(np.frombuffer(m.data, "<f4", count, 20))
    return {k: np.concatenate(v) for k, v in parts.items()}


for name, fn, path in [("h5py", h5, sys.argv[1]), ("python mcap", mc, sys.argv[2])]:
    best = 1e9
    for _ in range(5):
        t = time.perf_counter()
        out = fn(path)
        best = min(best, time.perf_counter() - t)
    mb = sum(v.nbytes for v in out.values()) / 2**20
    print(f"{name}: {best * 1e3:.1f} ms, {mb / best:.0f} MiB/s of f32 samples")
