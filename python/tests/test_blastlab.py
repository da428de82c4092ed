"""The Python package against the command line's JSON on the bundled fixtures, against an
independent reader (h5py) and against closed budgets; dtypes, shapes, memory, exceptions,
threads and Ctrl-C.

Run by scripts/test.sh in .venv-xtest after `pip install ./python`; BLASTLAB_BIN names the
command-line binary (default: target/debug/blastlab, which `cargo test` builds).
"""

import math
import json
import os
import re
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import blastlab

ROOT = Path(__file__).resolve().parents[2]
FIX = ROOT / "fixtures" / "twin"
BIN = os.environ.get("BLASTLAB_BIN", str(ROOT / "target" / "debug" / "blastlab"))
# the twin's rod factor (fixtures/twin/*.truth.json: rod.factor_pa_per_v)
FACTOR = json.loads((FIX / "F384-L102.truth.json").read_text())["rod"]["factor_pa_per_v"]
RECORDS = ["F384-L102.csv", "F384-L300.h5", "F384-L200.mcap"]


def cli(*args, ok=True):
    """The command's JSON answer (or, with ok=False, its exit code and stderr)."""
    p = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, cwd=ROOT)
    if not ok:
        return p.returncode, p.stderr
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def plain(x):
    """numpy arrays as lists, recursively (the JSON the command prints)."""
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, dict):
        return {k: plain(v) for k, v in x.items()}
    if isinstance(x, list):
        return [plain(v) for v in x]
    return x


def without(d, *keys):
    """`d` without the run-time figures (wall clock) that differ between two runs."""
    if isinstance(d, dict):
        return {k: without(v, *keys) for k, v in d.items() if k not in keys}
    if isinstance(d, list):
        return [without(v, *keys) for v in d]
    return d


# --- records -------------------------------------------------------------------------------


@pytest.mark.parametrize("name", RECORDS)
def test_read_matches_info(name):
    rec = blastlab.read(FIX / name)
    info = cli("info", FIX / name, "--json")
    assert rec.shot_id == info["shot_id"] and rec.kind == info["kind"]
    assert rec.sample_rate_hz == info["sample_rate_hz"]
    assert len(rec) == rec.n_samples == info["n_samples"]
    assert rec.layout == info["layout"]
    assert list(rec.channels) == [c["name"] for c in info["channels"]]
    for c in info["channels"]:
        x = rec.channels[c["name"]]
        assert x.dtype == np.float32 and x.shape == (info["n_samples"],)
        assert not x.flags.writeable
        assert float(x.min()) == c["min"] and float(x.max()) == c["max"]
        # the mean in f64 over f32 samples: numpy's pairwise sum against blastlab's
        assert abs(x.astype(np.float64).mean() - c["mean"]) <= 1e-12 * max(1.0, abs(c["mean"]))
        attrs = rec.channel_attrs[c["name"]]
        assert attrs["kind"] == c["kind"] and attrs["unit"] == c["unit"]
    # typed metadata: ints stay ints, floats floats, text text
    for k, v in info["meta"].items():
        got = rec.meta[k]
        assert got == v, k
    assert isinstance(rec.meta["trigger_sample"], int)
    assert isinstance(rec.meta["shot_id"], str)


def test_time_axis_from_the_trigger():
    rec = blastlab.read(FIX / "F384-L200.mcap")
    t = rec.t
    trig = rec.meta.get("trigger_sample", 0)
    assert t.dtype == np.float64 and t.shape == (rec.n_samples,)
    assert t[trig] == 0.0
    assert np.allclose(np.diff(t), 1.0 / rec.sample_rate_hz, rtol=1e-9, atol=0)


def test_channels_are_views_of_the_samples_read():
    rec = blastlab.read(FIX / "F384-L300.h5")
    a, b = rec.channels["P1"], rec.channels["P1"]
    # two views of the same memory, owned by the record: not copies
    assert np.shares_memory(a, b)
    assert a.base is not None
    with pytest.raises(ValueError):
        a[0] = 1.0


