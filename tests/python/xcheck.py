"""Cross-reader checks for blastlab records, run by tests/cross_python.rs.

  xcheck.py read FILE.h5 FILE.mcap OUTDIR
      Read blastlab's files with h5py and the mcap package; write each channel's samples as
      raw little-endian float32 (OUTDIR/{h5,mcap}_NAME.f32) and the metadata as JSON
      (OUTDIR/{h5,mcap}_meta.json), for the Rust side to compare bit for bit.

  xcheck.py write OUTDIR
      Write records the way other programs would (h5py with gzip and integer counts; the mcap
      writer with zstd, lz4 and no compression), plus the expected float32 samples of each
      channel (OUTDIR/expect_NAME.f32) computed with numpy.
"""
import json
import os
import struct
import sys

import h5py
import numpy as np
from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer

SCHEMA = b"float64 t0_s\nfloat64 dt_s\nfloat32[] samples\n"


def attr_value(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.floating):
        return float(v)
    return v


def read(h5_path, mcap_path, out):
    with h5py.File(h5_path, "r") as f:
        meta = {k: attr_value(v) for k, v in f.attrs.items()}
        chans = {}
        for name, ds in f["channels"].items():
            assert ds.ndim == 1 and ds.dtype == np.float32, (name, ds.dtype)
            assert ds.compression == "gzip", ds.compression
            ds[...].astype("<f4").tofile(os.path.join(out, f"h5_{name}.f32"))
            chans[name] = {k: attr_value(v) for k, v in ds.attrs.items()}
        meta["__channels__"] = chans
    with open(os.path.join(out, "h5_meta.json"), "w") as fh:
        json.dump(meta, fh)

    with open(mcap_path, "rb") as fh:
        reader = make_reader(fh, validate_crcs=True)
        summary = reader.get_summary()
        compressions = sorted({c.compression for c in summary.chunk_indexes})
        shot = {}
        for m in reader.iter_metadata():
            if m.name == "shot":
                shot = dict(m.metadata)
        data = {}
        chans = {}
        for schema, channel, message in reader.iter_messages(log_time_order=True):
            assert schema.name == "blastlab/SampleChunk" and schema.encoding == "ros1msg"
            assert schema.data == SCHEMA
            assert channel.message_encoding == "ros1"
            assert message.log_time == message.publish_time
            name = channel.topic[len("/daq/"):]
            t0, dt, count = struct.unpack_from("<ddI", message.data, 0)
            assert len(message.data) == 20 + 4 * count
            data.setdefault(name, []).append(np.frombuffer(message.data, "<f4", count, 20))
            chans[name] = dict(channel.metadata)
        for name, parts in data.items():
            np.concatenate(parts).astype("<f4").tofile(os.path.join(out, f"mcap_{name}.f32"))
        shot["__channels__"] = chans
        shot["__compression__"] = compressions
    with open(os.path.join(out, "mcap_meta.json"), "w") as fh:
        json.dump(shot, fh)


def signals(n):
    i = np.arange(n)
    p1 = (0.8 * np.exp(-i / 900.0) * (i > 100)).astype(np.float32)
    sg1 = 0.25 * np.sin(i / 37.0) + 1e-3 * np.cos(i / 3.0)  # float64 on disk
    counts = ((i * 97) % 65536 - 32768).astype(np.int16)
    return p1, sg1, counts


