"""The wrong-type matrix (issue 49): every argument of every function of the package, given a
value of the wrong type or out of range, gives ``BadInput`` (a ``ValueError`` naming the
argument, as the command line exits 2) or a correct answer, never another exception.

The values are those a notebook hands over by mistake: text where a number belongs, infinite
and NaN numbers, a bool, a list, a dict, bytes, an object, an integer past 64 bits, -1, 0.
"""

from pathlib import Path

import pytest

import blastlab

ROOT = Path(__file__).resolve().parents[2]
F = str(ROOT / "fixtures" / "twin" / "F384-L102.csv")
D = str(ROOT / "fixtures" / "twin" / "D01.csv")
B = str(ROOT / "fixtures" / "shpb" / "al-foam-351.csv")

WRONG = ["x", 1e400, -1e400, float("nan"), True, [1, 2], {"a": 1}, object(), b"bytes", 10**30, -1, 0]

# (name, function, positional arguments, keyword arguments, the positional names, the arguments)
CASES = [
    ("read", blastlab.read, (F,), {}, ["path"], ["path"]),
    (
        "reduce",
        blastlab.reduce,
        (F,),
        {"models": ()},
        ["record"],
        ["record", "factor", "calibration", "calibration_dir", "rods_dir", "models", "sweep", "window", "threat", "cells"],
    ),
    (
        "campaign",
        blastlab.campaign,
        ([F, D],),
        {"models": ()},
        ["inputs"],
        ["inputs", "factor", "calibration", "calibration_dir", "rods_dir", "models", "sweep", "window", "bisection", "blast_tolerance", "cells"],
    ),
    (
        "calibrate",
        blastlab.calibrate,
        ([D],),
        {"rod": "R1"},
        ["files"],
        ["files", "rod", "reference", "window", "save", "date", "calibration_dir", "rods_dir"],
    ),
    (
        "models.rppl",
        blastlab.models.rppl,
        ("cement-384",),
        {"load": "step:1MPa", "length": "0.2m"},
        ["material"],
        ["material", "load", "rho", "sigma0", "eps_d", "length"],
    ),
    (
        "models.fv",
        blastlab.models.fv,
        ("cement-384", "0.1m", 50, "step:1MPa"),
        {"t_end": "0.2ms"},
        ["material", "length", "cells", "load"],
        ["material", "length", "cells", "load", "t_end", "impactor", "boundary", "cfl", "scheme", "limiter", "initial_stress", "profiles", "xt", "max_work", "max_memory", "tensile_strength", "bond", "crushed_strain"],
    ),
    ("verify", blastlab.verify, (), {"only": "riemann"}, [], ["only"]),
    (
        "shpb",
        blastlab.shpb,
        (B,),
        {"bar": "AL20", "specimen": (0.01, 0.02), "incident": ["incident"], "transmitted": ["transmitted"]},
        ["record"],
        ["record", "bar", "specimen", "incident", "transmitted", "mode", "method", "dispersion", "align_bound", "density", "eps_d"],
    ),
    (
        "Record",
        blastlab.Record,
        ({"shot_id": "a", "kind": "foam", "sample_rate_hz": 1000}, {"P1": [0.0, 1.0, 2.0]}),
        {},
        ["meta", "channels"],
        ["meta", "channels", "attrs"],
    ),
]


def outcome(f, args, kwargs):
    try:
        f(*args, **kwargs)
        return "ok"
    except blastlab.BadInput as e:
        return "BadInput"
    except Exception as e:  # noqa: BLE001 (what the matrix looks for)
        return f"{type(e).__name__}: {e}"


def test_every_argument_of_the_wrong_type_is_bad_input(tmp_path, monkeypatch):
    # calibrate(save=True) writes ./calibration: in a folder of the test's own
    monkeypatch.chdir(tmp_path)
    wrong = []
    n = 0
    for name, f, args, kw, positional, params in CASES:
        for p in params:
            for v in WRONG:
                a, k = list(args), dict(kw)
                if p in positional and positional.index(p) < len(a):
                    a[positional.index(p)] = v
                else:
                    k[p] = v
                n += 1
                r = outcome(f, a, k)
                if r not in ("ok", "BadInput"):
                    wrong.append(f"{name}({p}={v!r:.30}) -> {r}")
    assert n >= 800
    assert not wrong, "\n".join(wrong)


def test_the_messages_name_the_function_and_the_argument():
    with pytest.raises(blastlab.BadInput, match=r"blastlab.reduce: argument 'factor'.*bool"):
        blastlab.reduce(F, factor=True, models=())
    with pytest.raises(blastlab.BadInput, match=r"blastlab.reduce: argument 'factor'"):
        blastlab.reduce(F, factor="x", models=())
    with pytest.raises(blastlab.BadInput, match=r"blastlab.Record: argument 'meta': expected a dict, not str"):
        blastlab.Record("x", {"P1": [0.0]})
    with pytest.raises(blastlab.BadInput, match=r"crushed_strain = inf : expected 1e-6 to 1e0"):
        blastlab.models.fv("cement-384", "0.1m", 50, "step:1MPa", t_end="0.2ms", tensile_strength="50kPa", crushed_strain=float("inf"))
    with pytest.raises(blastlab.BadInput, match=r"max_work"):
        blastlab.models.fv("cement-384", "0.1m", 50, "step:1MPa", t_end="0.2ms", max_work=float("inf"))
    with pytest.raises(blastlab.BadInput, match=r"missing a required argument: 'rod'"):
        blastlab.calibrate([D])
    # a switch takes its bool, and the answer is the one without the guard
    r = blastlab.reduce(F, factor=6.1e5, models=(), sweep=True)
    assert r.to_dict()["calibration"]["factor_pa_per_v"] == 6.1e5
