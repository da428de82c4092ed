"""Write fixtures/foreign/: exports of shot records as other programs write them, each beside
its writer's truth (NAME.truth.json: the rate, the trigger, every channel's name, unit, factor
to SI and samples as the writer held them before printing, and the print precision).

The writers are the tools a lab uses, not blastlab: pandas' to_csv in several dialects, numpy's
savetxt, the csv module with its quoting, an oscilloscope-layout writer (Tektronix CSV, one
file a channel, metadata in the first three columns), a LeCroy-style writer, a tunnel's
one-gauge-a-file writer with a `# key value` head. tests/foreign_corpus.rs reads every file
with blastlab and checks it against the truth.

Run: .venv-xtest/bin/python tests/python/foreign_corpus.py fixtures/foreign
(deterministic in every sample and truth; the workbooks and MAT files carry their writers' timestamps, so their bytes change from run to run).
"""

import csv
import io
import json
import os
import struct
import sys

import numpy as np
import pandas as pd

PSI = 6894.757293168361
OUT = sys.argv[1] if len(sys.argv) > 1 else "fixtures/foreign"
N = 800


def signals(seed, fs, trig, n=N):
    """A blast-like pressure (Pa), a second pressure, and a gauge-like volt signal."""
    rng = np.random.RandomState(seed)
    t = (np.arange(n) - trig) / fs
    a = np.clip(t, 0, None)
    td = 40 / fs
    p1 = np.where(t >= 0, 1.2e6 * (1 - a / td) * np.exp(-1.5 * a / td), 0.0)
    p1 += rng.normal(0, 3e3, n)
    p2 = np.where(t >= 8 / fs, 0.5e6 * np.exp(-np.clip(t - 8 / fs, 0, None) / td), 0.0)
    p2 += rng.normal(0, 2e3, n)
    v = 0.8 * np.sin(2 * np.pi * 15e3 * np.clip(t, 0, None)) * (t >= 0) + rng.normal(0, 0.004, n)
    return t, p1, p2, v


CORPUS = []


def truth(name, writer, layout, fs, trig, channels, hints=None, rel=0.0, abs_tol=0.0, reader="foreign"):
    """channels: (expected name, label, unit as written, factor to SI, values as written)."""
    CORPUS.append(name)
    doc = {
        "file": name,
        "writer": writer,
        "layout": layout,
        "reader": reader,
        "sample_rate_hz": fs,
        "trigger_sample": trig,
        "hints": hints or {},
        "rel_tol": rel,
        "abs_tol": abs_tol,
        "channels": [
            {"name": n, "label": l, "unit": u, "to_si": f, "samples": [float(x) for x in v]}
            for (n, l, u, f, v) in channels
        ],
    }
    with open(os.path.join(OUT, name + ".truth.json"), "w") as f:
        json.dump(doc, f)


def path(name):
    return os.path.join(OUT, name)