def test_hdf5_samples_equal_h5py():
    h5py = pytest.importorskip("h5py")
    rec = blastlab.read(FIX / "F384-L300.h5")
    with h5py.File(FIX / "F384-L300.h5", "r") as f:
        found = {}
        f.visititems(
            lambda n, o: found.__setitem__(n.split("/")[-1], o[()])
            if isinstance(o, h5py.Dataset) and o.ndim == 1 and o.dtype == np.float32
            else None
        )
    assert found, "no float32 datasets in the file"
    for name, x in rec.channels.items():
        assert name in found, name
        assert np.array_equal(found[name], x), name


@pytest.mark.parametrize("suffix", [".csv", ".h5", ".mcap"])
def test_write_and_read_back(tmp_path, suffix):
    rec = blastlab.read(FIX / "F384-L200.mcap")
    out = tmp_path / ("copy" + suffix)
    rec.write(out)
    back = blastlab.read(out)
    assert back.shot_id == rec.shot_id and back.sample_rate_hz == rec.sample_rate_hz
    for name, x in rec.channels.items():
        assert np.array_equal(back.channels[name], x), name


def test_record_made_in_python_with_attributes(tmp_path):
    n = 1000
    meta = {"shot_id": "PY2", "kind": "direct", "sample_rate_hz": 625000}
    chans = {"P1": np.zeros(n), "SG1": np.zeros(n)}
    rec = blastlab.Record(meta, chans, {"P1": {"sensitivity_pa_per_v": 4e5, "label": "face"}})
    assert rec.channel_attrs["P1"]["sensitivity_pa_per_v"] == 4e5
    assert rec.channel_attrs["P1"]["label"] == "face"
    rec.write(tmp_path / "a.h5")
    assert blastlab.read(tmp_path / "a.h5").channel_attrs["P1"] == rec.channel_attrs["P1"]
    with pytest.raises(blastlab.BadInput, match="no channel"):
        blastlab.Record(meta, chans, {"P9": {"unit": "V"}})
    with pytest.raises(blastlab.BadInput, match="kind"):
        blastlab.Record(meta, chans, {"P1": {"kind": "sound"}})


def test_record_made_in_python():
    n = 2000
    meta = {"shot_id": "PY1", "kind": "foam", "sample_rate_hz": 625000, "trigger_sample": 100}
    chans = {"P1": np.linspace(0, 1, n), "SG1": np.zeros(n, dtype=np.float32)}
    rec = blastlab.Record(meta, chans)
    assert rec.channels["P1"].dtype == np.float32
    assert np.allclose(rec.channels["P1"], np.linspace(0, 1, n).astype(np.float32))
    assert rec.t[100] == 0.0
    with pytest.raises(blastlab.BadInput, match="sample_rate_hz"):
        blastlab.Record({"shot_id": "X", "kind": "foam"}, chans)
    with pytest.raises(blastlab.BadInput):
        blastlab.Record(meta, {"P1": np.zeros(3), "P2": np.zeros(4)})


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    rec = blastlab.read(FIX / "F384-L200.mcap")
    df = rec.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == list(rec.channels)
    assert df.index.name == "t_s" and len(df) == rec.n_samples
    assert np.array_equal(df["SG2"].to_numpy(), rec.channels["SG2"])


# --- reduce --------------------------------------------------------------------------------


@pytest.mark.parametrize("name", RECORDS)
def test_reduce_equals_cli_without_models(name):
    r = blastlab.reduce(FIX / name, factor=FACTOR, models=())
    want = cli("reduce", FIX / name, "--factor", FACTOR, "--models", "none", "--json")
    assert r.to_dict() == want
    assert r.shot_id == want["shot_id"]
    assert r.transmitted == want["transmitted"] and r.applied == want["applied"]
    assert r.warnings == want["warnings"] and r.instruments == want["instruments"]


def test_reduce_prints_the_clis_text():
    # str() of a reduction is the text the command prints, from the same library function
    name = FIX / "F480-L115.mcap"
    r = blastlab.reduce(name, factor=FACTOR, models=("rppl",))
    p = subprocess.run([BIN, "reduce", str(name), "--factor", str(FACTOR), "--models", "rppl"],
                       capture_output=True, text=True, cwd=ROOT, check=True)
    assert str(r) == p.stdout
    assert str(r).startswith("F480-L115 (foam)\n") and "  RPPL " in str(r)


