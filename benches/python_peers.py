"""The Python a lab would write for what a blastlab command does, one process a run, for the
whole-command benchmark (benches/as_user_runs.rs):

  python_peers.py info FILE      read every channel (h5py for .h5, pandas.read_csv for .csv,
                                 the python mcap reader for .mcap) and numpy's min, max and
                                 mean of each
  python_peers.py reduce FILE    read the HDF5 record with h5py and run python_reduce.py's
                                 numpy reduction on it (baselines, P1 in Pa, the gauge mean,
                                 the ring period by rFFT, the moving average, peaks, impulses,
                                 the plateau)
  python_peers.py convert IN OUT read the HDF5 record with h5py and write it again (h5py's
                                 defaults, the attributes copied)
  python_peers.py floor          nothing: the interpreter's start

The last line printed is `work_s=SECONDS`: the time after the imports (what a notebook, whose
imports are already loaded, would wait); the caller times the whole process as well.
"""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def main():
    mode = sys.argv[1]
    if mode == "floor":
        print("work_s=0")
        return
    import numpy as np
    import h5py  # noqa: F401  (imported by every mode but floor, as a lab's script would)
    from python_shapes import h5, mc, pandas_csv
    from python_reduce import reduce
    if mode == "info":
        path = sys.argv[2]
        ext = os.path.splitext(path)[1]
        if ext == ".csv":
            import pandas  # noqa: F401  (the import outside the timed work)
        if ext == ".mcap":
            import mcap.reader  # noqa: F401
        t0 = time.perf_counter()
        read = {".csv": pandas_csv, ".mcap": mc}.get(ext, h5)
        chans = read(path)
        out = {k: (float(np.min(v)), float(np.max(v)), float(np.mean(v, dtype=np.float64)))
               for k, v in chans.items()}
        dt = time.perf_counter() - t0
        print(len(out), "channels")
    elif mode == "reduce":
        path = sys.argv[2]
        t0 = time.perf_counter()
        with h5py.File(path, "r") as f:
            names = f.attrs["channel_order"].split(",")
            fs = float(f.attrs["sample_rate_hz"])
            trig = int(f.attrs.get("trigger_sample", 0))
            chans = [f["channels"][n][...] for n in names]
        figures = reduce(chans, fs=fs, trig=trig)
        dt = time.perf_counter() - t0
        print(figures)
    elif mode == "convert":
        src_path, out_path = sys.argv[2], sys.argv[3]
        t0 = time.perf_counter()
        with h5py.File(src_path, "r") as src, h5py.File(out_path, "w") as dst:
            for k, v in src.attrs.items():
                dst.attrs[k] = v
            g = dst.create_group("channels")
            for name, d in src["channels"].items():
                ds = g.create_dataset(name, data=d[...])
                for k, v in d.attrs.items():
                    ds.attrs[k] = v
        dt = time.perf_counter() - t0
    else:
        sys.exit(f"unknown mode {mode}")
    print(f"work_s={dt:.6f}")


if __name__ == "__main__":
    main()