def pandas_dialects():
    fs, trig = 625_000.0, 100
    t, p1, p2, v = signals(1, fs, trig)
    # 1. pandas defaults: names and units in one header, comma, decimal point
    df = pd.DataFrame({"Time/s": t, "P1/V": p1 / 4e5, "P2/V": p2 / 4e5})
    df.to_csv(path("pandas-default.csv"), index=False)
    truth("pandas-default.csv", "pandas to_csv", "comma, Name/unit header", fs, trig,
          [("P1", "P1/V", "V", 1.0, p1 / 4e5), ("P2", "P2/V", "V", 1.0, p2 / 4e5)], rel=1e-15)
    # 2. kPa columns in brackets: converted to Pa before any figure
    df = pd.DataFrame({"Time [s]": t, "P1 [kPa]": p1 / 1e3, "P2 [kPa]": p2 / 1e3})
    df.to_csv(path("pandas-kpa.csv"), index=False, float_format="%.6g")
    truth("pandas-kpa.csv", "pandas to_csv float_format=%.6g", "comma, Name [unit]", fs, trig,
          [("P1", "P1 [kPa]", "kPa", 1e3, p1 / 1e3), ("P2", "P2 [kPa]", "kPa", 1e3, p2 / 1e3)],
          rel=5e-6, abs_tol=0.0)
    # 3. semicolons, decimal commas, a units row (a German Excel)
    df = pd.DataFrame({"Zeit": t, "P1": p1 / 1e5, "P2": p2 / 1e5})
    buf = io.StringIO()
    buf.write("Zeit;P1;P2\ns;bar;bar\n")
    df.to_csv(buf, sep=";", decimal=",", index=False, header=False)
    open(path("pandas-semicolon-decimal-comma.csv"), "w").write(buf.getvalue())
    truth("pandas-semicolon-decimal-comma.csv", "pandas to_csv sep=; decimal=,", "semicolon, decimal comma, units row", fs, trig,
          [("P1", "P1", "bar", 1e5, p1 / 1e5), ("P2", "P2", "bar", 1e5, p2 / 1e5)], rel=1e-15)
    # 4. tabs, psi
    df = pd.DataFrame({"Time (s)": t, "P1 (psi)": p1 / PSI, "SG1 (V)": v})
    df.to_csv(path("pandas-tab-psi.txt"), sep="\t", index=False)
    truth("pandas-tab-psi.txt", "pandas to_csv sep=tab", "tab, Name (unit)", fs, trig,
          [("P1", "P1 (psi)", "psi", PSI, p1 / PSI), ("SG1", "SG1 (V)", "V", 1.0, v)], rel=1e-15)
    # 5. a spreadsheet's re-save: every field quoted, CR-only line ends
    df = pd.DataFrame({"Time/s": t, "P1/MPa": p1 / 1e6, "P2/MPa": p2 / 1e6})
    df.to_csv(path("pandas-quoted-cr.csv"), index=False, quoting=csv.QUOTE_ALL, lineterminator="\r")
    truth("pandas-quoted-cr.csv", "pandas to_csv quoting=QUOTE_ALL lineterminator=CR", "comma, every field quoted, CR line ends", fs, trig,
          [("P1", "P1/MPa", "MPa", 1e6, p1 / 1e6), ("P2", "P2/MPa", "MPa", 1e6, p2 / 1e6)], rel=1e-15)
    # 6. UTF-16 with its mark, CRLF (what Windows programs save as "Unicode text")
    df = pd.DataFrame({"Time/s": t, "P1/mbar": p1 / 100, "P2/mbar": p2 / 100})
    df.to_csv(path("pandas-utf16.txt"), sep="\t", index=False, encoding="utf-16", lineterminator="\r\n")
    truth("pandas-utf16.txt", "pandas to_csv encoding=utf-16", "UTF-16 tab CRLF", fs, trig,
          [("P1", "P1/mbar", "mbar", 100.0, p1 / 100), ("P2", "P2/mbar", "mbar", 100.0, p2 / 100)], rel=1e-15)
    # 7. UTF-8 with a mark, CRLF, atm
    df = pd.DataFrame({"Time/s": t, "P1/atm": p1 / 101325.0})
    df.to_csv(path("pandas-bom-crlf.csv"), index=False, encoding="utf-8-sig", lineterminator="\r\n")
    truth("pandas-bom-crlf.csv", "pandas to_csv encoding=utf-8-sig", "BOM, CRLF, one data column", fs, trig,
          [("P1", "P1/atm", "atm", 101325.0, p1 / 101325.0)], rel=1e-15)
    # 8. a time column printed to 3 significant digits: its times repeat
    df = pd.DataFrame({"Time/s": t + 1e-3, "P1/Pa": p1})
    df.to_csv(path("pandas-coarse-time.csv"), index=False, float_format="%.3g")
    pos = t + 1e-3
    truth("pandas-coarse-time.csv", "pandas to_csv float_format=%.3g", "comma, coarse time column", fs, trig - 625,
          [("P1", "P1/Pa", "Pa", 1.0, p1)], rel=5e-3)
    # 9. a channel name holding a comma (pandas quotes it), microstrain
    df = pd.DataFrame({"Time/s": t, "P1, face [kPa]": p1 / 1e3, "SG1 [µε]": v * 1e3})
    df.to_csv(path("pandas-comma-name.csv"), index=False)
    truth("pandas-comma-name.csv", "pandas to_csv", "comma, a quoted name with a comma, µε", fs, trig,
          [("P1", "P1, face [kPa]", "kPa", 1e3, p1 / 1e3), ("SG1", "SG1 [µε]", "µε", 1e-6, v * 1e3)], rel=1e-15)
    # 10. Latin-1 header (a µV unit written by a Windows program)
    df = pd.DataFrame({"Zeit [s]": t, "SG1 [µV]": v * 1e6, "SG2 [mV]": v * 1e3})
    df.to_csv(path("pandas-latin1.csv"), sep=";", index=False, encoding="latin-1")
    truth("pandas-latin1.csv", "pandas to_csv encoding=latin-1", "semicolon, Latin-1 µV header", fs, trig,
          [("SG1", "SG1 [µV]", "V", 1.0, v), ("SG2", "SG2 [mV]", "V", 1.0, v)], rel=2e-7)
    # 11. GBK text in a name (a Chinese lab's export)
    df = pd.DataFrame({"Time/s": t, "P1 压力/kPa": p1 / 1e3})
    df.to_csv(path("pandas-gbk.csv"), index=False, encoding="gbk")
    truth("pandas-gbk.csv", "pandas to_csv encoding=gbk", "comma, GBK bytes in a name", fs, trig,
          [("P1", None, "kPa", 1e3, p1 / 1e3)], rel=1e-15)
    # 12. time in milliseconds
    df = pd.DataFrame({"Time [ms]": t * 1e3, "P1 [kPa]": p1 / 1e3})
    df.to_csv(path("pandas-time-ms.csv"), index=False, float_format="%.9g")
    truth("pandas-time-ms.csv", "pandas to_csv", "comma, time in ms", fs, trig,
          [("P1", "P1 [kPa]", "kPa", 1e3, p1 / 1e3)], rel=1e-8)
    # 13. time in microseconds, 12.5 MHz (an SHPB scope)
    fs2, trig2 = 12.5e6, 200
    t2, q1, q2, w = signals(13, fs2, trig2)
    df = pd.DataFrame({"t (us)": t2 * 1e6, "incident (V)": w, "transmitted (V)": w * 0.3})
    df.to_csv(path("pandas-time-us-12MHz.csv"), index=False, float_format="%.8g")
    truth("pandas-time-us-12MHz.csv", "pandas to_csv", "comma, time in us, 12.5 MHz", fs2, trig2,
          [("incident", "incident (V)", "V", 1.0, w), ("transmitted", "transmitted (V)", "V", 1.0, w * 0.3)], rel=1e-7)
    # 14. a simulation's output: steps jitter about 10 us
    rng = np.random.RandomState(14)
    tj = np.arange(N) * 1e-5 + rng.uniform(-0.06e-6, 0.13e-6, N)
    df = pd.DataFrame({"time": tj, "P1_Pa": p1})
    buf = io.StringIO()
    df.to_csv(buf, index=False, header=["Time", "P1"])
    text = buf.getvalue().replace("Time,P1\n", "Time,P1\ns,Pa\n", 1)
    open(path("pandas-jittered-time.csv"), "w").write(text)
    truth("pandas-jittered-time.csv", "pandas to_csv", "comma, units row, jittered time steps", 1e5, 0,
          [("P1", "P1", "Pa", 1.0, p1)], rel=1e-15)
    # 15. trailing delimiter on every row (LabVIEW's spreadsheet writer)
    buf = io.StringIO()
    buf.write("Time;P1;P2;\ns;V;V;\n")
    for a, b, c in zip(t, p1 / 4e5, p2 / 4e5):
        buf.write(f"{a:.8e};{b:.6e};{c:.6e};\n")
    open(path("labview-trailing-delimiter.txt"), "w").write(buf.getvalue())
    truth("labview-trailing-delimiter.txt", "python format %.6e", "semicolon, trailing delimiter", fs, trig,
          [("P1", "P1", "V", 1.0, p1 / 4e5), ("P2", "P2", "V", 1.0, p2 / 4e5)], rel=5e-7)