def test_reduce_monte_carlo_equals_cli():
    # the uncertainty's Monte Carlo, seeded: the same U in Python as on the command line,
    # near the linear budget's where the figure is linear in its sources
    name = FIX / "F384-L200.mcap"
    r = blastlab.reduce(name, factor=FACTOR, models=(), uncertainty="mc:400")
    want = cli("reduce", name, "--factor", FACTOR, "--models", "none",
               "--uncertainty", "mc:400", "--json")
    assert r.to_dict() == want
    lin = blastlab.reduce(name, factor=FACTOR, models=()).to_dict()
    u_mc = want["transmitted"]["plateau_uncertainty_pa"]
    u_lin = lin["transmitted"]["plateau_uncertainty_pa"]
    assert want["uncertainty"]["k"] == 2 and abs(u_mc / u_lin - 1) < 0.25
    with pytest.raises(blastlab.BadInput):
        blastlab.reduce(name, factor=FACTOR, models=(), uncertainty="mc:5")


def test_reduce_equals_cli_with_models():
    name = FIX / "F384-L200.mcap"
    r = blastlab.reduce(name, factor=FACTOR)
    assert r.to_dict() == cli("reduce", name, "--factor", FACTOR, "--json")
    fv = r.to_dict()["models"]["fv"]
    assert fv["cells"] > 0 and len(fv["sweep"]) == 4
    tr = r.traces
    for k in ("rppl_pa", "fv_pa"):
        assert tr[k].dtype == np.float64 and tr[k].shape == tr["t_s"].shape


def test_reduce_a_record_equals_reduce_a_path():
    rec = blastlab.read(FIX / "F384-L102.csv")
    a = blastlab.reduce(rec, factor=FACTOR, models=())
    b = blastlab.reduce(FIX / "F384-L102.csv", factor=FACTOR, models=())
    assert a.to_dict() == b.to_dict()


def test_traces_carry_the_figures():
    """The plateau and impulse from the arrays, by the definitions, independently of the
    reduction's own code: the mean of the transmitted trace over the plateau window, and the
    running sum of the transmitted stress."""
    r = blastlab.reduce(FIX / "F384-L300.h5", factor=FACTOR, models=())
    tr, t = r.traces, r.transmitted
    n = len(tr["t_s"])
    for k in ("t_s", "applied_pa", "transmitted_pa", "applied_impulse_pa_s", "transmitted_impulse_pa_s"):
        assert tr[k].dtype == np.float64 and tr[k].shape == (n,) and not tr[k].flags.writeable
    dt = tr["t_s"][1] - tr["t_s"][0]
    inside = (tr["t_s"] >= t["plateau_start_s"]) & (
        tr["t_s"] < t["plateau_start_s"] + t["plateau_duration_s"]
    )
    plateau = tr["transmitted_pa"][inside].mean()
    assert abs(plateau / t["plateau_pa"] - 1) < 0.02, (plateau, t["plateau_pa"])
    # the running impulse is the running sum of the stress (a signed integral, Pa s) from
    # the end of the quiet part before the shot (zero before, at or before the trigger)
    imp = tr["transmitted_impulse_pa_s"]
    k = int(np.argmax(imp != 0))
    assert 0 < k <= int(np.argmin(abs(tr["t_s"])))
    want = np.cumsum(np.where(np.arange(n) >= k, tr["transmitted_pa"], 0.0)) * dt
    assert np.allclose(want, tr["transmitted_impulse_pa_s"], rtol=1e-9, atol=1e-9)
    assert abs(tr["transmitted_impulse_pa_s"][-1] / t["impulse_pa_s"] - 1) < 0.02


def test_repr_html_is_the_report_page():
    r = blastlab.reduce(FIX / "F384-L200.mcap", factor=FACTOR, models=("rppl",))
    html = r._repr_html_()
    assert "F384-L200" in html and html.count("<svg") >= 2
    assert "<script" not in html


def test_threat_in_the_reduction():
    name = FIX / "F384-L200.mcap"
    r = blastlab.reduce(name, factor=FACTOR, models=(), threat="100kg@20m")
    want = cli("reduce", name, "--factor", FACTOR, "--models", "none", "--threat", "100kg@20m", "--json")
    assert r.to_dict() == want and r.threat["peak_pa"] > 0


# --- campaign, calibrate ---------------------------------------------------------------------


