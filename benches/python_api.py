"""The Python package against the Python a lab would write, in one process, side by side
(BENCHMARKS.md, "The Python package"):

    .venv-xtest/bin/python benches/python_api.py [ROUNDS]

The record is python_reduce.py's 2 s, 6-channel synthetic shot (30 MB of float32), written
by blastlab (`Record.write`) and rewritten by python_shapes.py as a lab's tools write it:
h5py in its defaults, the CSV numpy writes, the MCAP the python mcap writer makes. Each round
runs blastlab's call, then the peer's, alternating, so both see the same load; the table
gives the medians of ROUNDS (default 9) and their ratio (peer / blastlab: above 1, blastlab
is faster). Every call ends with numpy arrays of every channel in hand.

- read: `blastlab.read` (its channels as arrays) against h5py, pandas.read_csv and the
  python mcap reader, each to numpy arrays;
- reduce: `blastlab.reduce(path, models=())` against h5py plus python_reduce.py's numpy
  reduction of the same definitions, and the same two on the record already in memory.
"""
import os
import statistics
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import blastlab  # noqa: E402
import python_reduce  # noqa: E402
import python_shapes  # noqa: E402

NAMES = ["P1", "P2", "SG1", "SG2", "SG3", "SG4"]


def source(path):
    chans = python_reduce.shot()
    # P2 sits 45 mm upstream: it sees the incident shock ~100 us (62 samples) before P1
    # (python_reduce.py's shot has them equal, which blastlab's instrument checks refuse as
    # a swapped pair)
    p2 = np.empty_like(chans[1])
    p2[:-62], p2[-62:] = chans[1][62:], chans[1][-1]
    chans[1] = p2
    meta = {
        "shot_id": "BENCH",
        "kind": "direct",
        "sample_rate_hz": int(python_reduce.fs),
        "trigger_sample": python_reduce.trig,
        "date": "2026-11-16",
        "rod_id": "R1",
    }
    attrs = {"P1": {"sensitivity_pa_per_v": 4e5}, "P2": {"sensitivity_pa_per_v": 4e5}}
    rec = blastlab.Record(meta, dict(zip(NAMES, chans)), attrs)
    rec.write(path)


def bl_read(path):
    rec = blastlab.read(path)
    return rec.channels


def h5py_reduce(path):
    import h5py
    with h5py.File(path, "r") as f:
        fs = float(f.attrs["sample_rate_hz"])
        trig = int(f.attrs.get("trigger_sample", 0))
        chans = [f["channels"][n][...] for n in NAMES]
    return python_reduce.reduce(chans, fs=fs, trig=trig)


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 9
    import h5py  # noqa: F401  the imports outside the timed work, as in a notebook
    import mcap.reader  # noqa: F401
    import pandas  # noqa: F401

    with tempfile.TemporaryDirectory() as d:
        src = os.path.join(d, "bench.h5")
        source(src)
        python_shapes.write(src, d)
        h5 = os.path.join(d, "h5py_contig.h5")
        csv = os.path.join(d, "numpy.csv")
        mc = os.path.join(d, "python.mcap")
        rec = blastlab.read(h5)
        mem = [np.array(rec.channels[n]) for n in NAMES]
        factor = 6.13e5
        cases = [
            ("read HDF5 (h5py's defaults) -> arrays", lambda: bl_read(h5), lambda: python_shapes.h5(h5), "h5py"),
            ("read CSV (numpy's) -> arrays", lambda: bl_read(csv), lambda: python_shapes.pandas_csv(csv), "pandas.read_csv"),
            ("read MCAP (python mcap's) -> arrays", lambda: bl_read(mc), lambda: python_shapes.mc(mc), "python mcap"),
            (
                "reduce(path, models=()) from the HDF5 file",
                lambda: blastlab.reduce(h5, factor=factor, models=()),
                lambda: h5py_reduce(h5),
                "h5py + numpy reduction",
            ),
            (
                "reduce(record, models=()) in memory",
                lambda: blastlab.reduce(rec, factor=factor, models=()),
                lambda: python_reduce.reduce(mem, fs=python_reduce.fs, trig=python_reduce.trig),
                "numpy reduction",
            ),
        ]
        # one warm-up of each (the digest store learns the files, the page cache holds them)
        for _, a, b, _ in cases:
            a()
            b()
        print(f"| call | blastlab | peer | peer time | peer / blastlab |")
        print("|---|---|---|---|---|")
        for name, a, b, peer in cases:
            ta, tb = [], []
            for _ in range(rounds):
                t0 = time.perf_counter()
                a()
                ta.append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                b()
                tb.append(time.perf_counter() - t0)
            ma, mb = statistics.median(ta), statistics.median(tb)
            print(f"| {name} | {ma * 1e3:.1f} ms | {peer} | {mb * 1e3:.1f} ms | {mb / ma:.2f}x |", flush=True)


if __name__ == "__main__":
    main()