def numpy_dialects():
    fs, trig = 1_250_000.0, 300
    t, p1, p2, v = signals(2, fs, trig)
    data = np.column_stack([t, v, v * 0.5])
    # 16. savetxt: spaces, %.18e, the names commented out above the data
    np.savetxt(path("numpy-savetxt.txt"), data, header="Time incident transmitted")
    truth("numpy-savetxt.txt", "numpy savetxt", "spaces, # names header", fs, trig,
          [("incident", "incident", "V", 1.0, v), ("transmitted", "transmitted", "V", 1.0, v * 0.5)], rel=1e-15)
    # 17. savetxt with commas, %.6g, the header with units
    np.savetxt(path("numpy-savetxt-comma.csv"), np.column_stack([t, v * 1e3, v * 0.5e3]), delimiter=",", fmt="%.9g",
               header="Time (s),incident (mV),transmitted (mV)", comments="")
    truth("numpy-savetxt-comma.csv", "numpy savetxt delimiter=,", "comma, %.9g, mV", fs, trig,
          [("incident", "incident (mV)", "V", 1.0, v), ("transmitted", "transmitted (mV)", "V", 1.0, v * 0.5)], rel=1e-8)
    # 18. savetxt, tabs, no header at all: the rate given by the user
    np.savetxt(path("numpy-savetxt-bare.tsv"), np.column_stack([v, v * 0.5]), delimiter="\t", fmt="%.7e")
    truth("numpy-savetxt-bare.tsv", "numpy savetxt, no header", "tab, no header, no time", fs, 0,
          [("CH1", None, "V", 1.0, v), ("CH2", None, "V", 1.0, v * 0.5)], hints={"sample_rate_hz": fs}, rel=5e-8)
    # 19. one column, with the time column beside it
    np.savetxt(path("numpy-one-channel.csv"), np.column_stack([t, p1 / 1e3]), delimiter=",",
               header="Time [s],P1 [kPa]", comments="", fmt="%.10g")
    truth("numpy-one-channel.csv", "numpy savetxt", "comma, time and one channel", fs, trig,
          [("P1", "P1 [kPa]", "kPa", 1e3, p1 / 1e3)], rel=1e-9)
    # 20. fixed-width columns aligned with spaces, names row above
    buf = io.StringIO()
    buf.write(f"{'Time':>16} {'P1':>14} {'P2':>14}\n{'s':>16} {'kPa':>14} {'kPa':>14}\n")
    for a, b, c in zip(t, p1 / 1e3, p2 / 1e3):
        buf.write(f"{a:16.9e} {b:14.6f} {c:14.6f}\n")
    open(path("fixed-width.txt"), "w").write(buf.getvalue())
    truth("fixed-width.txt", "python format, fixed width", "spaces, names and units rows", fs, trig,
          [("P1", "P1", "kPa", 1e3, p1 / 1e3), ("P2", "P2", "kPa", 1e3, p2 / 1e3)], abs_tol=5e-7)