def write(out):
    n = 9001
    fs = 625000.0
    trig = 250
    scale, offset = 10.0 / 32768.0, -0.002
    p1, sg1, counts = signals(n)
    np.asarray(p1, "<f4").tofile(os.path.join(out, "expect_P1.f32"))
    np.asarray(sg1, np.float64).astype("<f4").tofile(os.path.join(out, "expect_SG1.f32"))
    (offset + scale * counts.astype(np.float64)).astype("<f4").tofile(os.path.join(out, "expect_SG2.f32"))

    with h5py.File(os.path.join(out, "tools.h5"), "w") as f:
        f.attrs["shot_id"] = "PY-1"
        f.attrs["kind"] = "foam"
        f.attrs["sample_rate_hz"] = fs
        f.attrs["trigger_sample"] = np.int64(trig)
        f.attrs["specimen.length_mm"] = np.int32(184)
        f.attrs["specimen.material"] = np.bytes_(b"cement-384")  # fixed-length ASCII
        f.attrs["specimen.residual_strain"] = np.array([0.61, 0.58, 0.12])
        g = f.create_group("channels")
        d = g.create_dataset("P1", data=p1, chunks=(1000,), compression="gzip", shuffle=True)
        d.attrs["kind"] = "pressure"
        d.attrs["unit"] = "V"
        d.attrs["sensitivity_pa_per_v"] = 1.0e6
        d = g.create_dataset("SG1", data=sg1, compression="gzip")
        d.attrs["kind"] = "strain"
        d.attrs["unit"] = "V"
        d = g.create_dataset("SG2", data=counts)
        d.attrs["kind"] = "strain"
        d.attrs["unit"] = "V"
        d.attrs["scale"] = scale
        d.attrs["offset"] = offset

    # h5py's defaults (contiguous, no filter) for a little- and a big-endian float32
    # channel, and the chunked gzip h5py picks by itself (chunks=True)
    with h5py.File(os.path.join(out, "tools_contig.h5"), "w") as f:
        for k, v in [("shot_id", "PY-1"), ("kind", "foam"), ("sample_rate_hz", fs),
                     ("trigger_sample", np.int64(trig)), ("specimen.length_mm", np.int32(184))]:
            f.attrs[k] = v
        g = f.create_group("channels")
        d = g.create_dataset("P1", data=np.asarray(p1, "<f4"))
        d.attrs["sensitivity_pa_per_v"] = 1.0e6
        g.create_dataset("SG1", data=np.asarray(sg1, np.float64).astype(">f4"))
        d = g.create_dataset("SG2", data=np.asarray(sg1, np.float64).astype("<f4"),
                             chunks=True, compression="gzip")
        assert g["P1"].chunks is None and g["SG1"].chunks is None

    expect = {
        "P1": np.asarray(p1, "<f4"),
        "SG1": np.asarray(sg1, np.float64).astype("<f4"),
        "SG2": (offset + scale * counts.astype(np.float64)).astype("<f4"),
    }
    for label, comp in [("zstd", CompressionType.ZSTD), ("lz4", CompressionType.LZ4), ("none", CompressionType.NONE),
                        ("unchunked", CompressionType.NONE)]:
        with open(os.path.join(out, f"tools_{label}.mcap"), "wb") as fh:
            w = Writer(fh, compression=comp, chunk_size=64 * 1024, use_chunking=label != "unchunked")
            w.start(profile="", library="python-mcap xcheck")
            sid = w.register_schema("blastlab/SampleChunk", "ros1msg", SCHEMA)
            ids = {}
            for name, kind in [("P1", "pressure"), ("SG1", "strain"), ("SG2", "strain")]:
                md = {"kind": kind, "unit": "V"}
                if name == "P1":
                    md["sensitivity_pa_per_v"] = "1000000"
                ids[name] = w.register_channel(f"/daq/{name}", "ros1", sid, md)
            w.add_metadata("shot", {"shot_id": "PY-1", "kind": "foam", "sample_rate_hz": "625000",
                                    "trigger_sample": str(trig), "specimen.length_mm": "184"})
            step = 3000 if label != "none" else 1234
            for start in range(0, n, step):
                end = min(n, start + step)
                t = int(round(start * 1e9 / fs))
                for name, arr in expect.items():
                    body = struct.pack("<ddI", (start - trig) / fs, 1.0 / fs, end - start) + arr[start:end].tobytes()
                    w.add_message(ids[name], log_time=t, data=body, publish_time=t, sequence=start // step)
            w.finish()


if __name__ == "__main__":
    if sys.argv[1] == "read":
        read(sys.argv[2], sys.argv[3], sys.argv[4])
    elif sys.argv[1] == "write":
        write(sys.argv[2])
    else:
        sys.exit(f"unknown mode {sys.argv[1]}")