def test_campaign_equals_cli():
    c = blastlab.campaign(FIX, models=())
    want = cli("campaign", FIX, "--models", "none", "--json")
    assert c.to_dict() == want
    assert len(c) == len(c.shots) == len(want["shots"])
    assert [s.shot_id for s in c.shots] == [s["shot_id"] for s in want["shots"]]
    assert c.groups == want["groups"] and c.rods == want["rods"]
    pd = pytest.importorskip("pandas")
    df = c.to_pandas()
    assert len(df) == len(want["shots"]) and df.index.name == "shot_id"
    first = want["shots"][0]
    assert df.loc[first["shot_id"], "calibration.factor_pa_per_v"] == first["calibration"]["factor_pa_per_v"]


def test_campaign_monte_carlo_equals_cli():
    # the shots' budgets by the seeded Monte Carlo: the same in Python as on the command line
    files = [FIX / "D01.csv", FIX / "F384-L200.mcap", FIX / "F384-L300.h5"]
    c = blastlab.campaign(files, factor=FACTOR, models=(), uncertainty="mc:200")
    want = cli("campaign", *files, "--factor", FACTOR, "--models", "none",
               "--uncertainty", "mc:200", "--json")
    assert c.to_dict() == want
    methods = [s["uncertainty"]["method"] for s in want["shots"] if s.get("uncertainty")]
    assert methods and all(m.startswith("Monte Carlo") and "200 draws" in m for m in methods)
    with pytest.raises(blastlab.BadInput, match="uncertainty"):
        blastlab.campaign(files, factor=FACTOR, models=(), uncertainty="gauss")


def test_campaign_fv_spread_equals_cli():
    # the finite volumes' L_cr band (campaign --fv-spread): the same seeded ensemble in
    # Python as on the command line; a band drawn at too few cells is refused
    files = [FIX / f for f in ("F384-L102.csv", "F384-L200.mcap", "F384-L300.h5")]
    c = blastlab.campaign(files, factor=FACTOR, cells=100, sweep=False, fv_spread=50)
    want = cli("campaign", *files, "--factor", FACTOR, "--cells", "100", "--no-sweep",
               "--fv-spread=50", "--json")
    assert c.groups == want["groups"]
    m = c.groups[0]["model_l_cr_m"]
    assert m["fv_spread_cells"] == 50
    assert m["fv_spread"]["band"][0] < m["fv"] < m["fv_spread"]["band"][1]
    with pytest.raises(blastlab.BadInput, match="fv_spread"):
        blastlab.campaign(files, factor=FACTOR, fv_spread=5)


def test_calibrate_equals_cli(tmp_path):
    files = [FIX / "D01.csv", FIX / "D02.h5", FIX / "D03.mcap"]
    got = blastlab.calibrate(files, rod="R1")
    assert got == cli("calibrate", *files, "--rod", "R1", "--json")
    saved = blastlab.calibrate(files, rod="R1", save=True, calibration_dir=tmp_path)
    assert Path(saved["saved"]).is_file() and Path(saved["saved"]).parent == tmp_path / "R1"
    # the twin's rod factor, recovered within the stated uncertainty (twice)
    assert abs(got["factor_pa_per_v"] / FACTOR - 1) < 2 * got["uncertainty_rel"] + 0.01


# --- models, verify ---------------------------------------------------------------------------


def test_rppl_equals_cli():
    got = blastlab.models.rppl(load="triangle:6MPa:1.1ms", rho=60, sigma0="3.27MPa", eps_d=0.5, length="0.25m")
    want = cli("model", "rppl", "--rho", "60", "--sigma0", "3.27MPa", "--eps-d", "0.5", "--length", "0.25m", "--load", "triangle:6MPa:1.1ms", "--json")
    assert isinstance(got["transmitted"]["pa"], np.ndarray)
    assert plain(got) == want
    got = blastlab.models.rppl("cement-384", length=0.02, load="friedlander:2MPa:6ms:1.5")
    assert plain(got) == cli("model", "rppl", "--material", "cement-384", "--length", "20mm", "--load", "friedlander:2MPa:6ms:1.5", "--json")