def csv_module_dialects():
    fs, trig = 500_000.0, 50
    t, p1, p2, v = signals(3, fs, trig)
    # 21. csv.writer QUOTE_ALL with semicolons
    with open(path("csv-quote-all.csv"), "w", newline="") as f:
        w = csv.writer(f, delimiter=";", quoting=csv.QUOTE_ALL)
        w.writerow(["Time", "P1", "P2"])
        w.writerow(["s", "kPa", "kPa"])
        for a, b, c in zip(t, p1 / 1e3, p2 / 1e3):
            w.writerow([repr(float(a)), repr(float(b)), repr(float(c))])
    truth("csv-quote-all.csv", "csv.writer QUOTE_ALL", "semicolon, all quoted, units row", fs, trig,
          [("P1", "P1", "kPa", 1e3, p1 / 1e3), ("P2", "P2", "kPa", 1e3, p2 / 1e3)], rel=1e-15)
    # 22. commas as delimiter and as decimal mark: the numbers quoted (QUOTE_MINIMAL)
    with open(path("csv-decimal-comma-quoted.csv"), "w", newline="") as f:
        w = csv.writer(f, delimiter=",", quoting=csv.QUOTE_MINIMAL)
        w.writerow(["Zeit [s]", "P1 [bar]"])
        for a, b in zip(t, p1 / 1e5):
            w.writerow([f"{a:.9e}".replace(".", ","), f"{b:.7f}".replace(".", ",")])
    truth("csv-decimal-comma-quoted.csv", "csv.writer QUOTE_MINIMAL, decimal comma", "comma delimiter, quoted decimal commas", fs, trig,
          [("P1", "P1 [bar]", "bar", 1e5, p1 / 1e5)], abs_tol=5e-8)
    # 23. the excel-tab dialect, CRLF, blank line after the header
    with open(path("csv-excel-tab.txt"), "w", newline="") as f:
        w = csv.writer(f, dialect="excel-tab")
        w.writerow(["Time (s)", "SG1 (V)", "SG2 (V)", "SG3 (V)", "SG4 (V)"])
        w.writerow([])
        for a, b in zip(t, v):
            w.writerow([f"{a:.9e}", f"{b:.6f}", f"{-b:.6f}", f"{b * 1.01:.6f}", f"{b * 0.99:.6f}"])
    truth("csv-excel-tab.txt", "csv.writer excel-tab", "tab, CRLF, blank line", fs, trig,
          [("SG1", "SG1 (V)", "V", 1.0, v), ("SG2", "SG2 (V)", "V", 1.0, -v),
           ("SG3", "SG3 (V)", "V", 1.0, v * 1.01), ("SG4", "SG4 (V)", "V", 1.0, v * 0.99)], abs_tol=5e-7)
    # 24. a German DAQ head block, semicolons, decimal commas, a names and a units row
    buf = io.StringIO()
    buf.write("Startzeit;06.03.2019 14:39:34\nAbtastrate;500000 Hz\nTriggerSample;-50\n\n")
    buf.write("Kanal;P1 (Druck);P2 (Druck)\nZeit;Signal;Signal\ns;kPa;kPa\n")
    k0 = trig + 50  # the first row 50 samples after the trigger: TriggerSample;-50
    for a, b, c in zip(t[k0:], p1[k0:] / 1e3, p2[k0:] / 1e3):
        buf.write(f"{a:.8e};{b:.5f};{c:.5f}\n".replace(".", ","))
    open(path("daq-german-head.txt"), "w").write(buf.getvalue())
    truth("daq-german-head.txt", "python format, German DAQ layout", "head block, decimal comma", fs, -50,
          [("P1", "P1 (Druck)", "kPa", 1e3, p1[k0:] / 1e3), ("P2", "P2 (Druck)", "kPa", 1e3, p2[k0:] / 1e3)], abs_tol=5e-6)


