"""Rewrite a blastlab HDF5 record in the shapes other programs write, for the read benchmark
(benches/record_read.rs), then time h5py on them in the same run.

  python_shapes.py write BLASTLAB.h5 OUTDIR   ->  OUTDIR/h5py_contig.h5 (h5py's defaults:
      contiguous float32, no filter) and OUTDIR/h5py_gzip.h5 (chunks=True, gzip level 4)
  python_shapes.py time FILE.h5 ...           ->  h5py's best of 5 per file
"""
import os
import sys
import time

import h5py


def write(src_path, out):
    with h5py.File(src_path, "r") as src:
        for name, opts in [("h5py_contig.h5", {}), ("h5py_gzip.h5", {"chunks": True, "compression": "gzip"})]:
            with h5py.File(os.path.join(out, name), "w") as f:
                for k, v in src.attrs.items():
                    f.attrs[k] = v
                g = f.create_group("channels")
                for cname, d in src["channels"].items():
                    ds = g.create_dataset(cname, data=d[...].astype("<f4"), **opts)
                    for k, v in d.attrs.items():
                        ds.attrs[k] = v


def h5(path):
    with h5py.File(path, "r") as f:
        return {k: d[...] for k, d in f["channels"].items()}


def timed(paths):
    for path in paths:
        best = 1e9
        for _ in range(5):
            t = time.perf_counter()
            out = h5(path)
            best = min(best, time.perf_counter() - t)
        mib = sum(v.nbytes for v in out.values()) / 2**20
        print(f"h5py {os.path.basename(path)}: {best * 1e3:.1f} ms, {mib / best:.0f} MiB/s of f32 samples")


if __name__ == "__main__":
    if sys.argv[1] == "write":
        write(sys.argv[2], sys.argv[3])
    elif sys.argv[1] == "time":
        timed(sys.argv[2:])
    else:
        sys.exit(f"unknown mode {sys.argv[1]}")