def test_fv_cells_auto_is_the_clis():
    # issue 49: models.fv takes cells="auto[:TOL]" as model fv --cells does; a bool is no
    # number of cells
    got = blastlab.models.fv("cement-384", "100mm", "auto:2%", "step:1MPa", t_end="1ms")
    want = cli("model", "fv", "--material", "cement-384", "--length", "100mm", "--cells", "auto:2%", "--load", "step:1MPa", "--t-end", "1ms", "--json")
    assert without(plain(got), "wall_s") == without(want, "wall_s")
    assert got["refinement"]["cells"] >= 50
    for bad in (True, "many", 2.5):
        with pytest.raises(blastlab.BadInput, match="cells"):
            blastlab.models.fv("cement-384", "100mm", bad, "step:1MPa", t_end="1ms")


def test_fv_equals_cli_and_closes_its_budgets():
    args = dict(material="al-foam-351", length="0.2m", cells=200, load="step:3.5MPa", t_end="0.3543ms", profiles=["0.1173ms", "0.2358ms"], xt=5)
    got = blastlab.models.fv(**args)
    want = cli("model", "fv", "--material", "al-foam-351", "--length", "0.2m", "--cells", "200", "--load", "step:3.5MPa", "--t-end", "0.3543ms", "--profiles", "0.1173ms,0.2358ms", "--xt", "5", "--json")
    assert without(plain(got), "wall_s") == without(want, "wall_s")
    assert got["t_s"].dtype == np.float64 and got["t_s"].shape == got["transmitted_pa"].shape
    assert got["xt"]["sigma_pa"].ndim == 2 and got["xt"]["sigma_pa"].shape[0] == 5
    assert len(got["profiles"]) == 2 and got["profiles"][0]["sigma_pa"].shape == (200,)
    # the applied impulse against the closed form (the step's pressure times the window),
    # then the solver's own budget closing (the state's momentum is checked independently
    # in test_fv_momentum_from_the_bar_state)
    i = got["impulse_pa_s"]
    assert abs(i["applied"] - 3.5e6 * 0.3543e-3) < 1e-6 * i["applied"]
    assert abs(i["applied"] - i["transmitted"] - i["momentum_in_bar"]) < 1e-9 * i["applied"]


def test_fv_momentum_from_the_bar_state():
    """Momentum conservation from the bar's own state, not the solver's budget sums: at the
    end of the window, rho0 * sum(v) dx over the final profile equals the step's impulse
    p t_end (closed form), nothing having reached the wall yet (t_end is before the
    front's arrival, seed Sec 4.5.1)."""
    t_end = 0.3543e-3
    got = blastlab.models.fv("al-foam-351", 0.2, 200, "step:3.5MPa", t_end=t_end, profiles=[t_end])
    prof = got["profiles"][-1]
    assert prof["t_s"] == t_end
    dx = 0.2 / 200
    rho0 = 351.0  # al-foam-351: 351 kg/m3 (the materials library)
    momentum = rho0 * dx * prof["v_m_s"].sum()
    assert abs(momentum / (3.5e6 * t_end) - 1) < 1e-9, momentum
    assert abs(got["transmitted_pa"]).max() < 1.0  # Pa: the wall has not been reached


def test_fv_tension_equals_cli():
    """The bar that breaks in tension (issue 29): the same separations as the command, and the
    rod never pulled past the bond."""
    args = ["--material", "cement-384", "--length", "100mm", "--cells", "100", "--load", "friedlander:2MPa:6ms:1.5", "--boundary", "elastic:2700kg/m3:5100m/s", "--t-end", "20ms"]
    want = cli("model", "fv", *args, "--tensile-strength", "80kPa", "--bond", "50kPa", "--json")
    got = blastlab.models.fv("cement-384", "100mm", 100, "friedlander:2MPa:6ms:1.5", t_end="20ms", boundary="elastic:2700kg/m3:5100m/s", tensile_strength="80kPa", bond=50e3)
    assert without(plain(got), "wall_s") == without(want, "wall_s")
    assert any(s["distal"] for s in got["separations"])
    assert got["transmitted_pa"].min() >= -50e3
    # the material's own strength by default, the seed's model one keyword away
    default = blastlab.models.fv("cement-384", "100mm", 100, "friedlander:2MPa:6ms:1.5", t_end="20ms", boundary="elastic:2700kg/m3:5100m/s")
    assert default["transmitted_pa"].min() >= -57.6e3
    glued = blastlab.models.fv("cement-384", "100mm", 100, "friedlander:2MPa:6ms:1.5", t_end="20ms", boundary="elastic:2700kg/m3:5100m/s", tensile_strength="none")
    assert "separations" not in glued and glued["transmitted_pa"].min() < -7e6
    with pytest.raises(blastlab.BadInput, match="crushed_strain"):
        blastlab.models.fv("cement-384", 0.1, 10, "step:1MPa", t_end="1ms", tensile_strength=math.inf, crushed_strain=0.1)