def scope_layouts():
    """Tektronix CSV: one file a channel, metadata in columns 1-3, time and value in 4-5."""
    fs, trig = 25e6, 250
    n = 1000
    t, p1, p2, v = signals(4, fs, trig, n)
    chans = {"CH1": v, "CH2": v * 0.5, "CH3": -v, "CH4": v * 0.25}
    for k, (name, y) in enumerate(chans.items()):
        meta = [("Record Length", f"{n:.6e}", ""), ("Sample Interval", f"{1 / fs:.6e}", ""),
                ("Trigger Point", f"{trig:.12e}", ""), ("", "", ""), ("", "", ""),
                ("Source", name, ""), ("Vertical Units", "V", ""), ("Vertical Scale", "2.0e-01", ""),
                ("Vertical Offset", "0.0e+00", ""), ("Horizontal Units", "s", ""),
                ("Horizontal Scale", "4.0e-06", ""), ("Pt Fmt", "Y", ""), ("Yzero", "0.0e+00", ""),
                ("Probe Atten", "1.0e+00", ""), ("Model Number", "TDS2024C", ""),
                ("Serial Number", "C012345", ""), ("Firmware Version", "FV:v24.26", "")]
        fname = f"tek-{name}.csv"
        with open(path(fname), "w", newline="") as f:
            for i in range(n):
                m = meta[i] if i < len(meta) else ("", "", "")
                f.write(f"{m[0]},{m[1]},{m[2]},{t[i]:.9e},{y[i]:.5f}\r\n")
        truth(fname, "Tektronix CSV layout", "metadata in columns 1-3, time and value in 4-5", fs, trig,
              [(name, None, "V", 1.0, y)], abs_tol=5e-6)
    # LeCroy-style: a head, then "Time,Ampl"
    fs, trig = 10e6, 100
    t, p1, p2, v = signals(5, fs, trig)
    with open(path("lecroy-C1.csv"), "w", newline="") as f:
        f.write(f"LECROYWS3024,4126,Waveform\r\nSegments,1,SegmentSize,{N}\r\nSegment,TrigTime,TimeSinceSegment1\r\n")
        f.write("#1,13-Mar-2019 10:57:00,0                 \r\nTime,Ampl\r\n")
        for a, b in zip(t, v):
            f.write(f"{a:.6e},{b:.6g}\r\n")
    truth("lecroy-C1.csv", "LeCroy CSV layout", "head lines, Time,Ampl", fs, trig,
          [("Ampl", "Ampl", "V", 1.0, v)], rel=5e-6, hints={})


