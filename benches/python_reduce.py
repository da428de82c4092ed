"""The reduction a lab would write in numpy, for the side-by-side figure of BENCHMARKS.md
(`.venv-xtest/bin/python benches/python_reduce.py`): one 2 s, 6-channel shot already in
memory (1.25 M float32 samples a channel), baselines, P1 to Pa, the gauge mean, the ring
period from an rFFT, the moving average over it (cumsum), the calibrated stress, the applied
and transmitted peaks, impulses and the plateau's median. Best of 5, imports excluded."""
import time
import numpy as np

fs, n, trig = 625e3, 1_250_000, 1000


def shot():
    """The synthetic shot the in-memory figure is timed on."""
    rng = np.random.default_rng(1)
    t = (np.arange(n) - trig) / fs
    p1 = np.where(t > 2e-4, 1.2e6 * (1 - (t - 2e-4) / 8e-3) * np.exp(-(t - 2e-4) / 8e-3), 0) / 4e5
    chans = [p1.astype(np.float32), p1.astype(np.float32)]
    sig = np.where((t > 1e-3) & (t < 4e-3), 4.2e5, 0.0) / 2.4e6
    for k in range(4):
        chans.append((sig * (1 + 0.03 * k) + 1e-3 * rng.standard_normal(n)).astype(np.float32))
    return chans


def reduce(ch, fs=fs, trig=trig):
    """ch: P1, P2, SG1..SG4 (volts, float32); fs in Hz; trig the trigger sample."""
    n = len(ch[0])
    base = [c[:trig].mean(dtype=np.float64) for c in ch]
    p = (ch[0].astype(np.float64) - base[0]) * 4e5
    g = sum(ch[k].astype(np.float64) - base[k] for k in range(2, 6)) / 4
    a = int(np.argmax(np.abs(g) > 0.05 * np.abs(g).max()))
    seg = np.diff(g[a:a + 16384])
    seg = (seg - seg.mean()) * np.hanning(len(seg))
    spec = np.abs(np.fft.rfft(seg, 65536)) ** 2
    f = np.fft.rfftfreq(65536, 1 / fs)
    band = (f > 10e3) & (f < 100e3)
    period = 1 / f[band][np.argmax(spec[band])]
    w = int(round(period * fs))
    c = np.cumsum(np.concatenate(([0.0], g)))
    ma = np.empty_like(g)
    h = w // 2
    ma[h:n - h] = (c[w:] - c[:-w])[: n - 2 * h] / w
    ma[:h] = ma[h]
    ma[n - h:] = ma[n - h - 1]
    s = ma * 2.4e6
    pa = p[trig:]
    end = np.argmax(pa[np.argmax(pa > 0.1 * pa.max()):] <= 0)
    imp_a = pa[: end].sum() / fs
    st = s[trig:]
    arr = int(np.argmax(st > 0.1 * st.max()))
    plateau = np.median(st[arr + w: arr + 3 * w])
    imp_t = st[arr:][st[arr:] > 0].sum() / fs
    return pa.max(), imp_a, st.max(), plateau, imp_t


if __name__ == "__main__":
    chans = shot()
    best = 1e9
    for _ in range(5):
        t0 = time.perf_counter()
        reduce(chans)
        best = min(best, time.perf_counter() - t0)
    print(f"numpy reduction of a 2 s, 6-channel shot: {best * 1e3:.1f} ms (best of 5)")