def test_fv_impactor():
    got = blastlab.models.fv("cement-384", 0.1, 50, impactor=("320kg/m2", 52.6), t_end="1ms")
    want = cli("model", "fv", "--material", "cement-384", "--length", "0.1", "--cells", "50", "--impactor", "320kg/m2:52.6m/s", "--t-end", "1ms", "--json")
    assert without(plain(got), "wall_s") == without(want, "wall_s")


def test_verify_equals_cli():
    got = blastlab.verify("riemann")
    want = cli("verify", "--only", "riemann", "--json")
    assert got == want and got["failed"] == 0 and len(got["cases"]) > 0


# --- errors ---------------------------------------------------------------------------------


def test_exceptions_split_as_the_exit_code():
    assert issubclass(blastlab.BadInput, ValueError)
    assert issubclass(blastlab.Error, RuntimeError)
    missing = ROOT / "no-such-record.h5"
    code, err = cli("info", missing, ok=False)
    assert code == 2
    with pytest.raises(blastlab.BadInput) as e:
        blastlab.read(missing)
    # the message the command prints after "error: "
    assert err.strip() == "error: " + str(e.value)


def test_bad_arguments_are_bad_input():
    with pytest.raises(blastlab.BadInput, match="unknown model"):
        blastlab.reduce(FIX / "F384-L200.mcap", models=("rppl", "bogus"))
    with pytest.raises(blastlab.BadInput, match="factor"):
        blastlab.reduce(FIX / "F384-L200.mcap", factor=-1.0)
    with pytest.raises(blastlab.BadInput):
        blastlab.reduce(12345)
    with pytest.raises(blastlab.BadInput, match="window"):
        blastlab.reduce(FIX / "F384-L200.mcap", factor=FACTOR, window="1s")
    with pytest.raises(blastlab.BadInput, match="no material"):
        blastlab.models.fv("no-such-foam", 0.1, 10, "step:1MPa", t_end="1ms")
    with pytest.raises(blastlab.BadInput, match="cells"):
        blastlab.models.fv("cement-384", 0.1, 0, "step:1MPa", t_end="1ms")
    with pytest.raises(blastlab.BadInput, match="length"):
        blastlab.models.fv("cement-384", 200.0, 10, "step:1MPa", t_end="1ms")
    with pytest.raises(blastlab.BadInput, match="cell updates"):
        blastlab.models.fv("cement-384", 0.1, 20000, "step:1MPa", t_end="1s")
    with pytest.raises(blastlab.BadInput, match="only"):
        blastlab.verify("nope")


def test_a_shot_without_calibration_says_so(tmp_path):
    code, err = cli("reduce", FIX / "F384-L200.mcap", "--models", "none", "--calibration-dir", tmp_path, "--json", ok=False)
    assert code == 2
    with pytest.raises(blastlab.BadInput) as e:
        blastlab.reduce(FIX / "F384-L200.mcap", models=(), calibration_dir=tmp_path)
    assert err.strip() == "error: " + str(e.value)


# --- threads, memory, Ctrl-C -----------------------------------------------------------------


def test_two_threads_reduce_as_one():
    names = [FIX / "F384-L102.csv", FIX / "F384-L300.h5"]
    alone = [blastlab.reduce(n, factor=FACTOR, models=("fv",), sweep=False).to_dict() for n in names]
    out = [None, None]

    def work(k):
        out[k] = blastlab.reduce(names[k], factor=FACTOR, models=("fv",), sweep=False).to_dict()

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert out == alone