def tunnel_gauges():
    """A free-piston tunnel's one file a gauge: a `# key value` head, no time column."""
    fs = 1e6
    dt = 1 / fs
    for k, (name, unit, scale) in enumerate([("pitot", "kPa", 1e3), ("wall1", "Pa", 1.0), ("nozzle", "MPa", 1e6)]):
        t, p1, p2, v = signals(10 + k, fs, 120)
        y = p1 / scale
        lines = [f"# name {name}", f"# timeInterval {dt:.6e}", f"# timeStart {-120 * dt:.6e}",
                 f"# dataUnits {unit}", "# withTimeColumn no", f"# nSamples {N}"]
        fname = f"tunnel-{name}.txt"
        with open(path(fname), "w") as f:
            f.write("\n".join(lines) + "\n")
            for x in y:
                f.write(f"{x:.8g}\n")
        truth(fname, "tunnel gauge writer", "# key value head, one column, no time", fs, 120,
              [(name, None, unit, scale, y)], rel=1e-7)


def kolsky_side_block():
    """A Kolsky lab's tab export: the metadata block in the first two columns, the waveforms
    beside it."""
    fs, trig = 2e6, 400
    t, p1, p2, v = signals(6, fs, trig)
    meta = [("Specimen", "Al6061-3"), ("Length (mm)", "5.02"), ("Diameter (mm)", "9.98"),
            ("Striker (mm)", "305"), ("Sample Rate", "2000000"), ("Operator", "JK")]
    with open(path("kolsky-side-block.txt"), "w") as f:
        f.write("Parameter\tValue\tTime (s)\tIncident (V)\tTransmitted (V)\n")
        for i in range(N):
            m = meta[i] if i < len(meta) else ("", "")
            f.write(f"{m[0]}\t{m[1]}\t{t[i]:.9e}\t{v[i]:.6f}\t{0.4 * v[i]:.6f}\n")
    truth("kolsky-side-block.txt", "Kolsky-lab tab layout", "metadata in columns 1-2 beside the waveforms", fs, trig,
          [("Incident", "Incident (V)", "V", 1.0, v), ("Transmitted", "Transmitted (V)", "V", 1.0, 0.4 * v)], abs_tol=5e-7)


def tdms_value(t, v, e):
    if t == 0x20:
        b = v.encode()
        return struct.pack(e + "I", len(b)) + b
    return struct.pack(e + {0x02: "h", 0x03: "i", 0x07: "I", 0x09: "f", 0x0A: "d"}[t], v)


def tdms_segment(objects, raw, toc, big=False):
    """One TDMS segment written from NI's description of the format (not npTDMS): objects
    are (path, raw-data index bytes, [(name, type, value)])."""
    e = ">" if big else "<"
    meta = struct.pack(e + "I", len(objects))
    for path, index, props in objects:
        pb = path.encode()
        meta += struct.pack(e + "I", len(pb)) + pb + index + struct.pack(e + "I", len(props))
        for name, t, v in props:
            nb = name.encode()
            meta += struct.pack(e + "I", len(nb)) + nb + struct.pack(e + "I", t) + tdms_value(t, v, e)
    toc |= (1 << 1) | (1 << 3) | (1 << 2) | ((1 << 6) if big else 0)
    # the ToC mask is little-endian always; the rest of the lead-in in the segment's order
    lead = b"TDSm" + struct.pack("<I", toc) + struct.pack(e + "IQQ", 4713, len(meta) + len(raw), len(meta))
    return lead + meta + raw


