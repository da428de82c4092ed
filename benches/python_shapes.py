"""Rewrite a blastlab HDF5 record in the shapes other programs write, for the read benchmark
(benches/record_read.rs), then time h5py on them in the same run.

  python_shapes.py write BLASTLAB.h5 OUTDIR   ->  OUTDIR/h5py_contig.h5 (h5py's defaults:
      contiguous float32, no filter), OUTDIR/h5py_gzip.h5 (chunks=True, gzip level 4) and
      OUTDIR/numpy.csv (numpy.savetxt, "%.9g", the metadata as `# key: value` lines) and
      OUTDIR/python.mcap (the python mcap Writer's defaults: zstd, ~1 MiB chunks; messages of
      8192 samples, each channel's messages one after another) and OUTDIR/daq_export.txt (a
      DAQ's text export as the external-daq files are: `key;value` lines, channel, kind and
      unit rows, semicolons, CRLF, "%.8e")
  python_shapes.py time FILE ...              ->  best of 5 per file: h5py for .h5,
      pandas.read_csv(comment="#") for .csv (pandas: benches/requirements.txt), the python
      mcap reader for .mcap, pandas.read_csv(sep=";", skiprows=11, header=None) for .txt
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
    numpy_csv(src_path, out)
    python_mcap(src_path, out)
    daq_export(src_path, out)


def numpy_csv(src_path, out):
    import numpy as np
    with h5py.File(src_path, "r") as src:
        names = list(src.attrs["channel_order"].split(","))
        cols = [src["channels"][n][...].astype(np.float64) for n in names]
        fs = float(src.attrs["sample_rate_hz"])
        trig = int(src.attrs.get("trigger_sample", 0))
        head = [f"# {k}: {v}" for k, v in src.attrs.items() if k not in ("channel_order", "meta_order")]
    t = (np.arange(len(cols[0])) - trig) / fs
    with open(os.path.join(out, "numpy.csv"), "w") as fh:
        fh.write("\n".join(head) + "\n")
        np.savetxt(fh, np.column_stack([t] + cols), fmt="%.9g", delimiter=",",
                   header=",".join(["t_s"] + names), comments="")


def daq_export(src_path, out):
    import numpy as np
    with h5py.File(src_path, "r") as src:
        names = list(src.attrs["channel_order"].split(","))
        cols = [src["channels"][n][...].astype(np.float64) for n in names]
        fs = float(src.attrs["sample_rate_hz"])
        trig = int(src.attrs.get("trigger_sample", 0))
    t = (np.arange(len(cols[0])) - trig) / fs
    head = [
        "Starttime;7/8/2020 11:23:00 AM",
        "Triggertime;11:23:00.000000000000000 ",
        f"TriggerSample;{trig}",
        f"Samplerate;{fs:.0f} Hz",
        f"Blocklength;{len(t)}",
        "",
        "Channel;" + "".join(f"{n};" for n in names),
        "Time;" + "Signal;" * len(names),
        "s;" + "V;" * len(names),
        "",
        "",
    ]
    with open(os.path.join(out, "daq_export.txt"), "w", newline="") as fh:
        fh.write("\r\n".join(head) + "\r\n")
        np.savetxt(fh, np.column_stack([t] + cols), fmt="%.8e", delimiter=";", newline="\r\n")


def python_mcap(src_path, out):
    import struct
    from mcap.writer import CompressionType, Writer
    schema = b"float64 t0_s\nfloat64 dt_s\nfloat32[] samples\n"
    with h5py.File(src_path, "r") as src:
        names = list(src.attrs["channel_order"].split(","))
        fs = float(src.attrs["sample_rate_hz"])
        trig = int(src.attrs.get("trigger_sample", 0))
        meta = {k: str(v) for k, v in src.attrs.items() if k not in ("channel_order", "meta_order")}
        with open(os.path.join(out, "python.mcap"), "wb") as fh:
            w = Writer(fh, compression=CompressionType.ZSTD)
            w.start(profile="", library="python mcap (benchmark)")
            sid = w.register_schema("blastlab/SampleChunk", "ros1msg", schema)
            w.add_metadata("shot", meta)
            for name in names:
                d = src["channels"][name]
                md = {k: str(v) for k, v in d.attrs.items()}
                cid = w.register_channel(f"/daq/{name}", "ros1", sid, md)
                x = d[...].astype("<f4")
                for seq, start in enumerate(range(0, len(x), 8192)):
                    end = min(len(x), start + 8192)
                    t = int(round(start * 1e9 / fs))
                    body = struct.pack("<ddI", (start - trig) / fs, 1.0 / fs, end - start) + x[start:end].tobytes()
                    w.add_message(cid, log_time=t, data=body, publish_time=t, sequence=seq)
            w.finish()


def mc(path):
    import struct
    import numpy as np
    from mcap.reader import make_reader
    parts = {}
    with open(path, "rb") as fh:
        for _, ch, m in make_reader(fh).iter_messages(log_time_order=False):
            (count,) = struct.unpack_from("<I", m.data, 16)
            parts.setdefault(ch.topic, []).append(np.frombuffer(m.data, "<f4", count, 20))
    return {k: np.concatenate(v) for k, v in parts.items()}


def h5(path):
    with h5py.File(path, "r") as f:
        return {k: d[...] for k, d in f["channels"].items()}


def pandas_csv(path):
    import pandas as pd
    df = pd.read_csv(path, comment="#")
    return {c: df[c].to_numpy() for c in df.columns}


def pandas_daq(path):
    import pandas as pd
    df = pd.read_csv(path, sep=";", skiprows=11, header=None)
    return {c: df[c].to_numpy() for c in df.columns}


def timed(paths):
    for path in paths:
        fn, who = {".csv": (pandas_csv, "pandas.read_csv"), ".mcap": (mc, "python mcap"),
                    ".txt": (pandas_daq, "pandas.read_csv(sep=';')")}.get(
            os.path.splitext(path)[1], (h5, "h5py"))
        best = 1e9
        for _ in range(5):
            t = time.perf_counter()
            out = fn(path)
            best = min(best, time.perf_counter() - t)
        mb = os.path.getsize(path) / 1e6
        print(f"{who} {os.path.basename(path)}: {best * 1e3:.1f} ms, {mb / best * 1e-3 * 1e3:.0f} MB/s of file")


if __name__ == "__main__":
    if sys.argv[1] == "write":
        write(sys.argv[2], sys.argv[3])
    elif sys.argv[1] == "time":
        timed(sys.argv[2:])
    else:
        sys.exit(f"unknown mode {sys.argv[1]}")