MEMORY_PROBE = textwrap.dedent(
    """
    import sys, numpy, blastlab  # numpy loaded before the baseline: ~16 MB of its own
    def status_kib(key):
        # VmHWM, the peak, starts afresh at exec (ru_maxrss would carry the parent's)
        for line in open("/proc/self/status"):
            if line.startswith(key):
                return int(line.split()[1])
    before = status_kib("VmHWM:")
    rec = blastlab.read(sys.argv[1])
    chans = rec.channels
    total = sum(x.nbytes for x in chans.values())
    peak = status_kib("VmHWM:")
    print(before, peak, total)
    """
)


def test_reading_30_mb_does_not_copy_the_samples_twice(tmp_path):
    n = 1_250_000  # 2 s at 625 kHz, 6 channels of f32: 30 MB
    rng = np.random.default_rng(7)
    chans = {k: rng.standard_normal(n).astype(np.float32) * 0.01 for k in ["P1", "P2", "SG1", "SG2", "SG3", "SG4"]}
    rec = blastlab.Record({"shot_id": "BIG", "kind": "foam", "sample_rate_hz": 625000, "trigger_sample": 0}, chans)
    path = tmp_path / "big.h5"
    rec.write(path)
    del rec, chans
    p = subprocess.run([sys.executable, "-c", MEMORY_PROBE, str(path)], capture_output=True, text=True, check=True)
    before_kib, peak_kib, total = map(int, p.stdout.split())
    grew = (peak_kib - before_kib) * 1024
    assert total == 6 * n * 4
    # one copy of the samples and the reader's working space; a second copy would be 2x
    assert grew < 1.5 * total, (grew / total, p.stdout)


INTERRUPT_PROBE = textwrap.dedent(
    """
    import sys, time, blastlab
    t = time.time()
    print("start", flush=True)
    try:
        blastlab.models.fv("cement-384", 0.2, 2000, "friedlander:1.3MPa:6ms:1.2", t_end="0.1s", max_work=1e12, max_memory=1e11)
        print("finished", time.time() - t)
    except KeyboardInterrupt:
        print("interrupted", time.time() - t)
    """
)