def tdms_files():
    from nptdms import ChannelObject, GroupObject, RootObject, TdmsFile, TdmsWriter
    fs, trig = 1_000_000.0, 200
    t, p1, p2, v = signals(20, fs, trig)
    props = lambda unit: {"wf_increment": 1 / fs, "wf_start_offset": -trig / fs, "unit_string": unit}
    # npTDMS, two segments of float64 (LabVIEW logs in pieces), volts and kPa
    with TdmsWriter(path("nptdms-two-segments.tdms")) as w:
        root = RootObject(properties={"operator": "JK", "tube": "seed"})
        for part in (slice(0, N // 2), slice(N // 2, N)):
            w.write_segment([root, GroupObject("Shot", properties={}),
                             ChannelObject("Shot", "P1", p1[part] / 1e3, properties=props("kPa")),
                             ChannelObject("Shot", "SG1", v[part], properties=props("Volts"))])
    truth("nptdms-two-segments.tdms", "npTDMS TdmsWriter", "TDMS, two segments, f64", fs, trig,
          [("P1", "P1", "kPa", 1e3, p1 / 1e3), ("SG1", "SG1", "V", 1.0, v)], rel=1e-15, reader="tdms")
    # npTDMS, float32 channels, a name with spaces and brackets
    with TdmsWriter(path("nptdms-float32.tdms")) as w:
        w.write_segment([ChannelObject("Bars", "Incident bar [V]", v.astype(np.float32), properties=props("V")),
                         ChannelObject("Bars", "Transmitted bar [V]", (0.3 * v).astype(np.float32), properties=props("V"))])
    truth("nptdms-float32.tdms", "npTDMS TdmsWriter float32", "TDMS, f32, names with spaces", fs, trig,
          [("Incident_bar_V", "Incident bar [V]", "V", 1.0, v.astype(np.float32)),
           ("Transmitted_bar_V", "Transmitted bar [V]", "V", 1.0, (0.3 * v).astype(np.float32))], rel=0.0, reader="tdms")

    def plain_index(e, dtype, n):
        return struct.pack(e + "IIIQ", 20, dtype, 1, n)

    def chan_props(unit):
        return [("wf_increment", 0x0A, 1 / fs), ("wf_start_offset", 0x0A, -trig / fs), ("unit_string", 0x20, unit)]

    # interleaved f64, little- and big-endian, in two segments each
    for big in (False, True):
        e = ">" if big else "<"
        data = np.column_stack([p1 / 1e5, p2 / 1e5])
        segs = b""
        for part in (slice(0, N // 2), slice(N // 2, N)):
            objs = [("/", struct.pack(e + "I", 0xFFFFFFFF), []), ("/'Tube'", struct.pack(e + "I", 0xFFFFFFFF), []),
                    ("/'Tube'/'P1'", plain_index(e, 0x0A, part.stop - part.start), chan_props("bar")),
                    ("/'Tube'/'P2'", plain_index(e, 0x0A, part.stop - part.start), chan_props("bar"))]
            raw = data[part].astype(e + "f8").tobytes()
            segs += tdms_segment(objs, raw, toc=(1 << 5), big=big)
        name = f"tdms-interleaved-{'be' if big else 'le'}.tdms"
        open(path(name), "wb").write(segs)
        back = TdmsFile.read(path(name))
        assert np.array_equal(back["Tube"]["P1"][:], p1 / 1e5), "npTDMS reads the hand-written file back"
        truth(name, "a TDMS writer from NI's format description (checked by npTDMS)", "TDMS interleaved " + ("big" if big else "little") + "-endian",
              fs, trig, [("P1", "P1", "bar", 1e5, p1 / 1e5), ("P2", "P2", "bar", 1e5, p2 / 1e5)], rel=1e-15, reader="tdms")
    # DAQmx raw data: int16 counts of two channels in one buffer, each with its linear scale
    e = "<"
    counts = np.round(np.column_stack([v / 3.0518e-4, 0.5 * v / 3.0518e-4])).astype("<i2")
    slope, icpt = 3.0518e-4, 0.0015

    def daqmx_index(n, offset):
        return (struct.pack(e + "I", 0x00001269) + struct.pack(e + "IIQ", 0xFFFFFFFF, 1, n)
                + struct.pack(e + "I", 1) + struct.pack(e + "IIIII", 3, 0, offset, 0, 0)
                + struct.pack(e + "I", 1) + struct.pack(e + "I", 4))

    def daqmx_props():
        # as DAQmx logs: scale 0 the raw scaler's counts, scale 1 linear on scale 0
        return chan_props("Volts") + [("NI_Number_Of_Scales", 0x07, 2), ("NI_Scale[1]_Scale_Type", 0x20, "Linear"),
                                      ("NI_Scale[1]_Linear_Slope", 0x0A, slope), ("NI_Scale[1]_Linear_Y_Intercept", 0x0A, icpt),
                                      ("NI_Scale[1]_Linear_Input_Source", 0x07, 0)]
    objs = [("/", struct.pack(e + "I", 0xFFFFFFFF), []), ("/'Dev1'", struct.pack(e + "I", 0xFFFFFFFF), []),
            ("/'Dev1'/'ai0'", daqmx_index(N, 0), daqmx_props()), ("/'Dev1'/'ai1'", daqmx_index(N, 2), daqmx_props())]
    open(path("tdms-daqmx.tdms"), "wb").write(tdms_segment(objs, counts.tobytes(), toc=(1 << 7)))
    back = TdmsFile.read(path("tdms-daqmx.tdms"))
    want0 = counts[:, 0] * slope + icpt
    want1 = counts[:, 1] * slope + icpt
    assert np.allclose(back["Dev1"]["ai0"][:], want0, rtol=1e-12), "npTDMS scales the DAQmx data the same"
    truth("tdms-daqmx.tdms", "a TDMS writer from NI's format description (DAQmx raw data, checked by npTDMS)", "TDMS DAQmx int16 with linear scales",
          fs, trig, [("ai0", "ai0", "V", 1.0, want0), ("ai1", "ai1", "V", 1.0, want1)], rel=1e-12, reader="tdms")


def mat_files():
    import scipy.io
    fs, trig = 625_000.0, 150
    t, p1, p2, v = signals(30, fs, trig)
    # scipy's savemat: a time vector and the channels (column vectors, as MATLAB saves them)
    scipy.io.savemat(path("scipy-savemat.mat"), {"t": t.reshape(-1, 1), "P1": (p1 / 4e5).reshape(-1, 1),
                                               "P2": (p2 / 4e5).reshape(-1, 1), "note": "shot 12"})
    truth("scipy-savemat.mat", "scipy.io.savemat", "MAT v5, t and channels", fs, trig,
          [("P1", "P1", "V", 1.0, p1 / 4e5), ("P2", "P2", "V", 1.0, p2 / 4e5)], rel=1e-15, reader="mat")
    # compressed, no time vector: the rate and the trigger as scalars, float32 and int16 data
    scipy.io.savemat(path("scipy-savemat-compressed.mat"),
                     {"fs": fs, "trigger_sample": trig, "SG1": v.astype(np.float32),
                      "counts": np.round(v * 1e4).astype(np.int16)}, do_compression=True)
    truth("scipy-savemat-compressed.mat", "scipy.io.savemat do_compression=True", "MAT v5 compressed, fs and trigger scalars", fs, trig,
          [("SG1", "SG1", "V", 1.0, v.astype(np.float32)), ("counts", "counts", "V", 1.0, np.round(v * 1e4))], rel=0.0, reader="mat")


def workbooks():
    import openpyxl
    fs, trig = 500_000.0, 80
    t, p1, p2, v = signals(40, fs, trig)
    # openpyxl: a head block, a names row and a units row, numbers as cells
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Shot 7"
    ws.append(["Sample rate", 500000])
    ws.append(["Operator", "JK"])
    ws.append([])
    ws.append(["Time", "P1", "P2"])
    ws.append(["s", "kPa", "kPa"])
    for a, b, c in zip(t, p1 / 1e3, p2 / 1e3):
        ws.append([float(a), float(b), float(c)])
    wb.create_sheet("Notes").append(["free text", "on a second sheet"])
    wb.save(path("openpyxl-head.xlsx"))
    truth("openpyxl-head.xlsx", "openpyxl", "xlsx: head, names and units rows", fs, trig,
          [("P1", "P1", "kPa", 1e3, p1 / 1e3), ("P2", "P2", "kPa", 1e3, p2 / 1e3)], rel=1e-15, reader="sheet")
    # pandas to_excel: units in the header, the index left out
    df = pd.DataFrame({"Time [s]": t, "P1 [psi]": p1 / PSI, "SG1 [V]": v})
    df.to_excel(path("pandas-to-excel.xlsx"), index=False, sheet_name="data")
    truth("pandas-to-excel.xlsx", "pandas to_excel (openpyxl)", "xlsx: Name [unit] header", fs, trig,
          [("P1", "P1 [psi]", "psi", PSI, p1 / PSI), ("SG1", "SG1 [V]", "V", 1.0, v)], rel=1e-15, reader="sheet")
    # pandas to_excel to an OpenDocument sheet (LibreOffice's)
    df = pd.DataFrame({"Time/s": t, "P1/bar": p1 / 1e5})
    df.to_excel(path("pandas-to-ods.ods"), index=False, engine="odf")
    truth("pandas-to-ods.ods", "pandas to_excel engine=odf", "ods: Name/unit header", fs, trig,
          [("P1", "P1/bar", "bar", 1e5, p1 / 1e5)], rel=1e-15, reader="sheet")


def main():
    os.makedirs(OUT, exist_ok=True)
    pandas_dialects()
    numpy_dialects()
    csv_module_dialects()
    scope_layouts()
    tunnel_gauges()
    kolsky_side_block()
    tdms_files()
    mat_files()
    workbooks()
    with open(os.path.join(OUT, "index.json"), "w") as f:
        json.dump(CORPUS, f, indent=0)
    print(f"{len(CORPUS)} exports in {OUT}")


if __name__ == "__main__":
    main()
