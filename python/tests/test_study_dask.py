"""A design study here and on a Dask cluster (issue 52): a ``dask.distributed.LocalCluster``
of two worker processes gives the same answer, to the byte, as the run here and as the
command line; a worker killed mid-study is recovered by Dask and the answer is unchanged.
"""

import json
import os
import signal
import subprocess
import textwrap
import time
from pathlib import Path

import pytest

import blastlab
from blastlab import _study

ROOT = Path(__file__).resolve().parents[2]
BIN = os.environ.get("BLASTLAB_BIN", str(ROOT / "target" / "debug" / "blastlab"))

distributed = pytest.importorskip("distributed")

# a small finite-volume study: cement-384 with Table 5.1's scatter, two blasts, 32 draws
STUDY = textwrap.dedent(
    """
    [study]
    model = "fv"
    lengths = ["200mm"]
    max_draws = 32
    [threats]
    loads = ["1.1MPa:2.7kPa.s", "2.5MPa:1.9kPa.s"]
    [[foams]]
    material = "cement-384"
    [substrate]
    k = "5.38e8"
    m = "193.53kg/m2"
    yc = "10mm"
    """
)


@pytest.fixture(scope="module")
def study_file(tmp_path_factory):
    d = tmp_path_factory.mktemp("study")
    p = d / "small.toml"
    p.write_text(STUDY)
    return p


@pytest.fixture(scope="module")
def here(study_file):
    p = _study.plan(study_file, cache=False)
    _study.run(p)
    return p.answer_json()


@pytest.fixture(scope="module")
def cluster():
    c = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )
    client = distributed.Client(c)
    yield c, client
    client.close()
    c.close()


def test_the_study_here_is_the_command_lines(study_file, here):
    p = subprocess.run(
        [BIN, "study", str(study_file), "--no-cache", "--json"],
        capture_output=True, text=True, cwd=ROOT,
    )
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout) == json.loads(here)
    a = json.loads(here)
    foam = a["foams"][0]
    # 32 draws of the scatter, a band about the nominal L_cr for each blast
    assert foam["draws"] == 32
    for t in foam["threats"]:
        lo, hi = t["l_cr_m"]["spread"]["band"]
        assert lo < t["l_cr_m"]["nominal"] < hi


def test_a_two_worker_cluster_gives_the_same_bytes(study_file, here, cluster):
    _, client = cluster
    p = _study.plan(study_file, cache=False)
    _study.run(p, client)
    assert p.answer_json() == here
    assert p.made == 33


def test_a_worker_killed_mid_study_is_recovered(study_file, here, cluster):
    c, client = cluster
    p = _study.plan(study_file, cache=False)
    tasks = p.tasks()
    futures = client.map(_study._run, tasks, pure=False, retries=3)
    # once the cluster is under way, kill one worker's process outright
    deadline = time.monotonic() + 60
    while sum(f.done() for f in futures) < 2 and time.monotonic() < deadline:
        time.sleep(0.02)
    pids = client.run(os.getpid)
    victim = sorted(pids.values())[0]
    os.kill(victim, signal.SIGKILL)
    p.feed(client.gather(futures))
    _study.run(p, client)
    assert p.answer_json() == here
    # the nanny started the killed worker again
    client.wait_for_workers(2, timeout=60)
    assert victim not in client.run(os.getpid).values()


def test_blastlab_study_with_a_client_and_an_output_folder(study_file, here, cluster, tmp_path):
    _, client = cluster
    out = tmp_path / "out"
    a = blastlab.study(study_file, client=client, out=out, cache=False)
    assert a == json.loads(here)
    assert json.loads((out / "study.json").read_text()) == a
    for f in ("study.txt", "runs.csv", "required_length.svg", "p_i.svg"):
        assert (out / f).stat().st_size > 0, f
    # the runs behind it: the nominal and 32 draws
    assert len((out / "runs.csv").read_text().splitlines()) == 1 + 33


def test_the_command_line_on_the_cluster(study_file, here, cluster):
    c, _ = cluster
    import sys
    env = dict(os.environ, BLASTLAB_PYTHON=sys.executable)
    p = subprocess.run(
        [BIN, "study", str(study_file), "--no-cache", "--json", "--dask", c.scheduler_address],
        capture_output=True, text=True, cwd=ROOT, env=env,
    )
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout) == json.loads(here)
    # no scheduler there: bad input, exit 2
    p = subprocess.run(
        [BIN, "study", str(study_file), "--no-cache", "--dask", "tcp://127.0.0.1:9"],
        capture_output=True, text=True, cwd=ROOT, env=env,
    )
    assert p.returncode == 2, p.stderr