def test_ctrl_c_stops_a_long_run():
    p = subprocess.Popen([sys.executable, "-c", INTERRUPT_PROBE], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "start"
    time.sleep(1.0)
    sent = time.time()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    assert out.startswith("interrupted"), out
    assert time.time() - sent < 5.0


# --- the worked example of docs/python.md ---------------------------------------------------


@pytest.mark.parametrize("doc", ["docs/python.md", "README.md"])
def test_docs_examples_run(monkeypatch, doc):
    text = (ROOT / doc).read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, f"no python blocks in {doc}"
    monkeypatch.chdir(ROOT)
    scope = {}
    exec(compile("\n".join(blocks), doc, "exec"), scope)


def test_reduce_cells_auto_equals_cli():
    """`cells="auto"` is `--cells auto`: the same refinement and figures as the command."""
    f = str(FIX / "F480-L115.mcap")
    want = cli("reduce", f, "--factor", "6.11e5", "--models", "fv", "--no-sweep", "--cells", "auto", "--json")
    got = blastlab.reduce(f, factor=6.11e5, models=("fv",), sweep=False, cells="auto").to_dict()
    assert got["models"]["fv"] == want["models"]["fv"]
    assert got["models"]["fv"]["refinement"]["converged"]
    # auto is the default, as the command's; 100 (the seed's) refines nothing
    default = blastlab.reduce(f, factor=6.11e5, models=("fv",), sweep=False).to_dict()
    assert default["models"]["fv"] == got["models"]["fv"]
    seed = blastlab.reduce(f, factor=6.11e5, models=("fv",), sweep=False, cells=100).to_dict()
    assert seed["models"]["fv"]["cells"] == 100 and "refinement" not in seed["models"]["fv"]
    assert blastlab.reduce(f, factor=6.11e5, models=("fv",), sweep=False, cells=200).to_dict()["models"]["fv"]["cells"] == 200
    with pytest.raises(blastlab.BadInput, match="cells"):
        blastlab.reduce(f, factor=6.11e5, cells="auto:90%")


# --- the split-Hopkinson bar (issue 50) ---------------------------------------------------

BAR_SHOT = ROOT / "fixtures" / "shpb" / "al-foam-351.csv"


def test_shpb_equals_the_command(monkeypatch):
    """blastlab.shpb's figures are `blastlab shpb --json`'s, and its arrays its curve."""
    monkeypatch.chdir(ROOT)  # the bar is found in data/bars as the command finds it
    want = cli("shpb", BAR_SHOT, "--bar", "AL20", "--specimen", "10mm:15mm",
               "--density", "351kg/m3", "--eps-d", "0.818", "--json")
    s = blastlab.shpb(BAR_SHOT, bar="AL20", specimen=(0.010, 0.015), density=351.0, eps_d=0.818)
    got = plain(s.to_dict())
    assert got == want
    assert s.peak_stress_pa == want["peak_stress_pa"]
    c = s.curve
    assert np.array_equal(c["stress_pa"], np.array(want["stress_pa"]))
    assert np.array_equal(c["reflected"], np.array(want["waves"]["reflected"]))
    assert not c["strain"].flags.writeable
    assert s.material_toml == want["material_toml"] and "envelope" in s.material_toml
    assert "Bar shot" in s._repr_html_() and "<svg" in s._repr_html_()
    # a record read in Python reduces the same
    rec = blastlab.read(BAR_SHOT)
    again = blastlab.shpb(rec, bar="AL20", specimen=(0.010, 0.015), density=351.0, eps_d=0.818)
    assert plain(again.to_dict()) == want
    # the fitted law is what the models take
    assert abs(s.foam["fit"]["envelope"]["alpha"] / 1.5 - 1) < 0.02


def test_shpb_takes_the_specimen_from_the_record(tmp_path, monkeypatch):
    """A record that names its specimen (the twin's bar shot) needs no specimen=, as the
    command needs no --specimen; its density names the material file's; align_bound takes a
    time with its unit as --align-bound does."""
    monkeypatch.chdir(ROOT)
    sc = tmp_path / "bars.toml"
    sc.write_text('[[bar_shot]]\nid = "TB4"\nbar = "AL20"\nmaterial = "al-foam-351"\n'
                  'length = "4mm"\ndiameter = "15mm"\nstriker_speed = "10m/s"\nseed = 7\n')
    code, err = cli("twin", sc, tmp_path / "shots", ok=False)
    assert code == 0, err
    f = tmp_path / "shots" / "TB4.h5"
    want = cli("shpb", f, "--bar", "AL20", "--align-bound", "5us", "--eps-d", "0.6", "--json")
    s = blastlab.shpb(str(f), bar="AL20", align_bound="5us", eps_d=0.6)
    assert plain(s.to_dict()) == want
    assert want["specimen"]["length_m"] == pytest.approx(0.004)
    assert "351" in s.material_toml  # the record's density
    # seconds as a number: "5us" is 5 x 1e-6 (not the literal 5e-6, a bit away)
    again = blastlab.shpb(str(f), bar="AL20", align_bound=5 * 1e-6, eps_d=0.6)
    assert plain(again.to_dict()) == want
    with pytest.raises(blastlab.BadInput, match="specimen"):
        blastlab.shpb(BAR_SHOT, bar="AL20")


def test_shpb_refuses_what_the_command_refuses(monkeypatch):
    monkeypatch.chdir(ROOT)
    code, err = cli("shpb", BAR_SHOT, "--bar", "AL20", "--specimen", "1cm:1cm",
                    "--incident", "transmitted", "--transmitted", "incident", ok=False)
    assert code == 2
    with pytest.raises(blastlab.BadInput) as e:
        blastlab.shpb(BAR_SHOT, bar="AL20", specimen=(0.01, 0.01),
                      incident=["transmitted"], transmitted=["incident"])
    assert str(e.value) in err
    for kwargs in [dict(method="four-wave"), dict(mode="shear"), dict(align_bound=True),
                   dict(align_bound=-1.0), dict(dispersion="magic"), dict(density=-1.0),
                   dict(eps_d=1.5), dict(bar="no-such-bar")]:
        args = dict(bar="AL20", specimen=(0.01, 0.015))
        args.update(kwargs)
        with pytest.raises(blastlab.BadInput):
            blastlab.shpb(BAR_SHOT, **args)
    with pytest.raises(blastlab.BadInput):
        blastlab.shpb(42, bar="AL20", specimen=(0.01, 0.015))
    with pytest.raises(blastlab.BadInput):
        blastlab.shpb(BAR_SHOT, bar="AL20", specimen=(0.0, 0.015))
